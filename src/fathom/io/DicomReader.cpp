#include "fathom/io/DicomReader.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <optional>
#include <utility>

#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/VoxelDecoding.h"

extern char** environ;

namespace fathom {
namespace {

std::filesystem::path helperPath() {
  if (const char* chosen = std::getenv("FATHOM_DICOM_HELPER"); chosen && *chosen) return chosen;
  std::error_code error;
  const auto beside = std::filesystem::read_symlink("/proc/self/exe", error).parent_path() / "fathom-dicom";
  if (!error && std::filesystem::exists(beside, error)) return beside;
  return FATHOM_DICOM_HELPER_BUILT;
}

// A pipe's two ends, closed on every path out.
struct Pipe {
  int read = -1, write = -1;
  Pipe() {
    int ends[2];
    if (::pipe2(ends, O_CLOEXEC) != 0) throw IoError(std::string("cannot start the DICOM reader: ") + std::strerror(errno));
    read = ends[0];
    write = ends[1];
  }
  ~Pipe() {
    closeRead();
    closeWrite();
  }
  void closeRead() {
    if (read >= 0) ::close(std::exchange(read, -1));
  }
  void closeWrite() {
    if (write >= 0) ::close(std::exchange(write, -1));
  }
};

// The helper process; waited for on every path out, so none is left behind.
class Helper {
 public:
  Helper(const std::filesystem::path& program, Pipe& input, Pipe& output) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, input.read, STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, output.write, STDOUT_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    // The command blocks its signals for one thread to take them (apps' Interrupts): the helper
    // starts with none blocked, so that Ctrl-C ends it too.
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attributes, &none);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
    std::string path = program.string();
    char* arguments[] = {path.data(), nullptr};
    const int failed = posix_spawn(&pid_, path.c_str(), &actions, &attributes, arguments, environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (failed != 0)
      throw IoError("cannot start the DICOM reader " + path + ": " + std::strerror(failed) +
                    " (it is installed beside fathom; FATHOM_DICOM_HELPER names another)");
  }
  ~Helper() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  // The exit status, or -signal when a signal ended it.
  int wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return WIFSIGNALED(status) ? -WTERMSIG(status) : WEXITSTATUS(status);
  }

 private:
  pid_t pid_ = -1;
};

// Writes all of `text`; false when the helper has stopped reading. SIGPIPE is blocked in this
// thread meanwhile (a write to a closed pipe raises it for the writing thread) and any raised
// consumed, so a helper that died early is an error here, not the end of the process.
bool writeRequest(int descriptor, const std::string& text) {
  sigset_t pipeSignal, previous;
  sigemptyset(&pipeSignal);
  sigaddset(&pipeSignal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipeSignal, &previous);
  const bool complete = writeAllTo(descriptor, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
  const timespec now{0, 0};
  while (sigtimedwait(&pipeSignal, nullptr, &now) > 0) {
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  return complete;
}

// Reads exactly `size` bytes; false at an early end.
bool readAll(int descriptor, void* data, size_t size) {
  auto* bytes = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t got = ::read(descriptor, bytes, size);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    bytes += got;
    size -= size_t(got);
  }
  return true;
}

std::optional<std::string> readLine(int descriptor, size_t limit) {
  std::string line;
  char c = 0;
  while (line.size() < limit) {
    const ssize_t got = ::read(descriptor, &c, 1);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return std::nullopt;
    if (c == '\n') return line;
    line += c;
  }
  return std::nullopt;
}

[[noreturn]] void rethrow(const nlohmann::json& failure) {
  const std::string kind = failure.value("kind", "");
  const std::string message = failure.value("message", "the DICOM reader failed");
  if (kind == "unsupported") throw UnsupportedError(message);
  if (kind == "input") throw InputError(message);
  if (kind == "io") throw IoError(message);
  if (kind == "memory") throw OutOfMemoryError(message);
  if (kind == "parameter") throw ParameterError(message);
  throw Error(message);
}

std::string signalName(int signal) {
  const char* description = strsignal(signal);
  return description ? description : "signal " + std::to_string(signal);
}

Volume volumeFromHeader(const nlohmann::json& header, const std::string& name) {
  Grid grid;
  const auto& dims = header.at("dims");
  grid.dims = {dims.at(0).get<int64_t>(), dims.at(1).get<int64_t>(), dims.at(2).get<int64_t>()};
  for (int axis = 0; axis < 3; ++axis) {
    grid.spacing[axis] = header.at("spacing").at(size_t(axis)).get<double>();
    grid.origin[axis] = header.at("origin").at(size_t(axis)).get<double>();
  }
  for (size_t index = 0; index < 9; ++index) grid.direction[index] = header.at("direction").at(index).get<double>();
  grid.unit = header.value("unit", "");
  Volume volume = allocateVolume(grid, header.at("channels").get<int>(),
                                 voxelTypeFromString(header.at("type").get<std::string>()), name);
  for (const auto& [key, value] : header.at("metadata").items()) volume.metadata[key] = value.get<std::string>();
  return volume;
}

}  // namespace

