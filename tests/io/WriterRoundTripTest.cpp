// Each writer read back by the matching reader: geometry and float values exactly; existing
// files are never replaced without overwrite.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "IoTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

// A two-channel volume with non-integer values, an oblique orientation and a unit.
Volume sampleVolume(int channels) {
  Grid grid;
  grid.dims = {7, 5, 4};
  // Values exactly representable in float32, since NIfTI-1 stores its matrices as float32.
  grid.spacing = {0.5, 0.75, 2.25};
  grid.origin = {-10.5, 20.25, 3};
  grid.direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  grid.unit = "mm";
  Volume volume(grid, channels, VoxelType::F32);
  for (int c = 0; c < channels; ++c)
    for (int64_t z = 0; z < 4; ++z)
      for (int64_t y = 0; y < 5; ++y)
        for (int64_t x = 0; x < 7; ++x) volume.at(x, y, z, c) = float(std::sin(double(x + 7 * y + 35 * z + 500 * c)) * 1000.0);
  return volume;
}

void expectSame(const Volume& read, const Volume& written, bool orientation = true) {
  ASSERT_EQ(read.dims(), written.dims());
  ASSERT_EQ(read.channelCount(), written.channelCount());
  EXPECT_EQ(read.storedType(), VoxelType::F32);
  for (int axis = 0; axis < 3; ++axis) EXPECT_DOUBLE_EQ(read.grid().spacing[axis], written.grid().spacing[axis]) << axis;
  if (orientation) {
    for (int axis = 0; axis < 3; ++axis) EXPECT_DOUBLE_EQ(read.grid().origin[axis], written.grid().origin[axis]) << axis;
    for (size_t index = 0; index < 9; ++index)
      EXPECT_NEAR(read.grid().direction[index], written.grid().direction[index], 1e-15) << index;
  }
  EXPECT_EQ(read.grid().unit, written.grid().unit);
  for (int c = 0; c < written.channelCount(); ++c) {
    auto a = read.channel(c), b = written.channel(c);
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << "channel " << c;
  }
}

struct WriterCase {
  const char* file;
  bool compress;
  bool keepsOrientation;
  bool keepsUnit;
};

class WriterRoundTrip : public ::testing::TestWithParam<WriterCase> {};

