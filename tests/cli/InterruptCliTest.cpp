// Ctrl-C while a volume is being written leaves neither the output nor a hidden partial file.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include "TestData.h"

extern char** environ;

namespace fathom {
namespace {

bool hasPartialFile(const std::filesystem::path& folder) {
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().filename().string().starts_with(".fathom-partial-")) return true;
  return false;
}

TEST(Interrupt, CtrlCWhileWritingRemovesThePartialFile) {
  auto folder = test::temporaryDirectory("interrupt");
  // 192^3 noisy u16: the best deflate of its 28 MB of float output takes seconds.
  const int n = 192;
  std::vector<uint16_t> voxels(size_t(n) * n * n);
  std::mt19937 random(5);
  for (auto& voxel : voxels) voxel = uint16_t(random() % 4000);
  std::ofstream(folder / "in.raw", std::ios::binary).write(reinterpret_cast<const char*>(voxels.data()), std::streamsize(voxels.size() * 2));
  std::ofstream(folder / "in.nhdr") << "NRRD0004\ntype: ushort\ndimension: 3\nsizes: " << n << " " << n << " " << n
                                    << "\nencoding: raw\nendian: little\ndata file: in.raw\n";
  std::vector<std::string> arguments{FATHOM_BINARY, "apply", (folder / "in.nhdr").string(), "--step", "gaussian:sigma=1",
                                     "--compress", "best", "-o", (folder / "out.nrrd").string()};
  std::vector<char*> argv;
  for (auto& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, FATHOM_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  bool writing = false;
  for (int poll = 0; poll < 3000 && !writing; ++poll) {
    writing = hasPartialFile(folder);
    if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!writing) {
    waitpid(pid, nullptr, 0);
    GTEST_SKIP() << "the write finished before it could be interrupted";
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(hasPartialFile(folder));
  EXPECT_FALSE(std::filesystem::exists(folder / "out.nrrd"));
}

}  // namespace
}  // namespace fathom
