#pragma once
// Helpers shared by the test suites: where the real data lives, and small generated volumes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "fathom/volume/Volume.h"

namespace fathom::test {

// ../shared/data/<relative>; the calling test is skipped (not failed) when it is absent.
std::filesystem::path sharedData(const std::string& relative);
#define FATHOM_REQUIRE_SHARED(path_var, relative)                                    \
  const std::filesystem::path path_var = ::fathom::test::sharedData(relative);       \
  if (!std::filesystem::exists(path_var)) GTEST_SKIP() << "no shared data: " << path_var

// A fresh, empty temporary directory removed at the end of the test program.
std::filesystem::path temporaryDirectory(const std::string& name);

// Runs the fathom command with `arguments` (a shell-quoted string); returns its exit status and
// fills stdout/stderr when given.
int runFathom(const std::string& arguments, std::string* out = nullptr, std::string* err = nullptr);

// Generated volumes: f(x,y,z) for each voxel.
template <class F>
Volume makeVolume(Index3 dims, F&& value, Vec3 spacing = {1, 1, 1}) {
  Grid grid;
  grid.dims = dims;
  grid.spacing = spacing;
  Volume volume(grid, 1, VoxelType::F32);
  for (int64_t z = 0; z < dims.z; ++z)
    for (int64_t y = 0; y < dims.y; ++y)
      for (int64_t x = 0; x < dims.x; ++x) volume.at(x, y, z) = float(value(x, y, z));
  return volume;
}

// Uniform noise in [0, 1) from a fixed seed.
Volume makeNoiseVolume(Index3 dims, uint32_t seed);

}  // namespace fathom::test
