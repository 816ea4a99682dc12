// The `fathom` command. Exit status: 0 success, 1 internal error, 2 bad input or usage.
#include <cstdio>
#include <iostream>
#include <string>

#include "commands/Commands.h"
#include "commands/Interrupts.h"
#include "commands/CommandLine.h"
#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"

namespace {
// One line per error, whatever a file name holds: a newline in a name would split the message.
std::string oneLine(std::string text) {
  for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 2)) text.replace(at, 1, "\\n");
  return text;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace fathom;
  CLI::App app{"fathom: explore volume data with image-based transfer functions", "fathom"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fathom 0.1.0");
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);

  app::Action action;
  app::addInfoCommand(app, action);
  app::addOpsCommand(app, action);
  app::addFormatsCommand(app, action);
  app::addApplyCommand(app, action);
  app::addConvertCommand(app, action);
  app::addRenderCommand(app, action);
  app::addSliceCommand(app, action);
  app::addHistogramCommand(app, action);
  app::addIsovaluesCommand(app, action);
  app::addAutotfCommand(app, action);
  app::addSettingsCommand(app, action);
  app::addSchemaCommand(app, action);
  app::addServeCommand(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return 2;
  }

  // Before any worker thread exists, so that every thread inherits the blocked signals.
  app::startInterruptHandling();
  ThreadLimit limit(threads);
  try {
    return action ? action() : 2;
  } catch (const CancelledError& error) {
    std::cerr << "fathom: cancelled: " << oneLine(error.what()) << "\n";
    return 130;
  } catch (const InputError& error) {
    std::cerr << "fathom: " << oneLine(error.what()) << "\n";
    return 2;
  } catch (const ParameterError& error) {
    std::cerr << "fathom: " << oneLine(error.what()) << "\n";
    return 2;
  } catch (const IoError& error) {
    std::cerr << "fathom: " << oneLine(error.what()) << "\n";
    return 2;
  } catch (const OutOfMemoryError& error) {
    std::cerr << "fathom: " << oneLine(error.what()) << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "fathom: out of memory\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "fathom: internal error: " << oneLine(error.what()) << "\n";
    return 1;
  }
}
