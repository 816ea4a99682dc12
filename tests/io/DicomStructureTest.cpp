// DICOM files built byte by byte (PS3.5 encodings), so the cases GDCM aborts on can be crafted
// without a real file: each truncation, a sequence left open, an encoding that differs from the
// declared one. An abort would end this test binary, so every case that runs to its assertion
// proves the process survived.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "IoTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/DicomStructure.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

using Bytes = std::vector<uint8_t>;

void put16(Bytes& out, uint16_t value) {
  for (int shift : {0, 8}) out.push_back(uint8_t(value >> shift));
}
void put32(Bytes& out, uint32_t value) {
  for (int shift : {0, 8, 16, 24}) out.push_back(uint8_t(value >> shift));
}
Bytes text(std::string value) {
  if (value.size() % 2) value += ' ';
  return Bytes(value.begin(), value.end());
}
Bytes uid(std::string value) {
  if (value.size() % 2) value += '\0';
  return Bytes(value.begin(), value.end());
}
Bytes us(uint16_t value) {
  Bytes out;
  put16(out, value);
  return out;
}

// Explicit VR little endian element (or implicit when `explicitVr` is false).
void element(Bytes& out, uint16_t group, uint16_t number, const char* vr, const Bytes& value, bool explicitVr = true) {
  put16(out, group), put16(out, number);
  const std::string code = vr;
  if (!explicitVr) {
    put32(out, uint32_t(value.size()));
  } else if (code == "OB" || code == "OW" || code == "SQ" || code == "UN" || code == "UT") {
    out.insert(out.end(), {uint8_t(code[0]), uint8_t(code[1]), 0, 0});
    put32(out, uint32_t(value.size()));
  } else {
    out.insert(out.end(), {uint8_t(code[0]), uint8_t(code[1])});
    put16(out, uint16_t(value.size()));
  }
  out.insert(out.end(), value.begin(), value.end());
}

struct DicomOptions {
  bool explicitData = true;           // how the data set is really encoded
  bool declareImplicit = false;       // what the meta information says
  bool openSequence = false;          // an undefined-length sequence never closed
  bool frameIncrementOnly = false;    // (0028,0009) without (0028,0008)
  uint16_t samplesPerPixel = 1;
  uint16_t bitsStored = 16;
  const char* metaUidVr = "UI";       // a VR GDCM does not know here aborted it
};

// A 4 x 3 u16 MR slice whose voxel i holds 100 + 7 i.
Bytes dicomSlice(const DicomOptions& options = {}) {
  Bytes file(128, 0);
  file.insert(file.end(), {'D', 'I', 'C', 'M'});
  Bytes meta;
  element(meta, 0x0002, 0x0001, "OB", {0, 1});
  element(meta, 0x0002, 0x0002, options.metaUidVr, uid("1.2.840.10008.5.1.4.1.1.4"));
  element(meta, 0x0002, 0x0003, "UI", uid("1.2.3.4.5.6.7"));
  element(meta, 0x0002, 0x0010, "UI", uid(options.declareImplicit ? "1.2.840.10008.1.2" : "1.2.840.10008.1.2.1"));
  Bytes groupLength;
  put32(groupLength, uint32_t(meta.size()));
  element(file, 0x0002, 0x0000, "UL", groupLength);
  file.insert(file.end(), meta.begin(), meta.end());

  const bool e = options.explicitData;
  element(file, 0x0008, 0x0016, "UI", uid("1.2.840.10008.5.1.4.1.1.4"), e);
  element(file, 0x0008, 0x0060, "CS", text("MR"), e);
  if (options.openSequence) {
    put16(file, 0x0008), put16(file, 0x1140);  // Referenced Image Sequence, undefined length
    if (e) file.insert(file.end(), {'S', 'Q', 0, 0});
    put32(file, 0xffffffff);
    put16(file, 0xfffe), put16(file, 0xe000), put32(file, 0xffffffff);  // an item, never closed
    element(file, 0x0008, 0x1150, "UI", uid("1.2.3"), e);
  }
  element(file, 0x0020, 0x000e, "UI", uid("1.2.3.4.5.6.8"), e);
  element(file, 0x0020, 0x0032, "DS", text("0\\0\\0"), e);
  element(file, 0x0020, 0x0037, "DS", text("1\\0\\0\\0\\1\\0"), e);
  element(file, 0x0028, 0x0002, "US", us(options.samplesPerPixel), e);
  element(file, 0x0028, 0x0004, "CS", text("MONOCHROME2"), e);
  if (options.frameIncrementOnly) {
    Bytes pointer;
    put16(pointer, 0x0018), put16(pointer, 0x1063);
    element(file, 0x0028, 0x0009, "AT", pointer, e);
  }
  element(file, 0x0028, 0x0010, "US", us(3), e);  // rows
  element(file, 0x0028, 0x0011, "US", us(4), e);  // columns
  element(file, 0x0028, 0x0030, "DS", text("0.5\\0.5"), e);
  element(file, 0x0028, 0x0100, "US", us(16), e);
  element(file, 0x0028, 0x0101, "US", us(options.bitsStored), e);
  element(file, 0x0028, 0x0102, "US", us(15), e);
  element(file, 0x0028, 0x0103, "US", us(0), e);
  Bytes pixels;
  for (int i = 0; i < 12; ++i) put16(pixels, uint16_t(100 + 7 * i));
  element(file, 0x7fe0, 0x0010, "OW", pixels, e);
  return file;
}

