#include "commands/Interrupts.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace fathom::app {
namespace {

// Process-wide by nature: there is one set of signals per process. The front end owns it; the
// library has none.
struct InterruptState {
  std::mutex mutex;
  std::vector<std::filesystem::path> folders;
  std::function<void()> stop;
};

InterruptState& state() {
  static InterruptState instance;
  return instance;
}

sigset_t stopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  return signals;
}

void removePartialFiles(const std::vector<std::filesystem::path>& folders) {
  const std::string prefix = ".fathom-partial-" + std::to_string(getpid()) + "-";
  for (const auto& folder : folders) {
    std::error_code error;
    for (std::filesystem::directory_iterator entry(folder, error), end; !error && entry != end; entry.increment(error))
      if (entry->path().filename().string().starts_with(prefix)) std::filesystem::remove_all(entry->path(), error);
  }
}

}  // namespace

void startInterruptHandling() {
  sigset_t signals = stopSignals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([signals] {
    for (;;) {
      int received = 0;
      if (sigwait(&signals, &received) != 0) continue;
      std::function<void()> stop;
      std::vector<std::filesystem::path> folders;
      {
        std::lock_guard lock(state().mutex);
        stop = std::exchange(state().stop, nullptr);
        folders = state().folders;
      }
      if (stop) {
        stop();
        continue;
      }
      removePartialFiles(folders);
      std::fprintf(stderr, "fathom: interrupted%s\n", folders.empty() ? "" : "; unfinished files removed");
      std::_Exit(130);
    }
  }).detach();
}

void removePartialFilesOnInterrupt(const std::filesystem::path& outputFile) {
  std::filesystem::path folder = outputFile.parent_path();
  if (folder.empty()) folder = ".";
  std::lock_guard lock(state().mutex);
  state().folders.push_back(folder);
}

void onInterrupt(std::function<void()> stop) {
  std::lock_guard lock(state().mutex);
  state().stop = std::move(stop);
}

}  // namespace fathom::app
