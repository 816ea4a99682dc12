// NRRD files written by hand in the test: each encoding, byte order, geometry field and data-file
// form the reader claims, read back against the ramp.
#include <bzlib.h>
#include <gtest/gtest.h>

#include "IoTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/Compression.h"
#include "fathom/io/NrrdReader.h"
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

std::string header(const std::string& type, const std::string& encoding, const std::string& extra = "") {
  return "NRRD0004\ntype: " + type + "\ndimension: 3\nsizes: 5 4 3\nencoding: " + encoding + "\n" + extra;
}

std::vector<uint8_t> bzip2(const std::vector<uint8_t>& data) {
  std::vector<char> output(data.size() * 2 + 1024);
  unsigned int size = unsigned(output.size());
  EXPECT_EQ(BZ2_bzBuffToBuffCompress(output.data(), &size, reinterpret_cast<char*>(const_cast<uint8_t*>(data.data())),
                                     unsigned(data.size()), 9, 0, 0),
            BZ_OK);
  return {output.begin(), output.begin() + size};
}

TEST(NrrdReader, AttachedRawLittleEndian) {
  auto folder = test::temporaryDirectory("nrrd-raw");
  writeBytes(folder / "a.nrrd", concat(header("ushort", "raw", "endian: little\nspacings: 0.5 0.25 2\n\n"),
                                       rampBytes<uint16_t>(kDims)));
  Volume volume = readVolume(folder / "a.nrrd");
  expectRamp(volume, kDims);
  EXPECT_EQ(volume.storedType(), VoxelType::U16);
  EXPECT_EQ(volume.grid().spacing, (Vec3{0.5, 0.25, 2}));
}

TEST(NrrdReader, AttachedRawBigEndianFloat) {
  auto folder = test::temporaryDirectory("nrrd-be");
  writeBytes(folder / "a.nrrd", concat(header("float", "raw", "endian: big\n\n"), rampBytes<float>(kDims, 1, true)));
  expectRamp(readVolume(folder / "a.nrrd"), kDims);
}

TEST(NrrdReader, AttachedGzip) {
  auto folder = test::temporaryDirectory("nrrd-gz");
  writeBytes(folder / "a.nrrd", concat(header("short", "gzip", "endian: little\n\n"),
                                       gzipBytes(rampBytes<int16_t>(kDims), "test")));
  Volume volume = readVolume(folder / "a.nrrd");
  expectRamp(volume, kDims);
  EXPECT_EQ(volume.storedType(), VoxelType::I16);
}

TEST(NrrdReader, AttachedBzip2) {
  auto folder = test::temporaryDirectory("nrrd-bz2");
  writeBytes(folder / "a.nrrd", concat(header("int", "bzip2", "endian: little\n\n"), bzip2(rampBytes<int32_t>(kDims))));
  expectRamp(readVolume(folder / "a.nrrd"), kDims);
}

TEST(NrrdReader, AsciiAndHex) {
  auto folder = test::temporaryDirectory("nrrd-text");
  std::string values;
  for (int64_t z = 0; z < 3; ++z)
    for (int64_t y = 0; y < 4; ++y)
      for (int64_t x = 0; x < 5; ++x) values += std::to_string(int(test::rampValue(x, y, z))) + (x == 4 ? "\n" : " ");
  writeText(folder / "a.nrrd", header("double", "ascii", "\n") + values);
  expectRamp(readVolume(folder / "a.nrrd"), kDims);
  std::string hex;
  for (uint8_t byte : rampBytes<uint16_t>(kDims, 1, true)) {
    char digits[3];
    std::snprintf(digits, sizeof digits, "%02x", byte);
    hex += digits;
  }
  writeText(folder / "b.nrrd", header("uint16", "hex", "endian: big\n\n") + hex + "\n");
  expectRamp(readVolume(folder / "b.nrrd"), kDims);
}

