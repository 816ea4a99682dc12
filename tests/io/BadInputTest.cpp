// Bad input: each case must throw one of fathom's input errors whose message names the file,
// never crash, hang or allocate what the header claims without checking.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "IoTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/Compression.h"
#include "fathom/io/Endian.h"
#include "fathom/io/ParallelDeflate.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

using test::concat;
using test::rampBytes;
using test::writeBytes;
using test::writeText;

// Throws an Error subclass other than the internal ones, whose message starts with the file path.
void expectInputFailure(const std::filesystem::path& path, const ReadOptions& options = {}) {
  try {
    readVolume(path, options);
    ADD_FAILURE() << path << ": read without error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path.string(), 0), 0u) << error.what();
  } catch (const IoError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path.string(), 0), 0u) << error.what();
  } catch (const OutOfMemoryError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path.string(), 0), 0u) << error.what();
  } catch (const ParameterError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path.string(), 0), 0u) << error.what();
  }
}

const Index3 kDims{5, 4, 3};

TEST(BadInput, TruncatedFiles) {
  auto folder = test::temporaryDirectory("bad-truncated");
  auto data = rampBytes<uint16_t>(kDims);
  data.resize(data.size() - 1);
  writeBytes(folder / "a.nrrd", concat("NRRD0004\ntype: ushort\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nendian: little\n\n", data));
  expectInputFailure(folder / "a.nrrd");
  writeBytes(folder / "b.mha", concat("NDims = 3\nDimSize = 5 4 3\nElementType = MET_USHORT\nElementDataFile = LOCAL\n", data));
  expectInputFailure(folder / "b.mha");
  auto gz = gzipBytes(rampBytes<uint16_t>(kDims), "t");
  gz.resize(gz.size() / 2);
  writeBytes(folder / "c.nrrd", concat("NRRD0004\ntype: ushort\ndimension: 3\nsizes: 5 4 3\nencoding: gzip\n\n", gz));
  expectInputFailure(folder / "c.nrrd");
  writeBytes(folder / "d.vtk", concat("# vtk DataFile Version 2.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 5 4 3\n"
                                      "POINT_DATA 60\nSCALARS s unsigned_short\n", data));
  expectInputFailure(folder / "d.vtk");
  writeText(folder / "e.nii", std::string(100, 'x'));
  expectInputFailure(folder / "e.nii");
}

TEST(BadInput, TruncatedRealFiles) {
  // The first half of each real file.
  auto folder = test::temporaryDirectory("bad-real");
  for (const char* relative : {"ct-engine/engine.nii.gz", "vtk-neghip/neghip.slc", "vtk-hydrogen/hydrogen.vti",
                               "neubias-spots/xyz_16bit__spots.tif", "vtk-ironprot/ironProt.vtk",
                               "tcia-mr-scout-dicom/1-1.dcm"}) {
    auto source = test::sharedData(relative);
    if (!std::filesystem::exists(source)) GTEST_SKIP() << "no shared data";
    std::ifstream stream(source, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(stream)), {});
    bytes.resize(bytes.size() / 2);
    auto target = folder / source.filename();
    test::writeBytes(target, bytes.data(), bytes.size());
    expectInputFailure(target);
  }
}

TEST(BadInput, SizesThatDisagreeOverflowOrExceedMemory) {
  auto folder = test::temporaryDirectory("bad-sizes");
  writeText(folder / "overflow.nrrd", "NRRD0004\ntype: double\ndimension: 3\nsizes: 4294967296 4294967296 4294967296\n"
                                      "encoding: raw\n\n");
  expectInputFailure(folder / "overflow.nrrd");
  // Fits 64 bits but not memory, and the file has no data: must not try to allocate 8 TB.
  writeText(folder / "huge.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 20000 20000 5000\nencoding: gzip\n\nxx");
  expectInputFailure(folder / "huge.nrrd");
  writeText(folder / "huge.mhd", "NDims = 3\nDimSize = 100000 100000 100000\nElementType = MET_FLOAT\nElementDataFile = huge.raw\n");
  writeText(folder / "huge.raw", "tiny");
  expectInputFailure(folder / "huge.mhd");
  writeText(folder / "dims.mhd", "NDims = 3\nDimSize = 5 4\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n");
  expectInputFailure(folder / "dims.mhd");
  ReadOptions raw;
  raw.rawDims = Index3{1000, 1000, 1000};
  raw.rawType = VoxelType::U8;
  writeText(folder / "small.raw", "abc");
  expectInputFailure(folder / "small.raw", raw);
  // A NIfTI whose dims claim more than the gzip stream holds.
  std::vector<uint8_t> header(352, 0);
  storeValue<int32_t>(header.data(), 348);
  int16_t dim[8] = {3, 30000, 30000, 30000, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) storeValue<int16_t>(header.data() + 40 + 2 * i, dim[i]);
  storeValue<int16_t>(header.data() + 70, 2);
  storeValue<float>(header.data() + 108, 352);
  std::memcpy(header.data() + 344, "n+1", 4);
  writeBytes(folder / "huge.nii.gz", gzipBytes(header, "t"));
  expectInputFailure(folder / "huge.nii.gz");
}