TEST_P(WriterRoundTrip, ReadsBackExactly) {
  const WriterCase& param = GetParam();
  for (int channels : {1, 2}) {
    auto folder = test::temporaryDirectory(std::string("write-") + std::to_string(channels) + "-" + param.file);
    Volume volume = sampleVolume(channels);
    if (!param.keepsUnit) volume.grid().unit = "µm";
    // TIFF stores x/y spacing as a rational pixels-per-unit: use spacings whose inverse is exact.
    if (!param.keepsOrientation) volume.grid().spacing = {0.5, 0.25, 2.25};
    WriteOptions options;
    options.compression = param.compress ? WriteOptions::Compression::Best : WriteOptions::Compression::None;
    writeVolume(volume, folder / param.file, options);
    Volume read = readVolume(folder / param.file);
    if (!param.keepsOrientation) {
      volume.grid().direction = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      volume.grid().origin = {};
    }
    if (!param.keepsUnit) read.grid().unit = "µm";
    expectSame(read, volume, param.keepsOrientation);
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, WriterRoundTrip,
                         ::testing::Values(WriterCase{"a.nrrd", true, true, true}, WriterCase{"b.nrrd", false, true, true},
                                           WriterCase{"a.mha", true, true, false}, WriterCase{"b.mhd", true, true, false},
                                           WriterCase{"c.mhd", false, true, false}, WriterCase{"a.nii", false, true, true},
                                           WriterCase{"a.nii.gz", true, true, true}, WriterCase{"a.tif", true, false, true},
                                           WriterCase{"b.tif", false, false, true}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           for (char& c : name)
                             if (c == '.') c = '_';
                           return name;
                         });

// Volumes larger than one written piece (8 MiB) and than one compressed block (1 MiB): channels
// interleaved piece by piece, blocks compressed in parallel, each read back exactly.
TEST(WriterRoundTrip, VolumesOfManyPiecesReadBackExactly) {
  Grid grid;
  grid.dims = {256, 256, 21};
  grid.spacing = {0.5, 0.5, 2};
  Volume volume(grid, 2, VoxelType::F32);
  for (int c = 0; c < 2; ++c)
    for (int64_t voxel = 0; voxel < volume.voxelCount(); ++voxel)
      volume.channel(c)[size_t(voxel)] = float(std::sin(double(voxel) * 0.001 + c) * 1000.0);
  auto folder = test::temporaryDirectory("write-many-pieces");
  for (const char* name : {"a.nrrd", "b.nrrd", "a.mha", "b.mhd", "a.nii", "a.nii.gz"})
    for (auto compression : {WriteOptions::Compression::None, WriteOptions::Compression::Fast}) {
      WriteOptions options;
      options.overwrite = true;
      options.compression = compression;
      writeVolume(volume, folder / name, options);
      Volume read = readVolume(folder / name);
      ASSERT_EQ(read.channelCount(), 2) << name;
      for (int c = 0; c < 2; ++c)
        EXPECT_TRUE(std::ranges::equal(read.channel(c), volume.channel(c))) << name << " channel " << c;
    }
}

TEST(WriterRoundTrip, TiffKeepsMicronSpacingForImageJ) {
  auto folder = test::temporaryDirectory("write-tiff-um");
  Volume volume = sampleVolume(2);
  volume.grid().unit = "µm";
  volume.grid().spacing = {0.25, 0.25, 1.5};
  writeVolume(volume, folder / "a.tif");
  Volume read = readVolume(folder / "a.tif");
  EXPECT_EQ(read.grid().unit, "µm");
  EXPECT_EQ(read.grid().spacing, (Vec3{0.25, 0.25, 1.5}));
  EXPECT_EQ(read.metadata.at("tiff.layout"), "imagej");
  EXPECT_NE(read.metadata.at("tiff.description").find("hyperstack=true"), std::string::npos);
}

TEST(WriterRoundTrip, NiftiTurnsLpsIntoRas) {
  auto folder = test::temporaryDirectory("write-lps");
  Volume volume = sampleVolume(1);
  volume.metadata["space"] = "LPS";
  writeVolume(volume, folder / "a.nii");
  Volume read = readVolume(folder / "a.nii");
  EXPECT_EQ(read.grid().origin, (Vec3{10.5, -20.25, 3}));
  EXPECT_DOUBLE_EQ(read.grid().direction[3], -1);  // x axis: LPS +y is RAS -y
}

TEST(WriterRoundTrip, NeverReplacesAnExistingFileUnlessAsked) {
  auto folder = test::temporaryDirectory("write-clobber");
  Volume volume = sampleVolume(1);
  for (const char* name : {"a.nrrd", "a.mha", "a.mhd", "a.nii.gz", "a.tif"}) {
    test::writeText(folder / name, "precious");
    EXPECT_THROW(writeVolume(volume, folder / name), IoError) << name;
    EXPECT_EQ(std::filesystem::file_size(folder / name), 8u) << name;
    WriteOptions options;
    options.overwrite = true;
    writeVolume(volume, folder / name, options);
    Volume read = readVolume(folder / name);
    ASSERT_EQ(read.dims(), volume.dims());
    EXPECT_TRUE(std::equal(read.channel(0).begin(), read.channel(0).end(), volume.channel(0).begin())) << name;
  }
  // No temporary files are left behind.
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    EXPECT_EQ(entry.path().filename().string().find(".fathom-partial"), std::string::npos) << entry.path();
  EXPECT_THROW(writeVolume(volume, folder / "a.xyz"), ParameterError);
  EXPECT_THROW(writeVolume(volume, folder / "missing-folder" / "a.nrrd"), IoError);
}

// /dev/full answers every write with ENOSPC, as a full disk does.
TEST(WriterRoundTrip, AFullDiskIsReportedUnderTheUsersNameWithTheReason) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const std::vector<uint8_t> bytes(4096, 7);
  try {
    writeFile("/dev/full", "out.nrrd", {bytes});
    FAIL() << "writing to /dev/full succeeded";
  } catch (const IoError& error) {
    EXPECT_STREQ(error.what(), "out.nrrd: write failed: no space left on the device");
  }
}

TEST(WriterRoundTrip, AFailedWriteNamesTheOutputNotItsTemporary) {
  auto folder = test::temporaryDirectory("write-names");
  try {
    writeAtomically(folder / "out.tif", false, [](const std::filesystem::path& temporary) {
      test::writeText(temporary, "half");
      throw IoError(temporary.string() + ": cannot write TIFF row");
    });
    FAIL() << "the write's exception was swallowed";
  } catch (const IoError& error) {
    EXPECT_EQ(std::string(error.what()), (folder / "out.tif").string() + ": cannot write TIFF row");
  }
  EXPECT_TRUE(std::filesystem::is_empty(folder)) << "the temporary was left behind";
}

}  // namespace
}  // namespace fathom
