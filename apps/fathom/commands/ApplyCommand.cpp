// fathom apply IN -o OUT [--step NAME[:key=value,...]]... [--tf TF.json] [--eval MODE] [--memory M]
//              [--channel C] [--stats] [--force]
// Evaluates the chain (pipeline/ApplyChain.h streams it slab by slab) and writes the float32
// result, with progress bars on a terminal for what takes longer than a second.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "commands/Interrupts.h"
#include "commands/ProgressBar.h"
#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/document/TransferFunction.h"
#include "fathom/pipeline/ApplyChain.h"
#include "fathom/pipeline/Session.h"

namespace fathom::app {
namespace {

struct ApplyArgs {
  InputOptions input;
  std::string output;
  std::vector<std::string> steps;
  std::string transferFunction;
  std::string mode = "integrated";
  std::string memory;
  int channel = -1;
  bool stats = false;
  bool force = false;
  std::string compress = "none";
};

int runApply(const ApplyArgs& args) {
  EvaluationMode mode = evaluationModeFromString(args.mode);
  TransferFunction tf;
  if (!args.transferFunction.empty()) tf = readTransferFunction(args.transferFunction);
  for (const auto& text : args.steps) tf.steps.push_back(parseStepArgument(text));
  if (args.transferFunction.empty() && args.steps.empty())
    throw ParameterError("apply: give the chain with --step NAME[:key=value,...] (repeatable) or --tf FILE.json");
  checkVolumeWritable(args.output, args.force);
  removePartialFilesOnInterrupt(args.output);
  checkNotInput(args.output, args.input.path);

  auto volume = std::make_shared<const Volume>(args.input.read());
  ApplyOptions options;
  options.mode = mode;
  if (!args.memory.empty()) options.memoryBudget = parseMemorySize(args.memory);
  if (args.channel >= 0) options.channels = {args.channel};
  const bool severalChannels = args.channel < 0 && volume->channelCount() > 1;
  std::unique_ptr<ProgressBar> progress;
  int shownChannel = -1;
  options.progress = [&](int channel, double fraction) {
    if (channel != shownChannel) {
      progress.reset();  // ends the previous channel's line
      progress = std::make_unique<ProgressBar>(severalChannels ? "channel " + std::to_string(channel) : std::string("applying"));
      shownChannel = channel;
    }
    progress->update(fraction);
  };
  AppliedChain applied = [&] {
    try {
      return applyChain(volume, tf.chain(), options);
    } catch (const ParameterError& error) {
      if (error.path() != "channel") throw;
      throw ParameterError("--channel " + std::to_string(args.channel) + ": " + args.input.path + " has " +
                           std::to_string(volume->channelCount()) + " channel(s)");
    }
  }();
  progress.reset();

  WriteOptions writeOptions;
  writeOptions.overwrite = args.force;
  writeOptions.compression = compressionFromFlag(args.compress);
  ProgressBar writing("writing " + args.output);
  writeOptions.progress = [&](double fraction) { writing.update(fraction); };
  writeVolume(applied.output, args.output, writeOptions);

  if (args.stats) {
    nlohmann::json all = nlohmann::json::array();
    for (const SessionStats& stats : applied.stats) all.push_back(toJson(stats));
    std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
  }
  return 0;
}

}  // namespace

void addApplyCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ApplyArgs>();
  CLI::App* command = app.add_subcommand("apply", "evaluate a chain of operations and write the float32 result");
  args->input.add(*command);
  command->add_option("-o,--output", args->output, "output volume (format from the extension; `fathom formats` lists them)")->required();
  command->add_option("--step", args->steps, "a step NAME[:key=value,...], e.g. gaussian:sigma=1.5 (repeatable, in order)")
      ->expected(1)->take_all();
  command->add_option("--tf", args->transferFunction, "transfer-function document (its steps come before --step's)");
  command->add_option("--eval", args->mode, "evaluation: reconstruct, integrated (default) or hybrid")
      ->check(CLI::IsMember({"reconstruct", "integrated", "hybrid"}));
  command->add_option("--memory", args->memory, "cache budget: bytes, 512M, 2G or 25% of RAM");
  command->add_option("--channel", args->channel, "process only this channel (default: all)")->check(CLI::NonNegativeNumber);
  command->add_flag("--stats", args->stats, "print per-step counters as JSON");
  command->add_flag("--force", args->force, "replace OUT if it exists");
  command->add_option("--compress", args->compress,
                      "none (default, as ITK: float voxels compress by a quarter at seconds per volume), fast "
                      "(deflate level 1) or best (level 9); .nii.gz is always gzip")
      ->check(CLI::IsMember({"none", "fast", "best"}));
  command->callback([&action, args] { action = [args] { return runApply(*args); }; });
}

}  // namespace fathom::app