TEST(BadInput, UnknownTypesAndEncodings) {
  auto folder = test::temporaryDirectory("bad-types");
  writeText(folder / "a.nrrd", "NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n\n");
  expectInputFailure(folder / "a.nrrd");
  writeText(folder / "b.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 5 4 3\nencoding: zrl\n\n");
  expectInputFailure(folder / "b.nrrd");
  writeText(folder / "c.mha", "NDims = 3\nDimSize = 5 4 3\nElementType = MET_STRING\nElementDataFile = LOCAL\n");
  expectInputFailure(folder / "c.mha");
  writeText(folder / "d.vti", "<VTKFile type=\"ImageData\" compressor=\"vtkLZ4DataCompressor\"><ImageData WholeExtent=\"0 1 0 1 0 1\"/></VTKFile>");
  expectInputFailure(folder / "d.vti");
  writeText(folder / "e.vtk", "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 1 1 1\nPOINT_DATA 1\n"
                              "SCALARS s bit\n1\n");
  expectInputFailure(folder / "e.vtk");
  writeText(folder / "f.xyz", "hello");
  expectInputFailure(folder / "f.xyz");
  writeText(folder / "g.tif", "not a tiff at all");
  expectInputFailure(folder / "g.tif");
}

TEST(BadInput, FoundByFuzzing) {
  auto folder = test::temporaryDirectory("bad-fuzz");
  // A second "dimension" after the per-axis fields once left them shorter than the axes.
  writeText(folder / "a.nrrd", "NRRD0004\ntype: float\ndimension: 4\nsizes: 2 4 3 1\n"
                               "space directions: none (1,0,0) (0,2,0) (0,0,3)\ndimension: 6\nencoding: raw\n\n");
  expectInputFailure(folder / "a.nrrd");
  writeText(folder / "b.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 4 3\nspacings: 1 1\nencoding: raw\n\n");
  expectInputFailure(folder / "b.nrrd");
  // DIMENSIONS whose product overflowed 64-bit arithmetic in the POINT_DATA check.
  writeText(folder / "c.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                              "DIMENSIONS 1000000000 1000000000000000 1000\nPOINT_DATA 24\nSCALARS s float\n1\n");
  expectInputFailure(folder / "c.vtk");
  // The header ends the file without a newline: the data offset once pointed past the end.
  writeText(folder / "d.mha", "NDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL");
  expectInputFailure(folder / "d.mha");
}

TEST(BadInput, MissingDataFiles) {
  auto folder = test::temporaryDirectory("bad-missing");
  writeText(folder / "a.nhdr", "NRRD0004\ntype: float\ndimension: 3\nsizes: 5 4 3\nencoding: raw\ndata file: nowhere.raw\n");
  expectInputFailure(folder / "a.nhdr");
  writeText(folder / "b.mhd", "NDims = 3\nDimSize = 5 4 3\nElementType = MET_FLOAT\nElementDataFile = nowhere.raw\n");
  expectInputFailure(folder / "b.mhd");
  expectInputFailure(folder / "does-not-exist.nii");
  expectInputFailure(folder / "nothing*.tif");
}

TEST(BadInput, FolderOfMixedDicomSeries) {
  FATHOM_REQUIRE_SHARED(source, "tcia-mr-scout-dicom");
  auto folder = test::temporaryDirectory("bad-dicom-mixed");
  std::string uid = "1.3.6.1.4.1.14519.5.2.1.6450.2626.543752157596610030891930347431";  // pydicom: SeriesInstanceUID
  for (const char* name : {"1-1.dcm", "1-2.dcm", "1-3.dcm"}) {
    std::ifstream stream(source / name, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(stream)), {});
    if (std::string(name) == "1-3.dcm") {
      // Give the third slice another series UID of the same length.
      size_t at = bytes.find(uid);
      ASSERT_NE(at, std::string::npos);
      bytes[at + uid.size() - 1] = '9';
    }
    writeText(folder / name, bytes);
  }
  try {
    readVolume(folder);
    ADD_FAILURE() << "a folder with two series was read";
  } catch (const InputError& error) {
    std::string message = error.what();
    EXPECT_EQ(message.rfind(folder.string(), 0), 0u) << message;
    EXPECT_NE(message.find("2 DICOM series"), std::string::npos) << message;
    EXPECT_NE(message.find(uid), std::string::npos) << message;
  }
  ReadOptions options;
  options.series = uid;
  EXPECT_EQ(readVolume(folder, options).dims(), (Index3{512, 512, 2}));
}

}  // namespace
}  // namespace fathom

