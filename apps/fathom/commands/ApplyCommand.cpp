// fathom apply IN -o OUT [--step NAME[:key=value,...]]... [--tf TF.json] [--eval MODE] [--memory M]
//              [--channel C] [--stats] [--force]
// Evaluates the chain through the engine and writes the float32 result. In integrated mode the
// output is computed slab by slab of bricks, so the caches only ever hold the few slabs the next
// one needs (the default budget is sized for that), not one volume per step.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"
#include "fathom/document/TransferFunction.h"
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
};

// One line on a terminal, nothing otherwise.
class Progress {
 public:
  explicit Progress(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1) {}
  ~Progress() {
    if (enabled_ && shown_) std::fprintf(stderr, "\n");
  }
  void update(double fraction) {
    if (!enabled_) return;
    const int width = 30;
    int filled = int(fraction * width + 0.5);
    std::fprintf(stderr, "\r%s [%s%s] %3d%%", label_.c_str(), std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), '.').c_str(), int(fraction * 100 + 0.5));
    std::fflush(stderr);
    shown_ = true;
  }

 private:
  std::string label_;
  bool enabled_;
  bool shown_ = false;
};

int runApply(const ApplyArgs& args) {
  EvaluationMode mode = evaluationModeFromString(args.mode);
  TransferFunction tf;
  if (!args.transferFunction.empty()) tf = readTransferFunction(args.transferFunction);
  for (const auto& text : args.steps) tf.steps.push_back(parseStepArgument(text));
  if (args.transferFunction.empty() && args.steps.empty())
    throw ParameterError("apply: give the chain with --step NAME[:key=value,...] (repeatable) or --tf FILE.json");
  checkWritable(args.output, args.force);

  auto volume = std::make_shared<const Volume>(readVolume(args.input.path, args.input.readOptions()));
  const Grid& grid = volume->grid();
  if (args.channel >= volume->channelCount())
    throw ParameterError("--channel " + std::to_string(args.channel) + ": " + args.input.path + " has " +
                         std::to_string(volume->channelCount()) + " channel(s)");
  std::vector<int> channels;
  if (args.channel >= 0) channels.push_back(args.channel);
  else
    for (int channel = 0; channel < volume->channelCount(); ++channel) channels.push_back(channel);

  SessionOptions options;
  options.mode = mode;
  options.expectedFraction = 1.0;  // apply reads every voxel
  if (!args.memory.empty()) options.memoryBudget = parseMemorySize(args.memory);
  Session session(volume, tf.chain(), options);
  if (args.memory.empty() && mode != EvaluationMode::Reconstruct) {
    // Streaming slab by slab needs, per brick-cached step, the layer of bricks being computed and
    // the layers just below and above it (halos); anything more only lets finished slabs linger.
    size_t cachedSteps = 0;
    for (int channel : channels)
      for (const auto& step : session.evaluation(channel)->steps()) cachedSteps += step.evaluation == "cached";
    const uint64_t layerBytes =
        uint64_t(grid.dims.x) * uint64_t(grid.dims.y) * uint64_t(session.engine()->brickSize()) * sizeof(float);
    session.setMemoryBudget(std::min(defaultMemoryBudget(), std::max<uint64_t>(16ull << 20, cachedSteps * 3 * layerBytes)));
  }

  Volume output(grid, int(channels.size()), VoxelType::F32);
  output.metadata = volume->metadata;
  for (size_t index = 0; index < channels.size(); ++index) {
    const int channel = channels[index];
    Progress progress(channels.size() > 1 ? "channel " + std::to_string(channel) : std::string("applying"));
    progress.update(0);
    auto evaluation = session.evaluation(channel);
    std::span<float> target = output.channel(int(index));
    if (evaluation->fullyMaterialized()) {
      auto values = evaluation->evaluateVolume();
      std::copy(values->begin(), values->end(), target.begin());
    } else {
      // Slabs of one brick layer, bottom to top: each needs only the layer below it in the caches.
      const int64_t slab = session.engine()->brickSize();
      const int64_t sliceVoxels = grid.dims.x * grid.dims.y;
      for (int64_t z = 0; z < grid.dims.z; z += slab) {
        Box box{{0, 0, z}, {grid.dims.x, grid.dims.y, std::min(grid.dims.z, z + slab)}};
        evaluation->evaluate(box, target.subspan(size_t(z * sliceVoxels), size_t(box.voxelCount())), box);
        evaluation->releaseBelow(box.upper.z);
        progress.update(double(box.upper.z) / double(grid.dims.z));
      }
    }
    progress.update(1);
  }

  WriteOptions writeOptions;
  writeOptions.overwrite = args.force;
  writeVolume(output, args.output, writeOptions);

  if (args.stats) {
    nlohmann::json all = nlohmann::json::array();
    for (int channel : channels) all.push_back(toJson(session.stats(channel)));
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
  command->callback([&action, args] { action = [args] { return runApply(*args); }; });
}

}  // namespace fathom::app