TEST(NrrdReader, SpaceDirectionsOriginUnitsAndLeadingChannelAxis) {
  auto folder = test::temporaryDirectory("nrrd-geometry");
  std::string text =
      "NRRD0005\n# a comment\ntype: uint16\ndimension: 4\nspace: left-posterior-superior\nsizes: 2 5 4 3\n"
      "space directions: none (0,2,0) (-3,0,0) (0,0,1.5)\nspace origin: (10,20,30)\nkinds: vector domain domain domain\n"
      "space units: \"mm\" \"mm\" \"mm\"\nendian: little\nencoding: raw\nkey:=value\n\n";
  writeBytes(folder / "a.nrrd", concat(text, rampBytes<uint16_t>(kDims, 2)));
  Volume volume = readVolume(folder / "a.nrrd");
  expectRamp(volume, kDims, 2);
  const Grid& grid = volume.grid();
  EXPECT_EQ(grid.spacing, (Vec3{2, 3, 1.5}));
  EXPECT_EQ(grid.origin, (Vec3{10, 20, 30}));
  // Column 0 (x) points along +y, column 1 along -x.
  EXPECT_EQ(grid.direction, (std::array<double, 9>{0, -1, 0, 1, 0, 0, 0, 0, 1}));
  EXPECT_EQ(grid.unit, "mm");
  EXPECT_EQ(volume.metadata.at("space"), "LPS");
}

TEST(NrrdReader, DetachedListLineSkipAndByteSkip) {
  auto folder = test::temporaryDirectory("nrrd-detached");
  auto bytes = rampBytes<uint16_t>(kDims);
  size_t slice = bytes.size() / 3;
  for (int z = 0; z < 3; ++z) {
    // Two text lines and 3 bytes of junk before each slice's data.
    std::vector<uint8_t> piece = concat("line one\nline two\nabc", {bytes.begin() + ptrdiff_t(z * slice), bytes.begin() + ptrdiff_t((z + 1) * slice)});
    writeBytes(folder / ("s" + std::to_string(z) + ".raw"), piece);
  }
  writeText(folder / "a.nhdr", header("ushort", "raw", "endian: little\nline skip: 2\nbyte skip: 3\ndata file: LIST\ns0.raw\ns1.raw\ns2.raw\n"));
  expectRamp(readVolume(folder / "a.nhdr"), kDims);
}

TEST(NrrdReader, DetachedPatternAndByteSkipMinusOne) {
  auto folder = test::temporaryDirectory("nrrd-pattern");
  auto bytes = rampBytes<uint16_t>(kDims);
  size_t slice = bytes.size() / 3;
  for (int z = 0; z < 3; ++z)
    writeBytes(folder / ("slice" + std::to_string(10 + 2 * z) + ".raw"),
               concat("some header of any length", {bytes.begin() + ptrdiff_t(z * slice), bytes.begin() + ptrdiff_t((z + 1) * slice)}));
  writeText(folder / "a.nhdr", header("ushort", "raw", "endian: little\nbyte skip: -1\ndata file: slice%d.raw 10 14 2 2\n"));
  expectRamp(readVolume(folder / "a.nhdr"), kDims);
}

TEST(NrrdReader, DetachedGzipSingleFile) {
  auto folder = test::temporaryDirectory("nrrd-detached-gz");
  writeBytes(folder / "data.raw.gz", gzipBytes(rampBytes<float>(kDims), "test"));
  writeText(folder / "a.nhdr", header("float", "gz", "endian: little\ndata file: data.raw.gz\n"));
  expectRamp(readVolume(folder / "a.nhdr"), kDims);
}

TEST(NrrdReader, HeaderParserRejectsGarbage) {
  EXPECT_THROW(parseNrrdHeader("NRRD0004\ntype: float\ndimension: 3\nsizes: 5 4\nencoding: raw\n\n", "x"), InputError);
  EXPECT_THROW(parseNrrdHeader("NRRD0004\ntype: quaternion\n\n", "x"), UnsupportedError);
  EXPECT_THROW(parseNrrdHeader("NRRD0004\ntype: float\ndimension: 3\nsizes: 5 4 3\nencoding: zrl\n\n", "x"), UnsupportedError);
  EXPECT_THROW(parseNrrdHeader("NRRD0004\ntype: float\ndimension: 3\nsizes: 5 -4 3\nencoding: raw\n\n", "x"), InputError);
  EXPECT_THROW(parseNrrdHeader("P5\n", "x"), InputError);
  EXPECT_THROW(parseNrrdHeader("NRRD0004\ntype: float\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n"
                               "data file: s%d%d.raw 1 3 1\n",
                               "x"),
               InputError);
}

}  // namespace
}  // namespace fathom
