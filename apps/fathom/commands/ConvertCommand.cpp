// fathom convert IN OUT [--chunks N] [--levels auto|N] [--codec blosc|zstd|gzip|none]
//                [--compress none|fast|best] [--force]
// Reads any format fathom reads and writes OUT in the format its name asks for: a TIFF stack to
// OME-Zarr (a pyramid, chunked and compressed) is what microscopists do most.
#include <string>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "commands/Interrupts.h"
#include "commands/ProgressBar.h"
#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/VolumeIO.h"

namespace fathom::app {
namespace {

struct ConvertArgs {
  InputOptions input;
  std::string output;
  int chunks = 64;
  std::string levels = "auto";
  std::string codec = "blosc";
  std::string compress = "none";
  bool force = false;
};

int runConvert(const ConvertArgs& args) {
  // Refused before the input is read: an existing output without --force, or the input itself.
  checkVolumeWritable(args.output, args.force);
  checkNotInput(args.output, args.input.path);
  WriteOptions options;
  options.overwrite = args.force;
  options.chunkSize = args.chunks;
  options.codec = args.codec;
  if (args.levels != "auto") {
    try {
      size_t used = 0;
      options.levels = std::stoi(args.levels, &used);
      if (used != args.levels.size() || options.levels < 1 || options.levels > 16) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw ParameterError("--levels: '" + args.levels + "' is not auto or a number of levels from 1 to 16");
    }
  }
  options.compression = compressionFromFlag(args.compress);
  removePartialFilesOnInterrupt(args.output);
  Volume volume = args.input.read();
  ProgressBar writing("writing " + args.output);
  options.progress = [&](double fraction) { writing.update(fraction); };
  writeVolume(volume, args.output, options);
  return 0;
}

}  // namespace

void addConvertCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* command = app.add_subcommand("convert", "read a volume and write it in another format (e.g. a TIFF stack to OME-Zarr)");
  args->input.add(*command);
  command->add_option("output", args->output, "output (format from the name: .ome.zarr, .nrrd, .tif, ...)")->required();
  command->add_option("--chunks", args->chunks, "OME-Zarr: chunk edge in voxels (default 64)")->check(CLI::Range(8, 1024));
  command->add_option("--levels", args->levels, "OME-Zarr: pyramid levels, or auto (halve until one chunk holds the coarsest)");
  command->add_option("--codec", args->codec, "OME-Zarr: chunk codec blosc (default, LZ4), zstd, gzip or none")
      ->check(CLI::IsMember({"blosc", "zstd", "gzip", "none"}));
  command->add_option("--compress", args->compress, "none (default), fast or best: the codec's level (or NRRD/MetaImage gzip)")
      ->check(CLI::IsMember({"none", "fast", "best"}));
  command->add_flag("--force", args->force, "replace OUT if it exists (a store only by a store)");
  command->callback([&action, args] { action = [args] { return runConvert(*args); }; });
}

}  // namespace fathom::app
