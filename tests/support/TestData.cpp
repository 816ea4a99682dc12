#include "TestData.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace fathom::test {

std::filesystem::path sharedData(const std::string& relative) {
  return std::filesystem::path(FATHOM_SHARED_DATA) / relative;
}

std::filesystem::path temporaryDirectory(const std::string& name) {
  auto root = std::filesystem::temp_directory_path() / ("fathom-test-" + std::to_string(getpid()));
  auto path = root / name;
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  static struct Cleanup {
    std::filesystem::path root;
    ~Cleanup() {
      std::error_code ignored;
      std::filesystem::remove_all(root, ignored);
    }
  } cleanup{root};
  return path;
}

namespace {
std::string slurp(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::stringstream text;
  text << stream.rdbuf();
  return text.str();
}
}  // namespace

int runFathom(const std::string& arguments, std::string* out, std::string* err) {
  auto directory = temporaryDirectory("run-" + std::to_string(std::random_device{}()));
  auto outPath = directory / "stdout";
  auto errPath = directory / "stderr";
  std::string command = std::string("'") + FATHOM_BINARY + "' " + arguments + " >'" + outPath.string() + "' 2>'" +
                        errPath.string() + "' </dev/null";
  int status = std::system(command.c_str());
  if (out) *out = slurp(outPath);
  if (err) *err = slurp(errPath);
  std::filesystem::remove_all(directory);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

Volume makeNoiseVolume(Index3 dims, uint32_t seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<float> distribution(0.0f, 1.0f);
  return makeVolume(dims, [&](int64_t, int64_t, int64_t) { return distribution(generator); });
}

}  // namespace fathom::test
