// fathom render and fathom slice from the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include "TestData.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/image/Image.h"
#include "ImageCompare.h"

namespace fathom {
namespace {

std::filesystem::path writeBall(const std::filesystem::path& directory, Vec3 spacing = {1, 1, 1}) {
  Volume volume = test::makeVolume({24, 20, 16}, [](int64_t x, int64_t y, int64_t z) {
    double r2 = (x - 11.5) * (x - 11.5) + (y - 9.5) * (y - 9.5) + (z - 7.5) * (z - 7.5);
    return 100 * std::exp(-r2 / 30);
  }, spacing);
  auto path = directory / "ball.nrrd";
  writeVolume(volume, path);
  return path;
}

TEST(RenderCommand, WritesAnImageAndStats) {
  auto directory = test::temporaryDirectory("render-command");
  auto input = writeBall(directory);
  auto output = directory / "ball.png";
  std::string out, err;
  int status = test::runFathom("render '" + input.string() + "' -o '" + output.string() +
                                   "' --size 64x48 --mode dvr --colormap magma --eval integrated --stats",
                               &out, &err);
  ASSERT_EQ(status, 0) << err;
  Image image = readPng(output);
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 48);
  auto stats = nlohmann::json::parse(out);
  EXPECT_GT(stats["samples"].get<int64_t>(), 0);
  EXPECT_EQ(stats["evaluation"], "integrated");
  EXPECT_TRUE(stats["seconds"].contains("trace"));
  // Without --force an existing image is kept.
  EXPECT_EQ(test::runFathom("render '" + input.string() + "' -o '" + output.string() + "'", nullptr, &err), 2);
}

// A volume above the preview level's 128^3 voxels previews at half resolution, and the preview
// shows the picture the full level gives.
TEST(RenderCommand, PreviewRendersTheCoarserLevel) {
  auto directory = test::temporaryDirectory("render-preview");
  Volume volume = test::makeVolume({150, 140, 110}, [](int64_t x, int64_t y, int64_t z) {
    double r2 = (x - 74.5) * (x - 74.5) + (y - 69.5) * (y - 69.5) + (z - 54.5) * (z - 54.5);
    return 100 * std::exp(-r2 / 900);
  });
  volume.setStoredType(VoxelType::U8);
  auto input = directory / "big-ball.nrrd";
  writeVolume(volume, input);
  const std::string common = "' --size 64x64 --step gaussian:sigma=2 --range 0,100 --stats";
  std::string out, err;
  ASSERT_EQ(test::runFathom("render '" + input.string() + "' -o '" + (directory / "full.png").string() + common, &out, &err), 0)
      << err;
  EXPECT_FALSE(nlohmann::json::parse(out).contains("preview_factor"));
  ASSERT_EQ(test::runFathom("render '" + input.string() + "' -o '" + (directory / "preview.png").string() + common +
                                " --preview",
                            &out, &err),
            0)
      << err;
  EXPECT_EQ(nlohmann::json::parse(out)["preview_factor"], 2);
  const ImageDifference difference = compareImages(readPng(directory / "full.png"), readPng(directory / "preview.png"));
  EXPECT_GT(difference.ssim, 0.95);
  EXPECT_LT(difference.meanAbsoluteDifference, 2.0);
}

TEST(RenderCommand, TurntableWritesNumberedFrames) {
  auto directory = test::temporaryDirectory("render-turntable");
  auto input = writeBall(directory);
  std::string err;
  ASSERT_EQ(test::runFathom("render '" + input.string() + "' -o '" + (directory / "spin.png").string() +
                                "' --size 32x32 --turntable 3 --mode mip",
                            nullptr, &err),
            0)
      << err;
  for (const char* name : {"spin_000.png", "spin_001.png", "spin_002.png"})
    EXPECT_TRUE(std::filesystem::exists(directory / name)) << name;
}

TEST(RenderCommand, BadOptionsAreUsageErrors) {
  auto directory = test::temporaryDirectory("render-bad");
  auto input = writeBall(directory);
  std::string err;
  EXPECT_EQ(test::runFathom("render '" + input.string() + "' -o '" + (directory / "a.png").string() +
                                "' --colormap virdis",
                            nullptr, &err),
            2);
  EXPECT_NE(err.find("unknown colormap"), std::string::npos) << err;
  EXPECT_EQ(test::runFathom("render '" + input.string() + "' -o '" + (directory / "b.png").string() + "' --mode iso",
                            nullptr, &err),
            2);
  EXPECT_NE(err.find("--iso"), std::string::npos) << err;
}

// The flags come from the setting tables: the range a document allows is the range the command
// line allows, and a refusal names the flag (exit 2, one line).
TEST(RenderCommand, FlagsTakeTheDocumentsRanges) {
  auto directory = test::temporaryDirectory("render-ranges");
  auto input = writeBall(directory);
  auto run = [&](const std::string& flags, std::string* err = nullptr) {
    std::filesystem::remove(directory / "r.png");
    return test::runFathom("render '" + input.string() + "' -o '" + (directory / "r.png").string() + "' --size 32x32 " + flags,
                           nullptr, err);
  };
  EXPECT_EQ(run("--fov 175"), 0);  // [1, 170] before, where a document allowed (0, 180)
  EXPECT_EQ(run("--projection orthographic --iso 1 --iso 2 --mode iso --jitter off"), 0);
  std::string err;
  for (const char* bad : {"--fov 180", "--size 0x5", "--elevation 91", "--azimuth nan", "--range 5,1", "--zoom 0",
                          "--shading maybe", "--background mauve", "--clip-planes 0,0,0,1"}) {
    EXPECT_EQ(run(bad, &err), 2) << bad;
    std::string flag = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_EQ(err.rfind("fathom: " + flag, 0), 0u) << bad << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}

// A turntable checks every frame's name first: one existing frame stops it before anything is
// written, and a number of frames nobody means (100000) is refused at once.
TEST(RenderCommand, TurntableWritesAllFramesOrNone) {
  auto directory = test::temporaryDirectory("render-turntable-none");
  auto input = writeBall(directory);
  const std::string command = "render '" + input.string() + "' -o '" + (directory / "spin.png").string() + "' --size 8x8";
  { std::ofstream(directory / "spin_002.png") << "mine"; }
  std::string err;
  EXPECT_EQ(test::runFathom(command + " --turntable 3", nullptr, &err), 2);
  EXPECT_NE(err.find("spin_002.png"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(directory / "spin_000.png"));
  EXPECT_FALSE(std::filesystem::exists(directory / "spin_001.png"));
  EXPECT_EQ(test::runFathom(command + " --turntable 100000", nullptr, &err), 2);
  EXPECT_FALSE(std::filesystem::exists(directory / "spin_000.png"));
}

TEST(SliceCommand, KeepsThePhysicalAspectRatio) {
  auto directory = test::temporaryDirectory("slice-command");
  auto input = writeBall(directory, {1, 1, 3});
  auto output = directory / "slice.png";
  std::string err;
  ASSERT_EQ(test::runFathom("slice '" + input.string() + "' --axis y --index 10 -o '" + output.string() + "'", nullptr,
                            &err),
            0)
      << err;
  Image image = readPng(output);
  EXPECT_EQ(image.width, 24);       // x
  EXPECT_EQ(image.height, 16 * 3);  // z, three times as far apart
  // The ball's center row is the brightest (grey colormap over the data's range).
  EXPECT_GT(image.pixel(12, 24)[0], 200);
  EXPECT_LT(image.pixel(0, 0)[0], 60);
}

}  // namespace
}  // namespace fathom
