// Legacy VTK (ASCII and big-endian binary), VTK XML ImageData in each data layout, SLC, raw.
#include <gtest/gtest.h>

#include "IoTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/Compression.h"
#include "fathom/io/Endian.h"
#include "fathom/io/ParallelDeflate.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/io/VtiReader.h"

namespace fathom {
namespace {

using test::concat;
using test::expectRamp;
using test::rampBytes;
using test::writeBytes;
using test::writeText;

const Index3 kDims{5, 4, 3};

std::string rampText() {
  std::string text;
  for (int64_t z = 0; z < kDims.z; ++z)
    for (int64_t y = 0; y < kDims.y; ++y)
      for (int64_t x = 0; x < kDims.x; ++x) text += std::to_string(int(test::rampValue(x, y, z))) + " ";
  return text;
}

std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t chunk = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                     (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    text += alphabet[chunk >> 18 & 63];
    text += alphabet[chunk >> 12 & 63];
    text += i + 1 < bytes.size() ? alphabet[chunk >> 6 & 63] : '=';
    text += i + 2 < bytes.size() ? alphabet[chunk & 63] : '=';
  }
  return text;
}

TEST(VtkLegacyReader, AsciiWithSpacingOriginAndLookupTable) {
  auto folder = test::temporaryDirectory("vtk-ascii");
  writeText(folder / "a.vtk", "# vtk DataFile Version 3.0\nramp\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 5 4 3\n"
                              "ORIGIN 1 2 3\nSPACING 0.5 0.5 2\nPOINT_DATA 60\nSCALARS ramp short 1\nLOOKUP_TABLE default\n" +
                                  rampText() + "\n");
  Volume volume = readVolume(folder / "a.vtk");
  expectRamp(volume, kDims);
  EXPECT_EQ(volume.storedType(), VoxelType::I16);
  EXPECT_EQ(volume.grid().spacing, (Vec3{0.5, 0.5, 2}));
  EXPECT_EQ(volume.grid().origin, (Vec3{1, 2, 3}));
}

TEST(VtkLegacyReader, BinaryIsBigEndianWithComponents) {
  auto folder = test::temporaryDirectory("vtk-binary");
  writeBytes(folder / "a.vtk", concat("# vtk DataFile Version 2.0\nramp\nBINARY\nDATASET STRUCTURED_POINTS\n"
                                      "DIMENSIONS 5 4 3\nASPECT_RATIO 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 60\n"
                                      "SCALARS ramp float 2\nLOOKUP_TABLE default\n",
                                      rampBytes<float>(kDims, 2, true)));
  expectRamp(readVolume(folder / "a.vtk"), kDims, 2);
}

TEST(VtkLegacyReader, PointCountMustMatch) {
  auto folder = test::temporaryDirectory("vtk-count");
  writeText(folder / "a.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 5 4 3\n"
                              "POINT_DATA 61\nSCALARS s float\n" + rampText());
  EXPECT_THROW(readVolume(folder / "a.vtk"), InputError);
  writeText(folder / "b.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n");
  EXPECT_THROW(readVolume(folder / "b.vtk"), UnsupportedError);
}

std::string vtiHeader(const std::string& extra, const std::string& arrayAttributes, const std::string& content,
                      const std::string& origin = "0 0 0") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" " + extra +
         ">\n<ImageData WholeExtent=\"0 4 0 3 0 2\" Origin=\"" + origin + "\" Spacing=\"0.5 1 2\">\n<Piece Extent=\"0 4 0 3 0 2\">\n"
         "<PointData Scalars=\"ramp\"><DataArray type=\"Float32\" Name=\"other\" format=\"ascii\">" +
         std::string(60 * 2, ' ') + "</DataArray><DataArray type=\"UInt16\" Name=\"ramp\" " + arrayAttributes + ">" +
         content + "</DataArray></PointData>\n</Piece>\n</ImageData>\n";
}

TEST(VtiReader, AsciiPicksTheActiveScalars) {
  auto folder = test::temporaryDirectory("vti-ascii");
  writeText(folder / "a.vti", vtiHeader("", "format=\"ascii\"", rampText()) + "</VTKFile>\n");
  Volume volume = readVolume(folder / "a.vti");
  expectRamp(volume, kDims);
  EXPECT_EQ(volume.grid().spacing, (Vec3{0.5, 1, 2}));
}

TEST(VtiReader, InlineBase64UncompressedUInt64Header) {
  auto folder = test::temporaryDirectory("vti-binary");
  auto data = rampBytes<uint16_t>(kDims);
  std::vector<uint8_t> block(8);
  storeValue<uint64_t>(block.data(), data.size());
  block.insert(block.end(), data.begin(), data.end());
  writeText(folder / "a.vti", vtiHeader("header_type=\"UInt64\"", "format=\"binary\"", base64(block)) + "</VTKFile>\n");
  expectRamp(readVolume(folder / "a.vti"), kDims);
}

