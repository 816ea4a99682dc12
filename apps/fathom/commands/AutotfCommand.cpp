// fathom autotf IN -o TF.json: a transfer function made from the boundary iso-values (the paper's
// Fig. 2b): detected boundary intervals stretched onto bands, the rest suppressed, one colored
// shaded layer per iso-value. Ready for `fathom render IN --tf TF.json`.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "commands/Interrupts.h"
#include "fathom/document/AutoTransferFunction.h"
#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"

namespace fathom::app {
namespace {

struct AutotfArgs {
  InputOptions input;
  std::string output;
  std::vector<int> peaks;
  double sigma = 1;
  int channel = -1;
  bool force = false;
};

int runAutotf(const AutotfArgs& args) {
  checkWritable(args.output, args.force);
  removePartialFilesOnInterrupt(args.output);
  Volume volume = args.input.read();
  IsovalueOptions options;
  options.sigma = args.sigma;
  nlohmann::json document =
      autoTransferFunctionDocument(volume, args.channel, options, args.peaks, "fathom autotf " + args.input.path);
  writeAtomically(args.output, args.force, [&](const std::filesystem::path& temporary) {
    writeFile(temporary, args.output, document.dump(2) + "\n");
  });
  std::string description = document["description"];
  std::printf("%s: %s\n", args.output.c_str(), description.substr(description.find(": ") + 2).c_str());
  return 0;
}

}  // namespace

void addAutotfCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<AutotfArgs>();
  CLI::App* command = app.add_subcommand("autotf", "write a transfer function from the boundary iso-values");
  args->input.add(*command);
  command->add_option("-o,--output", args->output, "transfer-function document to write (.json)")->required();
  command->add_option("--peaks", args->peaks, "keep these peaks (ranks as `fathom isovalues` lists them), e.g. 1,2")
      ->delimiter(',');
  command->add_option("--sigma", args->sigma, "detector scale in voxels: 0 (none) or the gaussian's sigma range (default 1)");
  command->add_option("--channel", args->channel, "only this channel (default: every channel, each with its own layers)");
  command->add_flag("--force", args->force, "replace an existing file");
  command->callback([args, &action] { action = [args] { return runAutotf(*args); }; });
}

}  // namespace fathom::app