nlohmann::json dicomVolumeHeader(const Volume& volume) {
  const Grid& grid = volume.grid();
  nlohmann::json metadata = nlohmann::json::object();
  for (const auto& [key, value] : volume.metadata) metadata[key] = value;
  return {{"ok", true},
          {"dims", {grid.dims.x, grid.dims.y, grid.dims.z}},
          {"spacing", {grid.spacing.x, grid.spacing.y, grid.spacing.z}},
          {"origin", {grid.origin.x, grid.origin.y, grid.origin.z}},
          {"direction", grid.direction},
          {"unit", grid.unit},
          {"channels", volume.channelCount()},
          {"type", std::string(toString(volume.storedType()))},
          {"metadata", metadata}};
}

nlohmann::json dicomFailure(const std::exception& error) {
  // Most derived first: UnsupportedError is an InputError.
  const char* kind = dynamic_cast<const UnsupportedError*>(&error)   ? "unsupported"
                     : dynamic_cast<const InputError*>(&error)       ? "input"
                     : dynamic_cast<const IoError*>(&error)          ? "io"
                     : dynamic_cast<const OutOfMemoryError*>(&error) ? "memory"
                     : dynamic_cast<const ParameterError*>(&error)   ? "parameter"
                                                                     : "internal";
  return {{"ok", false}, {"kind", kind}, {"message", error.what()}};
}

Volume readDicomSeries(const std::vector<std::filesystem::path>& files, const std::string& name,
                       const std::string& series) {
  std::string request = name + "\n" + series + "\n";
  for (const auto& file : files) {
    const std::string text = file.string();
    if (text.find('\n') != std::string::npos)
      throw InputError(name + ": a file name holds a line break, which the DICOM reader cannot be given");
    request += text + "\n";
  }
  Pipe input, output;
  Helper helper(helperPath(), input, output);
  input.closeRead();
  output.closeWrite();
  const bool sent = writeRequest(input.write, request);
  input.closeWrite();
  auto died = [&]() -> InputError {
    const int status = helper.wait();
    if (status < 0)
      return InputError(name + ": the DICOM library (GDCM) stopped while reading it (" + signalName(-status) +
                        "): the file is damaged in a way fathom's checks do not catch");
    return InputError(name + ": the DICOM reader ended without an answer (exit status " + std::to_string(status) + ")");
  };
  const std::optional<std::string> line = readLine(output.read, size_t(64) << 20);
  if (!line || !sent) throw died();
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(*line);
  } catch (const nlohmann::json::exception&) {
    throw died();
  }
  if (!header.value("ok", false)) {
    helper.wait();
    rethrow(header);
  }
  Volume volume = volumeFromHeader(header, name);
  for (int channel = 0; channel < volume.channelCount(); ++channel)
    if (!readAll(output.read, volume.channel(channel).data(), volume.channel(channel).size_bytes())) throw died();
  if (const int status = helper.wait(); status != 0) {
    throw InputError(name + ": the DICOM reader ended with exit status " + std::to_string(status));
  }
  return volume;
}

}  // namespace fathom