TEST(VtiReader, AppendedRawZlibBlocks) {
  auto folder = test::temporaryDirectory("vti-appended");
  auto data = rampBytes<uint16_t>(kDims);  // 120 bytes in blocks of 50, 50, 20
  std::vector<std::vector<uint8_t>> blocks;
  for (size_t start = 0; start < data.size(); start += 50)
    blocks.push_back(zlibBytes({data.begin() + ptrdiff_t(start), data.begin() + ptrdiff_t(std::min(data.size(), start + 50))}, "t"));
  std::vector<uint8_t> appended(4 * (3 + blocks.size()));
  storeValue<uint32_t>(appended.data(), uint32_t(blocks.size()));
  storeValue<uint32_t>(appended.data() + 4, 50);
  storeValue<uint32_t>(appended.data() + 8, 20);
  for (size_t i = 0; i < blocks.size(); ++i) storeValue<uint32_t>(appended.data() + 12 + 4 * i, uint32_t(blocks[i].size()));
  for (const auto& block : blocks) appended.insert(appended.end(), block.begin(), block.end());
  std::string head = vtiHeader("compressor=\"vtkZLibDataCompressor\"", "format=\"appended\" offset=\"0\"", "", "10 0 0") +
                     "<AppendedData encoding=\"raw\">\n_";
  writeBytes(folder / "a.vti", concat(head, concat(std::string(), appended)));
  std::string tail = "\n</AppendedData>\n</VTKFile>\n";
  std::ofstream(folder / "a.vti", std::ios::app | std::ios::binary) << tail;
  Volume volume = readVolume(folder / "a.vti");
  expectRamp(volume, kDims);
  EXPECT_EQ(volume.grid().origin, (Vec3{10, 0, 0}));
}

TEST(VtiReader, AppendedBase64) {
  auto folder = test::temporaryDirectory("vti-appended64");
  auto data = rampBytes<uint16_t>(kDims);
  std::vector<uint8_t> header(4);
  storeValue<uint32_t>(header.data(), uint32_t(data.size()));
  // VTK encodes the size header and the data as two base64 runs.
  std::string encoded = base64(header) + base64(data);
  writeText(folder / "a.vti", vtiHeader("", "format=\"appended\" offset=\"0\"", "") +
                                  "<AppendedData encoding=\"base64\">_" + encoded + "</AppendedData></VTKFile>\n");
  expectRamp(readVolume(folder / "a.vti"), kDims);
}

std::string rampSlabText(int64_t zFirst, int64_t zLast) {
  std::string text;
  for (int64_t z = zFirst; z <= zLast; ++z)
    for (int64_t y = 0; y < kDims.y; ++y)
      for (int64_t x = 0; x < kDims.x; ++x) text += std::to_string(int(test::rampValue(x, y, z))) + " ";
  return text;
}

std::string vtiPieces(const std::string& wholeExtent, const std::vector<std::pair<std::string, std::string>>& pieces) {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\">\n<ImageData WholeExtent=\"" +
                     wholeExtent + "\">\n";
  for (const auto& [extent, values] : pieces)
    text += "<Piece Extent=\"" + extent + "\"><PointData><DataArray type=\"UInt16\" format=\"ascii\">" + values +
            "</DataArray></PointData></Piece>\n";
  return text + "</ImageData>\n</VTKFile>\n";
}

TEST(VtiReader, PiecesTileTheWholeExtent) {
  auto folder = test::temporaryDirectory("vti-pieces");
  // The second piece first: pieces are placed by their extents, not by their order.
  writeText(folder / "a.vti", vtiPieces("0 4 0 3 0 2", {{"0 4 0 3 1 2", rampSlabText(1, 2)}, {"0 4 0 3 0 0", rampSlabText(0, 0)}}));
  expectRamp(readVolume(folder / "a.vti"), kDims);
}

// A header of a few hundred bytes may claim a whole extent of gigabytes that its pieces do not
// hold (found by fuzzing: 3 GB allocated before the refusal); it is refused before any allocation.
TEST(VtiReader, PiecesThatDoNotCoverTheWholeExtentAreRefused) {
  auto folder = test::temporaryDirectory("vti-uncovered");
  writeText(folder / "a.vti", vtiPieces("0 381 0 210 0 10001", {{"0 4 0 3 0 0", rampSlabText(0, 0)}}));
  try {
    readVolume(folder / "a.vti");
    FAIL() << "accepted a whole extent its pieces do not hold";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("pieces hold 20 of the whole extent's 806181204 voxels"), std::string::npos)
        << error.what();
  }
  writeText(folder / "b.vti", vtiPieces("0 4 0 3 0 2", {{"0 4 0 3 0 0", rampSlabText(0, 0)}, {"0 4 0 3 1 1", rampSlabText(1, 1)}}));
  EXPECT_THROW(readVolume(folder / "b.vti"), InputError);
}

