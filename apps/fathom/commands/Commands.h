#pragma once
// Each subcommand lives in its own file and adds itself to the CLI11 app here; main() only
// dispatches and turns library exceptions into messages and exit codes.
#include <CLI/CLI.hpp>

#include <functional>

namespace fathom::app {

// A subcommand's action, run after parsing; returns the exit status.
using Action = std::function<int()>;

void addInfoCommand(CLI::App& app, Action& action);
void addOpsCommand(CLI::App& app, Action& action);
void addFormatsCommand(CLI::App& app, Action& action);
void addApplyCommand(CLI::App& app, Action& action);
void addConvertCommand(CLI::App& app, Action& action);
void addRenderCommand(CLI::App& app, Action& action);
void addSliceCommand(CLI::App& app, Action& action);
void addHistogramCommand(CLI::App& app, Action& action);
void addIsovaluesCommand(CLI::App& app, Action& action);
void addAutotfCommand(CLI::App& app, Action& action);
void addSettingsCommand(CLI::App& app, Action& action);
void addSchemaCommand(CLI::App& app, Action& action);
void addServeCommand(CLI::App& app, Action& action);

}  // namespace fathom::app
