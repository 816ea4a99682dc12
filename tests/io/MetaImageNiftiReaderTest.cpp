// MetaImage and NIfTI files written by hand: compressed and separate data, slice patterns,
// channels, orientation; NIfTI-2, big-endian headers, intensity scaling, qform-only geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "IoTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/Compression.h"
#include "fathom/io/Endian.h"
#include "fathom/io/NiftiReader.h"
#include "fathom/io/ParallelDeflate.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

using test::concat;
using test::expectRamp;
using test::rampBytes;
using test::writeBytes;
using test::writeText;

const Index3 kDims{5, 4, 3};

TEST(MetaImageReader, LocalCompressedWithOrientationAndChannels) {
  auto folder = test::temporaryDirectory("mha-zlib");
  auto data = zlibBytes(rampBytes<int16_t>(kDims, 2), "test");
  std::string text = "ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\nElementType = MET_SHORT\n"
                     "ElementNumberOfChannels = 2\nElementSpacing = 0.5 1 2\nOffset = 1 2 3\n"
                     "TransformMatrix = 0 1 0 -1 0 0 0 0 1\nCompressedData = True\nCompressedDataSize = " +
                     std::to_string(data.size()) + "\nElementDataFile = LOCAL\n";
  writeBytes(folder / "a.mha", concat(text, data));
  Volume volume = readVolume(folder / "a.mha");
  expectRamp(volume, kDims, 2);
  EXPECT_EQ(volume.grid().spacing, (Vec3{0.5, 1, 2}));
  EXPECT_EQ(volume.grid().origin, (Vec3{1, 2, 3}));
  // TransformMatrix lists one axis direction after another: x → (0,1,0), y → (-1,0,0).
  EXPECT_EQ(volume.grid().direction, (std::array<double, 9>{0, -1, 0, 1, 0, 0, 0, 0, 1}));
}

TEST(MetaImageReader, SeparateZrawBigEndian) {
  auto folder = test::temporaryDirectory("mhd-zraw");
  writeBytes(folder / "a.zraw", zlibBytes(rampBytes<float>(kDims, 1, true), "test"));
  writeText(folder / "a.mhd", "NDims = 3\nDimSize = 5 4 3\nElementType = MET_FLOAT\nElementByteOrderMSB = True\n"
                              "CompressedData = True\nElementDataFile = a.zraw\n");
  expectRamp(readVolume(folder / "a.mhd"), kDims);
}

TEST(MetaImageReader, SlicePatternWithHeaderSizeAndList) {
  auto folder = test::temporaryDirectory("mhd-pattern");
  auto bytes = rampBytes<uint16_t>(kDims);
  size_t slice = bytes.size() / 3;
  for (int z = 0; z < 3; ++z) {
    char name[32];
    std::snprintf(name, sizeof name, "img%03d.raw", z + 1);
    writeBytes(folder / name, concat("HDR!", {bytes.begin() + ptrdiff_t(z * slice), bytes.begin() + ptrdiff_t((z + 1) * slice)}));
  }
  writeText(folder / "a.mhd", "NDims = 3\nDimSize = 5 4 3\nElementType = MET_USHORT\nHeaderSize = 4\n"
                              "ElementDataFile = img%03d.raw 1 3 1\n");
  expectRamp(readVolume(folder / "a.mhd"), kDims);
  writeText(folder / "b.mhd", "NDims = 3\nDimSize = 5 4 3\nElementType = MET_USHORT\nHeaderSize = 4\n"
                              "ElementDataFile = LIST\nimg001.raw\nimg002.raw\nimg003.raw\n");
  expectRamp(readVolume(folder / "b.mhd"), kDims);
}

// A NIfTI-1 header: dims, datatype, pixdim, offset 352, optional scaling and byte order.
std::vector<uint8_t> nifti1Header(Index3 dims, int16_t datatype, int16_t bitpix, bool bigEndian, float slope = 0,
                                  float intercept = 0, int16_t dim4 = 1) {
  std::vector<uint8_t> header(352, 0);
  uint8_t* p = header.data();
  bool swap = bigEndian;
  storeValue<int32_t>(p, 348, swap);
  int16_t dim[8] = {int16_t(dim4 > 1 ? 4 : 3), int16_t(dims.x), int16_t(dims.y), int16_t(dims.z), dim4, 1, 1, 1};
  for (int i = 0; i < 8; ++i) storeValue<int16_t>(p + 40 + 2 * i, dim[i], swap);
  storeValue<int16_t>(p + 70, datatype, swap);
  storeValue<int16_t>(p + 72, bitpix, swap);
  float pixdim[8] = {1, 0.5f, 0.75f, 2, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) storeValue<float>(p + 76 + 4 * i, pixdim[i], swap);
  storeValue<float>(p + 108, 352, swap);
  storeValue<float>(p + 112, slope, swap);
  storeValue<float>(p + 116, intercept, swap);
  p[123] = 3;  // µm
  std::memcpy(p + 344, "n+1", 4);
  return header;
}

