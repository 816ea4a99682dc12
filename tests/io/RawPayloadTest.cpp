// Raw payloads of several MiB, which the readers decode straight from their files in parallel
// pieces of 1 MiB: every voxel in its place across piece and file boundaries, channels
// interleaved and planar, byte order, skips, and files cut short.
#include <gtest/gtest.h>

#include <cstring>

#include "IoTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

const Index3 kDims{320, 256, 14};  // 1146880 voxels: 2.2 MiB a channel as u16

// Position-dependent values that differ from those of the neighbouring pieces and channels.
uint16_t valueAt(int64_t voxel, int channel) { return uint16_t((voxel * 7 + channel * 13) % 65521); }

std::vector<uint8_t> u16Bytes(int64_t firstVoxel, int64_t voxels, int channels, bool bigEndian) {
  std::vector<uint8_t> bytes;
  bytes.reserve(size_t(voxels * channels * 2));
  for (int64_t voxel = firstVoxel; voxel < firstVoxel + voxels; ++voxel)
    for (int channel = 0; channel < channels; ++channel) {
      uint16_t value = valueAt(voxel, channel);
      bytes.push_back(uint8_t(bigEndian ? value >> 8 : value & 0xff));
      bytes.push_back(uint8_t(bigEndian ? value & 0xff : value >> 8));
    }
  return bytes;
}

void expectValues(const Volume& volume, int channels) {
  ASSERT_EQ(volume.dims(), kDims);
  ASSERT_EQ(volume.channelCount(), channels);
  int64_t wrong = 0;
  for (int channel = 0; channel < channels; ++channel) {
    auto values = volume.channel(channel);
    for (int64_t voxel = 0; voxel < volume.voxelCount(); ++voxel)
      if (values[size_t(voxel)] != float(valueAt(voxel, channel)) && wrong++ < 3)
        ADD_FAILURE() << "voxel " << voxel << " channel " << channel << ": " << values[size_t(voxel)];
  }
  EXPECT_EQ(wrong, 0);
}

std::string sizes(int channels) {
  return (channels > 1 ? std::to_string(channels) + " " : std::string()) + std::to_string(kDims.x) + " " +
         std::to_string(kDims.y) + " " + std::to_string(kDims.z);
}

TEST(RawPayload, NrrdAttachedBigEndianWithInterleavedChannels) {
  auto folder = test::temporaryDirectory("raw-nrrd-attached");
  const int64_t voxels = kDims.x * kDims.y * kDims.z;
  std::string header = "NRRD0004\ntype: uint16\ndimension: 4\nsizes: " + sizes(2) +
                       "\nkinds: vector domain domain domain\nendian: big\nencoding: raw\n\n";
  test::writeBytes(folder / "a.nrrd", test::concat(header, u16Bytes(0, voxels, 2, true)));
  expectValues(readVolume(folder / "a.nrrd"), 2);
}

TEST(RawPayload, NrrdDetachedInTwoFilesFromTheirEnds) {
  auto folder = test::temporaryDirectory("raw-nrrd-detached");
  const int64_t half = kDims.x * kDims.y * kDims.z / 2;
  // "byte skip: -1": each file's data is its last bytes, whatever header precedes it.
  test::writeBytes(folder / "a.raw", test::concat("some header of its own", u16Bytes(0, half, 1, false)));
  test::writeBytes(folder / "b.raw", test::concat("another", u16Bytes(half, half, 1, false)));
  test::writeText(folder / "a.nhdr", "NRRD0004\ntype: uint16\ndimension: 3\nsizes: " + sizes(1) +
                                         "\nendian: little\nencoding: raw\nbyte skip: -1\ndata file: LIST\na.raw\nb.raw\n");
  expectValues(readVolume(folder / "a.nhdr"), 1);
}

TEST(RawPayload, MetaImageLocalAndRaw) {
  auto folder = test::temporaryDirectory("raw-metaimage");
  const int64_t voxels = kDims.x * kDims.y * kDims.z;
  std::string header = "ObjectType = Image\nNDims = 3\nDimSize = " + sizes(1) +
                       "\nElementType = MET_USHORT\nBinaryDataByteOrderMSB = False\n";
  test::writeBytes(folder / "a.mha", test::concat(header + "ElementDataFile = LOCAL\n", u16Bytes(0, voxels, 1, false)));
  expectValues(readVolume(folder / "a.mha"), 1);
  test::writeBytes(folder / "b.raw", test::concat("0123456789", u16Bytes(0, voxels, 1, false)));
  test::writeText(folder / "b.mhd", header + "HeaderSize = 10\nElementDataFile = b.raw\n");
  expectValues(readVolume(folder / "b.mhd"), 1);
}

TEST(RawPayload, NiftiVolumesArePlanarChannels) {
  auto folder = test::temporaryDirectory("raw-nifti");
  Grid grid;
  grid.dims = kDims;
  Volume volume(grid, 3, VoxelType::U16);
  for (int channel = 0; channel < 3; ++channel)
    for (int64_t voxel = 0; voxel < volume.voxelCount(); ++voxel) volume.channel(channel)[size_t(voxel)] = valueAt(voxel, channel);
  writeVolume(volume, folder / "a.nii");
  expectValues(readVolume(folder / "a.nii"), 3);
}

TEST(RawPayload, AFileCutShortIsRefusedNamingIt) {
  auto folder = test::temporaryDirectory("raw-short");
  const int64_t voxels = kDims.x * kDims.y * kDims.z;
  std::vector<uint8_t> data = u16Bytes(0, voxels, 1, false);
  data.resize(data.size() - 1);
  test::writeBytes(folder / "a.nrrd",
                   test::concat("NRRD0004\ntype: uint16\ndimension: 3\nsizes: " + sizes(1) + "\nencoding: raw\n\n", data));
  try {
    readVolume(folder / "a.nrrd");
    FAIL() << "read a file one byte short";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("a.nrrd: truncated"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace fathom