std::filesystem::path written(const std::string& name, const Bytes& bytes) {
  auto path = test::temporaryDirectory("dicom-structure") / name;
  test::writeBytes(path, bytes);
  return path;
}

TEST(DicomStructure, ASoundFileIsReadWithItsValues) {
  auto path = written("sound.dcm", dicomSlice());
  EXPECT_EQ(checkDicomStructure(path).verdict, DicomStructure::Verdict::Sound) << checkDicomStructure(path).problem;
  Volume volume = readVolume(path);
  ASSERT_EQ(volume.dims(), (Index3{4, 3, 1}));
  for (int i = 0; i < 12; ++i) EXPECT_EQ(volume.channel(0)[size_t(i)], float(100 + 7 * i)) << i;
  EXPECT_DOUBLE_EQ(volume.grid().spacing.x, 0.5);
}

// GDCM aborted the process (assertions) on files cut inside the meta information or a data element.
TEST(DicomStructure, EveryTruncationIsRefusedNamingTheFile) {
  const Bytes whole = dicomSlice();
  for (size_t length = 0; length < whole.size(); ++length) {
    auto path = written("cut.dcm", Bytes(whole.begin(), whole.begin() + std::ptrdiff_t(length)));
    try {
      readVolume(path);
      ADD_FAILURE() << "a file cut to " << length << " of " << whole.size() << " bytes was read";
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()).rfind(path.string(), 0), 0u) << error.what();
    }
  }
}

TEST(DicomStructure, TheDamageIsLocated) {
  Bytes whole = dicomSlice();
  whole.resize(whole.size() - 5);
  const DicomStructure cut = checkDicomStructure(written("short.dcm", whole));
  EXPECT_EQ(cut.verdict, DicomStructure::Verdict::Damaged);
  EXPECT_NE(cut.problem.find("(7FE0,0010)"), std::string::npos) << cut.problem;
  EXPECT_NE(cut.problem.find("claims 24 bytes, 19 remain"), std::string::npos) << cut.problem;

  DicomOptions open;
  open.openSequence = true;
  const DicomStructure unclosed = checkDicomStructure(written("open.dcm", dicomSlice(open)));
  EXPECT_EQ(unclosed.verdict, DicomStructure::Verdict::Damaged);
  EXPECT_NE(unclosed.problem.find("not closed"), std::string::npos) << unclosed.problem;

  DicomOptions frames;
  frames.frameIncrementOnly = true;
  const DicomStructure pointer = checkDicomStructure(written("frames.dcm", dicomSlice(frames)));
  EXPECT_EQ(pointer.verdict, DicomStructure::Verdict::Damaged);
  EXPECT_NE(pointer.problem.find("(0028,0008)"), std::string::npos) << pointer.problem;
  EXPECT_THROW(readVolume(written("frames.dcm", dicomSlice(frames))), InputError);
}

// Each of these made GDCM abort (found by fuzzing); they are refused before it reads them.
TEST(DicomStructure, ImageAttributesGdcmAssertsOnAreRefused) {
  auto expectDamaged = [](const DicomOptions& options, const std::string& mentions) {
    const auto path = written("attributes.dcm", dicomSlice(options));
    const DicomStructure structure = checkDicomStructure(path);
    EXPECT_EQ(structure.verdict, DicomStructure::Verdict::Damaged) << mentions;
    EXPECT_NE(structure.problem.find(mentions), std::string::npos) << structure.problem;
    EXPECT_THROW(readVolume(path), InputError) << mentions;
  };
  DicomOptions samples;
  samples.samplesPerPixel = 5;
  expectDamaged(samples, "5 samples per pixel");
  DicomOptions bits;
  bits.bitsStored = 17;
  expectDamaged(bits, "bits stored (17) exceed bits allocated (16)");
  DicomOptions vr;
  vr.metaUidVr = "QQ";
  expectDamaged(vr, "no known value representation");
}

// Files that declare explicit VR and hold implicit VR exist; GDCM reads them, so must fathom.
TEST(DicomStructure, AnEncodingOtherThanTheDeclaredOneIsStillRead) {
  DicomOptions mislabelled;
  mislabelled.explicitData = false;
  auto path = written("mislabelled.dcm", dicomSlice(mislabelled));
  EXPECT_EQ(checkDicomStructure(path).verdict, DicomStructure::Verdict::Sound) << checkDicomStructure(path).problem;
  Volume volume = readVolume(path);
  EXPECT_EQ(volume.channel(0)[11], float(100 + 77));

  DicomOptions implicit = mislabelled;
  implicit.declareImplicit = true;
  EXPECT_EQ(readVolume(written("implicit.dcm", dicomSlice(implicit))).channel(0)[5], float(135));
}

TEST(DicomStructure, OtherFilesAreNotDicom) {
  EXPECT_EQ(checkDicomStructure(written("LICENSE.txt", Bytes{'C', 'r', 'e', 'a', 't', 'i', 'v', 'e', ' ', 'C', 'o', 'm'})).verdict,
            DicomStructure::Verdict::NotDicom);
  EXPECT_EQ(checkDicomStructure(written("empty.dcm", {})).verdict, DicomStructure::Verdict::NotDicom);
}

}  // namespace
}  // namespace fathom