TEST(VtiReader, Base64DecodesConcatenatedRuns) {
  EXPECT_EQ(decodeBase64("TWE=TWFu", "x"), (std::vector<uint8_t>{'M', 'a', 'M', 'a', 'n'}));
  EXPECT_THROW(decodeBase64("TW!=", "x"), InputError);
}

TEST(SlcReader, UncompressedSlices) {
  auto folder = test::temporaryDirectory("slc");
  std::vector<uint8_t> bytes;
  auto text = [&](const std::string& t) { bytes.insert(bytes.end(), t.begin(), t.end()); };
  text("11111\n5 4 3 8\n0.5 0.5 1.5\n2 0 0 0\n2 1 X");
  bytes.insert(bytes.end(), 6, 7);  // 2×1 RGB icon
  for (int64_t z = 0; z < 3; ++z) {
    text("20 X");
    for (int64_t y = 0; y < 4; ++y)
      for (int64_t x = 0; x < 5; ++x) bytes.push_back(uint8_t(test::rampValue(x, y, z)));
  }
  writeBytes(folder / "a.slc", bytes);
  Volume volume = readVolume(folder / "a.slc");
  expectRamp(volume, kDims);
  EXPECT_EQ(volume.grid().spacing, (Vec3{0.5, 0.5, 1.5}));
  EXPECT_EQ(volume.grid().unit, "µm");
}

// Run-length slices that end a few bytes short, as in VTK's embryo.slc (65535 of 65536), are read
// as VTK reads them (the missing voxels 0) and the repair is reported; more than a row short is
// not a slice any reader can make sense of.
TEST(SlcReader, RepairsRunLengthSlicesThatEndShort) {
  auto folder = test::temporaryDirectory("slc-short");
  auto make = [&](size_t shortBy) {
    std::vector<uint8_t> bytes;
    auto text = [&](const std::string& t) { bytes.insert(bytes.end(), t.begin(), t.end()); };
    text("11111\n5 4 2 8\n1 1 1\n1 0 0 1\n0 0 X");
    for (int64_t z = 0; z < 2; ++z) {
      std::vector<uint8_t> runs;
      size_t voxels = 20 - (z == 1 ? shortBy : 0);
      runs.push_back(uint8_t(0x80 | voxels));  // one literal run
      for (size_t index = 0; index < voxels; ++index) runs.push_back(uint8_t(10 + index + 20 * z));
      runs.push_back(0);
      text(std::to_string(runs.size()) + " X");
      bytes.insert(bytes.end(), runs.begin(), runs.end());
    }
    writeBytes(folder / "a.slc", bytes);
    return readVolume(folder / "a.slc");
  };
  Volume whole = make(0);
  EXPECT_EQ(whole.metadata.count("repaired"), 0u);
  Volume repaired = make(1);
  EXPECT_EQ(repaired.channel(0)[39], 0.f);                     // the missing last voxel
  EXPECT_EQ(repaired.channel(0)[38], whole.channel(0)[38]);  // everything before it as written
  ASSERT_EQ(repaired.metadata.count("repaired"), 1u);
  EXPECT_NE(repaired.metadata["repaired"].find("1 run-length slice"), std::string::npos) << repaired.metadata["repaired"];
  EXPECT_THROW(make(6), InputError);  // more than a row (5 voxels) short
  // A binary token in the header is shown escaped, not as raw bytes.
  writeBytes(folder / "b.slc", std::vector<uint8_t>{'1', '1', '1', '1', '1', '\n', '5', ' ', 0x01, 0xff, ' ', '3'});
  try {
    readVolume(folder / "b.slc");
    FAIL() << "read a binary header";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("'\\x01\\xff'"), std::string::npos) << error.what();
  }
}

TEST(RawReader, OptionsDescribeTheFile) {
  auto folder = test::temporaryDirectory("raw");
  writeBytes(folder / "a.raw", concat("HEADER", rampBytes<uint16_t>(kDims, 2, true)));
  ReadOptions options;
  options.format = "raw";
  options.rawDims = kDims;
  options.rawType = VoxelType::U16;
  options.rawBigEndian = true;
  options.rawHeaderBytes = 6;
  options.rawChannels = 2;
  options.rawSpacing = {1, 2, 3};
  Volume volume = readVolume(folder / "a.raw", options);
  expectRamp(volume, kDims, 2);
  EXPECT_EQ(volume.grid().spacing, (Vec3{1, 2, 3}));
  options.rawDims = Index3{5, 4, 4};
  EXPECT_THROW(readVolume(folder / "a.raw", options), InputError);
}

}  // namespace
}  // namespace fathom
