// fathom render IN -o OUT.png: a volume rendering of the processed field (one coloring per
// channel), optionally a turntable of frames, with --stats as JSON.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "commands/Interrupts.h"
#include "commands/SettingFlags.h"
#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"
#include "fathom/io/OutputFile.h"
#include "fathom/pipeline/EvaluationMode.h"
#include "fathom/scene/ChannelDisplays.h"
#include "fathom/scene/DefaultView.h"
#include "fathom/scene/RenderScene.h"
#include "fathom/render/Colormap.h"
#include "fathom/render/ScaleBar.h"
#include "fathom/render/VolumeRenderer.h"

namespace fathom::app {
namespace {

struct RenderArgs {
  InputOptions input;
  std::string output;
  std::vector<std::string> steps;
  std::string transferFunction;
  std::optional<std::string> evaluation;
  std::unique_ptr<SettingFlags<RenderSettings>> renderFlags;
  std::unique_ptr<SettingFlags<ColoringSettings>> coloringFlags;
  std::optional<int> channel;
  bool stats = false, force = false, preview = false, scaleBar = false;
  int turntable = 0;
  int samples = 1;
  int jpegQuality = 90;
};

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::filesystem::path framePath(const std::filesystem::path& output, int frame) {
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%03d", frame);
  std::filesystem::path path = output;
  path.replace_filename(output.stem().string() + suffix + output.extension().string());
  return path;
}

int runRender(const RenderArgs& args) {
  auto start = std::chrono::steady_clock::now();
  TransferFunction tf;
  if (!args.transferFunction.empty()) tf = readTransferFunction(args.transferFunction);
  for (const auto& text : args.steps) tf.steps.push_back(parseStepArgument(text));
  std::filesystem::path output = args.output;
  checkImageExtension(output);
  // Every frame's name is checked before the first is rendered, so a turntable never stops
  // half-way at an existing frame and leaves the frames before it.
  if (args.turntable == 0) checkWritable(output, args.force);
  for (int frame = 0; frame < args.turntable; ++frame) checkWritable(framePath(output, frame), args.force);
  removePartialFilesOnInterrupt(output);
  auto volume = std::make_shared<const Volume>(args.input.read());
  double readSeconds = secondsSince(start);

  int channels = volume->channelCount();
  if (args.channel && (*args.channel < 0 || *args.channel >= channels))
    throw ParameterError("--channel " + std::to_string(*args.channel) + ": " + args.input.path + " has " +
                         std::to_string(channels) + " channel(s)");
  SessionOptions options;
  options.mode = evaluationModeFromString(args.evaluation ? *args.evaluation : "integrated");
  // The command line overrides the document's coloring and render sections (before the scene is
  // made: the default coloring depends on the mode).
  RenderSettings flagged = tf.renderSettings();
  auto displays = std::make_shared<ChannelDisplays>(volume);
  applyDefaultView(flagged, tf.render, *volume, displays.get());
  args.renderFlags->apply(flagged);
  tf.render = renderSettingsTable().write(flagged);
  RenderScene scene = makeRenderScene(
      volume, tf, options,
      [&](int channel, ColoringSettings& coloring) {
        args.coloringFlags->apply(coloring);
        if (args.channel) coloring.visible = *args.channel == channel;
      },
      displays);
  RenderSettings& settings = scene.settings;
  if (settings.mode == "iso" && settings.isoValues.empty())
    throw ParameterError("render: --mode iso needs --iso V[,V...] (or iso_values in the document's render section)");
  std::vector<RenderChannel> renderChannels = args.preview ? scene.previewChannels() : scene.channels;
  std::vector<bool> visible;
  for (const RenderChannel& channel : renderChannels) visible.push_back(channel.coloring.visible);
  auto prepareStart = std::chrono::steady_clock::now();
  VolumeRenderer renderer(std::move(renderChannels), args.preview ? scene.session->previewFactor() : 1);
  double setupSeconds = secondsSince(prepareStart);

  int frames = std::max(1, args.turntable);
  RenderStats total;
  double encodeSeconds = 0;
  for (int frame = 0; frame < frames; ++frame) {
    RenderSettings frameSettings = settings;
    if (args.turntable > 0) frameSettings.view.azimuth = settings.view.azimuth + 360.0 * frame / frames;
    RenderStats stats;
    Image image = renderer.renderSamples(frameSettings, args.samples, &stats);
    total.accumulate(stats);
    if (args.scaleBar)
      drawScaleBar(image, centerPixelSize(frameSettings, volume->grid()),
                   volume->grid().unit, frameSettings.view.perspective);
    auto encodeStart = std::chrono::steady_clock::now();
    std::filesystem::path path = args.turntable > 0 ? framePath(output, frame) : output;
    writeImage(image, path, args.force, args.jpegQuality);
    encodeSeconds += secondsSince(encodeStart);
  }

  if (args.stats) {
    nlohmann::json stats;
    stats["input"] = args.input.path;
    stats["output"] = args.output;
    stats["mode"] = settings.mode;
    stats["evaluation"] = std::string(toString(options.mode));
    if (args.preview) stats["preview_factor"] = scene.session->previewFactor();
    stats["image"] = {settings.view.width, settings.view.height};
    stats["frames"] = frames;
    stats["threads"] = threadCount();
    stats["seconds"] = {{"read", readSeconds}, {"setup", setupSeconds + total.prepareSeconds}, {"trace", total.traceSeconds},
                        {"encode", encodeSeconds}, {"total", secondsSince(start)}};
    stats["rays"] = total.rays;
    stats["samples"] = total.samples;
    stats["skipped_samples"] = total.skippedSamples;
    stats["samples_per_second"] = total.traceSeconds > 0 ? double(total.samples) / total.traceSeconds : 0.0;
    stats["fraction_touched"] = total.touchedFraction();
    // What the engine computed for the rays, per visible channel and step (the full level's
    // session: a preview's level has an engine of its own).
    stats["engine"] = nlohmann::json::array();
    for (int channel = 0; channel < channels && !args.preview; ++channel)
      if (visible[size_t(channel)]) stats["engine"].push_back(toJson(scene.session->stats(channel)));
    std::cout << stats.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* command = app.add_subcommand("render", "render a volume (through a transfer function) to PNG or JPEG");
  args->input.add(*command);
  command->add_option("-o,--output", args->output, "image to write (.png, .jpg); with --turntable, OUT_000.png ...")
      ->required();
  command->add_option("--step", args->steps, "a processing step, e.g. gaussian:sigma=1.5 (repeatable, in order)");
  command->add_option("--tf", args->transferFunction, "transfer-function document (JSON)");
  command->add_option("--eval", args->evaluation, "evaluation: reconstruct, integrated, hybrid")
      ->check(CLI::IsMember({"reconstruct", "integrated", "hybrid"}));
  // Every render and coloring setting's flag, from their descriptions (fathom settings).
  args->renderFlags = std::make_unique<SettingFlags<RenderSettings>>(*command, renderSettingsTable());
  args->coloringFlags = std::make_unique<SettingFlags<ColoringSettings>>(*command, coloringSettingsTable());
  command->add_option("--channel", args->channel, "render only this channel (default: all, composited)");
  command->add_option("--turntable", args->turntable, "write N frames around the volume (OUT_000.png ...), at most 3600")
      ->check(CLI::Range(0, 3600));
  command->add_option("--samples", args->samples,
                      "average N frames with different ray offsets (1..64): less grain on surfaces, N times the time")
      ->check(CLI::Range(1, 64));
  command->add_option("--jpeg-quality", args->jpegQuality, "JPEG quality 1..100 (default 90)")->check(CLI::Range(1, 100));
  command->add_flag("--preview", args->preview,
                    "render the preview level: the volume downsampled (2x for 256^3), the chain's voxel lengths scaled");
  command->add_flag("--scale-bar", args->scaleBar,
                    "draw a scale bar in the volume's physical unit (exact when orthographic, at the center otherwise)");
  command->add_flag("--stats", args->stats, "print timings and work counts as JSON");
  command->add_flag("--force", args->force, "overwrite existing images");
  command->callback([args, &action] { action = [args] { return runRender(*args); }; });
}

}  // namespace fathom::app
