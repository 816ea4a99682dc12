// fathom info FILE [--json]: what the file holds and how its values are distributed.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "fathom/core/Memory.h"
#include "fathom/volume/Statistics.h"

namespace fathom::app {
namespace {

struct InfoArgs {
  InputOptions input;
  bool json = false;
};

nlohmann::json statisticsJson(const Statistics& stats) {
  nlohmann::json quantiles = nlohmann::json::object();
  for (size_t index = 0; index < stats.levels.size(); ++index) {
    char key[16];
    std::snprintf(key, sizeof key, "p%g", stats.levels[index] * 100);
    quantiles[key] = stats.quantiles[index];
  }
  return {{"min", stats.min}, {"max", stats.max}, {"mean", stats.mean}, {"std", stats.std},
          {"quantiles", quantiles}, {"non_finite", stats.nonFiniteCount}};
}

int runInfo(const InfoArgs& args) {
  Volume volume = readVolume(args.input.path, args.input.readOptions());
  const Grid& grid = volume.grid();

  // Statistics over all channels together, and per channel when there are several.
  std::vector<float> all;
  std::span<const float> values = volume.channel(0);
  if (volume.channelCount() > 1) {
    all.reserve(size_t(volume.voxelCount()) * size_t(volume.channelCount()));
    for (int channel = 0; channel < volume.channelCount(); ++channel)
      all.insert(all.end(), volume.channel(channel).begin(), volume.channel(channel).end());
    values = all;
  }
  Statistics stats = computeStatistics(values);

  nlohmann::json info;
  info["file"] = args.input.path;
  info["dims"] = {grid.dims.x, grid.dims.y, grid.dims.z};
  info["type"] = std::string(toString(volume.storedType()));
  info["spacing"] = {grid.spacing.x, grid.spacing.y, grid.spacing.z};
  info["unit"] = grid.unit;
  info["origin"] = {grid.origin.x, grid.origin.y, grid.origin.z};
  info["direction"] = grid.direction;
  info["channels"] = volume.channelCount();
  // Keep the object alive: a range-for over items() of a temporary reads freed memory.
  nlohmann::json summary = statisticsJson(stats);
  for (auto& [key, value] : summary.items()) info[key] = value;
  if (volume.channelCount() > 1) {
    info["channel_stats"] = nlohmann::json::array();
    for (int channel = 0; channel < volume.channelCount(); ++channel)
      info["channel_stats"].push_back(statisticsJson(computeStatistics(volume.channel(channel))));
  }
  info["memory_bytes"] = volume.memoryBytes();
  info["stored_bytes"] = volume.storedBytes();
  info["metadata"] = volume.metadata;

  if (args.json) {
    std::cout << info.dump(2) << "\n";
    return 0;
  }
  auto unit = grid.unit.empty() ? std::string("(no unit)") : grid.unit;
  std::printf("file        %s\n", args.input.path.c_str());
  std::printf("dimensions  %lld x %lld x %lld voxels, %d channel%s\n", (long long)grid.dims.x,
              (long long)grid.dims.y, (long long)grid.dims.z, volume.channelCount(),
              volume.channelCount() == 1 ? "" : "s");
  std::printf("voxel type  %s\n", std::string(toString(volume.storedType())).c_str());
  std::printf("spacing     %g x %g x %g %s\n", grid.spacing.x, grid.spacing.y, grid.spacing.z, unit.c_str());
  std::printf("origin      %g, %g, %g\n", grid.origin.x, grid.origin.y, grid.origin.z);
  if (grid.hasOrientation()) {
    const auto& d = grid.direction;
    std::printf("orientation [%g %g %g; %g %g %g; %g %g %g] (columns: index axes)\n", d[0], d[1], d[2], d[3], d[4],
                d[5], d[6], d[7], d[8]);
  }
  std::printf("value range %g .. %g\n", stats.min, stats.max);
  std::printf("mean / std  %g / %g\n", stats.mean, stats.std);
  std::printf("quantiles  ");
  for (size_t index = 0; index < stats.levels.size(); ++index)
    std::printf(" p%g=%g", stats.levels[index] * 100, stats.quantiles[index]);
  std::printf("\n");
  if (stats.nonFiniteCount) std::printf("non-finite  %lld voxels (NaN/inf)\n", (long long)stats.nonFiniteCount);
  if (volume.channelCount() > 1)
    for (int channel = 0; channel < volume.channelCount(); ++channel) {
      Statistics channelStats = computeStatistics(volume.channel(channel), {});
      std::printf("channel %-3d range %g .. %g, mean %g, std %g\n", channel, channelStats.min, channelStats.max,
                  channelStats.mean, channelStats.std);
    }
  std::printf("memory      %s as float32 (%s as stored)\n", formatBytes(volume.memoryBytes()).c_str(),
              formatBytes(volume.storedBytes()).c_str());
  return 0;
}

}  // namespace

void addInfoCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* command = app.add_subcommand("info", "describe a volume: geometry, voxel type, value statistics");
  args->input.add(*command);
  command->add_flag("--json", args->json, "print one JSON object");
  command->callback([args, &action] { action = [args] { return runInfo(*args); }; });
}

}  // namespace fathom::app