TEST(NiftiReader, BigEndianWithScaling) {
  auto folder = test::temporaryDirectory("nifti-be");
  writeBytes(folder / "a.nii", concat(std::string(), [&] {
               auto bytes = nifti1Header(kDims, 4, 16, true, 2.0f, -3.0f);
               auto data = rampBytes<int16_t>(kDims, 1, true);
               bytes.insert(bytes.end(), data.begin(), data.end());
               return bytes;
             }()));
  Volume volume = readVolume(folder / "a.nii");
  expectRamp(volume, kDims, 1, 2.0, -3.0);
  EXPECT_EQ(volume.grid().spacing, (Vec3{0.5, 0.75, 2}));
  EXPECT_EQ(volume.grid().unit, "µm");
  EXPECT_EQ(volume.storedType(), VoxelType::I16);
}

TEST(NiftiReader, SlopeZeroMeansNoScalingAndDim4IsChannels) {
  auto folder = test::temporaryDirectory("nifti-4d");
  auto bytes = nifti1Header(kDims, 512, 16, false, 0.0f, 7.0f, 2);
  auto data = rampBytes<uint16_t>(kDims, 2, false, true);
  bytes.insert(bytes.end(), data.begin(), data.end());
  writeBytes(folder / "a.nii.gz", gzipBytes(bytes, "test"));
  expectRamp(readVolume(folder / "a.nii.gz"), kDims, 2);
}

TEST(NiftiReader, QformRotationWhenSformIsAbsent) {
  auto folder = test::temporaryDirectory("nifti-qform");
  auto bytes = nifti1Header(kDims, 16, 32, false, 1.0f);
  // 90° about z: quaternion (a, b, c, d) = (cos 45°, 0, 0, sin 45°).
  storeValue<int16_t>(bytes.data() + 252, 1);
  storeValue<float>(bytes.data() + 264, float(std::sqrt(0.5)));
  storeValue<float>(bytes.data() + 268, 5.0f);
  auto data = rampBytes<float>(kDims);
  bytes.insert(bytes.end(), data.begin(), data.end());
  writeBytes(folder / "a.nii", bytes);
  Volume volume = readVolume(folder / "a.nii");
  expectRamp(volume, kDims);
  const auto& d = volume.grid().direction;
  EXPECT_NEAR(d[0], 0, 1e-6);
  EXPECT_NEAR(d[3], 1, 1e-6);  // x axis → +y
  EXPECT_NEAR(d[1], -1, 1e-6);  // y axis → -x
  EXPECT_NEAR(volume.grid().spacing.y, 0.75, 1e-6);
  EXPECT_EQ(volume.grid().origin.x, 5.0);
}

TEST(NiftiReader, Nifti2) {
  auto folder = test::temporaryDirectory("nifti2");
  std::vector<uint8_t> bytes(544, 0);
  uint8_t* p = bytes.data();
  storeValue<int32_t>(p, 540);
  std::memcpy(p + 4, "n+2\0\r\n\032\n", 8);
  storeValue<int16_t>(p + 12, 64);  // float64
  storeValue<int16_t>(p + 14, 64);
  int64_t dim[8] = {3, kDims.x, kDims.y, kDims.z, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) storeValue<int64_t>(p + 16 + 8 * i, dim[i]);
  double pixdim[8] = {1, 0.1, 0.2, 0.3, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) storeValue<double>(p + 104 + 8 * i, pixdim[i]);
  storeValue<int64_t>(p + 168, 544);
  storeValue<double>(p + 176, 1.0);
  storeValue<int32_t>(p + 348, 1);  // sform
  double srow[3][4] = {{0.1, 0, 0, -1}, {0, 0.2, 0, -2}, {0, 0, 0.3, -3}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) storeValue<double>(p + 400 + 32 * r + 8 * c, srow[r][c]);
  storeValue<int32_t>(p + 500, 2);
  auto data = rampBytes<double>(kDims);
  bytes.insert(bytes.end(), data.begin(), data.end());
  writeBytes(folder / "a.nii", bytes);
  Volume volume = readVolume(folder / "a.nii");
  expectRamp(volume, kDims);
  EXPECT_EQ(volume.metadata.at("format"), "NIfTI-2");
  EXPECT_DOUBLE_EQ(volume.grid().spacing.x, 0.1);
  EXPECT_DOUBLE_EQ(volume.grid().spacing.z, 0.3);
  EXPECT_EQ(volume.grid().origin, (Vec3{-1, -2, -3}));
  EXPECT_EQ(volume.grid().unit, "mm");
}

TEST(NiftiReader, RejectsBadHeaders) {
  std::vector<uint8_t> header = nifti1Header(kDims, 16, 32, false);
  storeValue<int16_t>(header.data() + 70, 1536);  // float128
  EXPECT_THROW(decodeNifti(header, "x"), UnsupportedError);
  header = nifti1Header(kDims, 16, 32, false);
  storeValue<int16_t>(header.data() + 42, -5);
  EXPECT_THROW(parseNiftiHeader(header, "x"), InputError);
  header = nifti1Header(kDims, 16, 32, false);
  EXPECT_THROW(decodeNifti(header, "x"), InputError);  // no data after the header
}

}  // namespace
}  // namespace fathom
