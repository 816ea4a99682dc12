#pragma once
// Ctrl-C and SIGTERM for a whole command. main() blocks them before any other thread starts (the
// worker threads inherit the mask), and one thread takes them with sigwait, so what follows runs
// as ordinary code, not inside a signal handler: a command that writes files has this process's
// unfinished temporaries removed (writeAtomically names them .fathom-partial-PID-...), then the
// process exits with 130; `serve` stops its server instead.
#include <filesystem>
#include <functional>

namespace fathom::app {

void startInterruptHandling();
// On an interruption, this process's partial files beside `outputFile` are removed.
void removePartialFilesOnInterrupt(const std::filesystem::path& outputFile);
// On an interruption, `stop` runs (once) instead of the exit.
void onInterrupt(std::function<void()> stop);

}  // namespace fathom::app
