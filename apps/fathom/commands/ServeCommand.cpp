// fathom serve [FILE...] [--root DIR]...: the explorer, a page in the browser over a local server
// (docs/api.md). Prints the one link to open (it carries the token), opens a browser where there
// is a desktop, and stops cleanly on Ctrl-C.
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <thread>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "commands/Interrupts.h"
#include "fathom/server/ExplorerServer.h"

extern char** environ;

namespace fathom::app {
namespace {

struct ServeArgs {
  std::vector<std::string> files;
  std::vector<std::string> roots;
  int port = 8765;
  bool noBrowser = false;
  std::string transferFunction;
};

// xdg-open where a desktop session exists; quietly nothing otherwise (the link is printed).
void openBrowser(const std::string& url) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) return;
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  pid_t child = 0;
  if (posix_spawnp(&child, "xdg-open", nullptr, nullptr, const_cast<char**>(argv), environ) == 0) {
    // Reaped in the background: xdg-open returns once the browser has started.
    std::thread([child] { waitpid(child, nullptr, 0); }).detach();
  }
}

int runServe(const ServeArgs& args) {
  ServerOptions options;
  options.port = args.port;
  for (const auto& file : args.files) options.files.emplace_back(file);
  for (const auto& root : args.roots) options.roots.emplace_back(root);
  if (options.files.empty() && options.roots.empty())
    throw ParameterError("serve: give a volume to explore, or --root DIR to choose one in the page");
  if (!args.transferFunction.empty()) options.document = readTransferFunction(args.transferFunction);
  ExplorerServer server(std::move(options));
  server.bind();
  std::printf("fathom serve: open %s\n", server.url().c_str());
  std::fflush(stdout);
  if (!args.noBrowser) openBrowser(server.url());

  // Ctrl-C stops the server (Interrupts.h: taken by a thread with sigwait, not a handler, since
  // stopping the server is not async-signal-safe).
  onInterrupt([&server] {
    std::fprintf(stderr, "fathom serve: stopping\n");
    server.stop();
  });
  server.run();
  onInterrupt(nullptr);
  return 0;
}

}  // namespace

void addServeCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* command = app.add_subcommand("serve", "explore volumes in the browser: a local server with the explorer page");
  command->add_option("files", args->files, "volumes to explore (the first is opened); others may be opened in the page");
  command->add_option("--root", args->roots, "a folder whose volumes the page may open and where it may save documents (repeatable)");
  command->add_option("--port", args->port, "port on 127.0.0.1 (default 8765; 0 picks a free one)")->check(CLI::Range(0, 65535));
  command->add_flag("--no-browser", args->noBrowser, "only print the link, do not open a browser");
  command->add_option("--tf", args->transferFunction, "the first transfer-function document (JSON)");
  command->callback([args, &action] { action = [args] { return runServe(*args); }; });
}

}  // namespace fathom::app