namespace fathom {
namespace {

// Spacings no renderer can use (denormal, infinite, 1e300, or a million times apart) are refused
// by every reader with the file's name; tiny but real ones (0.1 µm in metres) are kept.
TEST(BadGeometry, UnusableSpacingsAreRefusedNamingTheFile) {
  auto directory = test::temporaryDirectory("bad-spacing");
  const auto path = directory / "cube.raw";
  { std::ofstream(path, std::ios::binary) << std::string(4 * 4 * 4, '\x07'); }
  auto read = [&](Vec3 spacing) {
    ReadOptions options;
    options.rawDims = Index3{4, 4, 4};
    options.rawType = VoxelType::U8;
    options.rawSpacing = spacing;
    return readVolume(path, options);
  };
  for (Vec3 spacing : {Vec3{1e-310, 1, 1}, Vec3{1e300, 1, 1}, Vec3{1, 1, INFINITY}, Vec3{1, 1, NAN}, Vec3{1e-4, 1, 1e3}}) {
    try {
      read(spacing);
      ADD_FAILURE() << "accepted spacing " << spacing.x << "," << spacing.y << "," << spacing.z;
    } catch (const Error& error) {  // InputError, or the raw reader's own ParameterError for NaN
      EXPECT_NE(std::string(error.what()).find("cube.raw"), std::string::npos) << error.what();
    }
  }
  EXPECT_NO_THROW(read(Vec3{1e-7, 1e-7, 3e-7}));
}

}  // namespace
}  // namespace fathom

namespace fathom {
namespace {

// A flipped bit inside compressed data that still decodes must be found by the stream's checksum
// (it was read as other values once the expected bytes had come out), and a stream cut before its
// checksum is truncated. Incompressible data makes deflate store it, so the flipped byte changes
// one value and nothing else.
TEST(CompressedChecksums, AFlippedBitOrAMissingTrailerIsRefused) {
  std::vector<uint8_t> data(5000);
  uint32_t state = 12345;
  for (uint8_t& byte : data) byte = uint8_t((state = state * 1664525u + 1013904223u) >> 24);
  for (bool gzip : {true, false}) {
    std::vector<uint8_t> packed = gzip ? gzipBytes(data, "test") : zlibBytes(data, "test");
    EXPECT_EQ(inflateBytes(packed, data.size(), true, "intact"), data);
    std::vector<uint8_t> flipped = packed;
    flipped[packed.size() / 2] ^= 0x04;
    EXPECT_THROW(inflateBytes(flipped, data.size(), true, "flipped"), InputError) << (gzip ? "gzip" : "zlib");
    std::vector<uint8_t> cut(packed.begin(), packed.end() - 4);
    EXPECT_THROW(inflateBytes(cut, data.size(), true, "cut"), InputError) << (gzip ? "gzip" : "zlib");
  }
}

}  // namespace
}  // namespace fathom

namespace fathom {
namespace {

// A real series damaged the ways users' folders are: a slice cut short by a few bytes (GDCM
// zero-filled the rest, and the size check counted the header), an empty .dcm among the slices
// (skipped, the spacing doubled), a slice copied twice (stacked at one position).
TEST(BadDicomSeries, DamageIsRefusedNamingTheFile) {
  FATHOM_REQUIRE_SHARED(source, "tcia-mr-scout-dicom");
  auto directory = test::temporaryDirectory("bad-dicom");
  auto fresh = [&](const std::string& name) {
    auto folder = directory / name;
    std::filesystem::create_directories(folder);
    for (const char* file : {"1-1.dcm", "1-2.dcm", "1-3.dcm"}) std::filesystem::copy_file(source / file, folder / file);
    return folder;
  };
  auto expectRefused = [](const std::filesystem::path& path, const std::string& named) {
    try {
      readVolume(path);
      ADD_FAILURE() << path << " was read";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(named), std::string::npos) << error.what();
    }
  };
  EXPECT_EQ(readVolume(fresh("intact")).dims().z, 3);

  auto cut = fresh("cut");
  std::filesystem::resize_file(cut / "1-2.dcm", std::filesystem::file_size(cut / "1-2.dcm") - 7);
  expectRefused(cut / "1-2.dcm", "truncated");
  expectRefused(cut, "1-2.dcm");

  auto empty = fresh("empty");
  { std::ofstream(empty / "1-4.dcm"); }
  expectRefused(empty, "1-4.dcm");

  auto twice = fresh("twice");
  std::filesystem::copy_file(twice / "1-2.dcm", twice / "1-2-copy.dcm");
  expectRefused(twice, "share one position");
}

}  // namespace
}  // namespace fathom
