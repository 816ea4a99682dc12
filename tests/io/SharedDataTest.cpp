// Every volume in ../shared/data read by readVolume, checked against numbers from independent
// tools. The references were computed with /usr/bin/python3 (Debian 12: numpy 1.24, nibabel 5.0,
// tifffile 2023.2.3, pydicom 2.3.1) by tests/io/reference/make_references.py, whose method per format is:
//   NIfTI: nibabel img.get_fdata(); spacing = column norms of img.affine
//   TIFF: tifffile TiffFile.asarray() (ImageJ metadata from imagej_metadata, XResolution tag)
//   NRRD headsq: numpy.fromfile of quarter.1..93 as '<i2'; MetaImage: numpy.fromfile of the .raw
//   VTK legacy: numpy.frombuffer('>u1') after "LOOKUP_TABLE default\n"
//   VTI: base64 + zlib block by block with Python's base64/zlib; SLC: the run-length code of
//   vtkSLCReader reimplemented in Python; DICOM: pydicom pixel_array sorted by
//   ImagePositionPatient along the slice normal.
// Statistics are over all channels; std is the population standard deviation.
#include <gtest/gtest.h>

#include <cmath>

#include "TestData.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

struct Reference {
  const char* path;
  Index3 dims;
  VoxelType type;
  Vec3 spacing;
  const char* unit;
  int channels;
  double min, max, mean, std;
};

struct Moments {
  double min = INFINITY, max = -INFINITY, mean = 0, std = 0;
};

Moments momentsOf(const Volume& volume, int onlyChannel = -1) {
  Moments moments;
  double sum = 0, sumSquares = 0;
  int64_t count = 0;
  for (int channel = 0; channel < volume.channelCount(); ++channel) {
    if (onlyChannel >= 0 && channel != onlyChannel) continue;
    for (float value : volume.channel(channel)) {
      moments.min = std::min(moments.min, double(value));
      moments.max = std::max(moments.max, double(value));
      sum += value;
      ++count;
    }
  }
  moments.mean = sum / double(count);
  for (int channel = 0; channel < volume.channelCount(); ++channel) {
    if (onlyChannel >= 0 && channel != onlyChannel) continue;
    for (float value : volume.channel(channel)) sumSquares += (value - moments.mean) * (value - moments.mean);
  }
  moments.std = std::sqrt(sumSquares / double(count));
  return moments;
}

void expectRelative(double actual, double expected, double tolerance, const char* what) {
  EXPECT_NEAR(actual, expected, tolerance * std::max(1.0, std::abs(expected))) << what;
}

const Reference kReferences[] = {
    {"ct-engine/engine.nii.gz", {256, 256, 128}, VoxelType::U8, {1, 1, 1}, "mm", 1, 0, 255, 20.693605423, 48.5728003544},
    {"ct-head-pitch/CT_pitch.nii.gz", {175, 248, 58}, VoxelType::U8, {0.8125, 0.812500021, 2.397049525}, "mm", 1, 0, 255,
     38.0100095344, 69.9021712817},
    {"mni-avg152t1/avg152T1_RL_nifti.nii.gz", {91, 109, 91}, VoxelType::U8, {2, 2, 2}, "mm", 1, 0, 255, 82.8971615138,
     79.5962182737},
    // ImageJ hyperstack: 90 pages, page = 2z + c; XResolution 1953591/1000000 px per micron.
    {"neubias-dna-confocal-widefield/xyzc_16bit__dna_conf_wf.tif", {133, 130, 45}, VoxelType::U16,
     {1e6 / 1953591, 1e6 / 1953591, 0.4994126016284111}, "µm", 2, 0, 61711, 706.648360645, 2170.59647975},
    {"brainreg-mouse-brain-100um/downsampled.tiff", {108, 77, 135}, VoxelType::U16, {1, 1, 1}, "", 1, 0, 65535,
     516.230094597, 779.708557782},
    {"neubias-spots/xyz_16bit__spots.tif", {89, 88, 17}, VoxelType::U16, {1e6 / 10623103, 1e6 / 10623103, 0.4}, "µm", 1,
     208, 54004, 1191.44686204, 1596.07628616},
    // ImageJ file without a z spacing: z stays 1.
    {"neubias-drosophila-nuclear-envelope/xyz_nuclear_envelope_drosophila.tif", {305, 224, 14}, VoxelType::U8,
     {1e6 / 4138217, 1e6 / 4138217, 1}, "µm", 1, 1, 251, 49.6609066577, 37.3407249263},
    {"arabidopsis-embryo/arabidopsis-embryo.tif", {109, 112, 106}, VoxelType::U8, {1, 1, 1}, "", 1, 0, 255, 11.477208728,
     18.9512267644},
    {"widefield-bead/data.tif", {64, 64, 64}, VoxelType::F32, {1, 1, 1}, "", 1, 203.625, 3682.375, 339.250253201,
     140.922648378},
    {"cells3d-nucleus-crop/nucleus.tif", {50, 60, 60}, VoxelType::U16, {1, 1, 1}, "", 1, 711, 65535, 8845.53302222,
     8426.75825961},
    // A folder of 30 big-endian single-page slices.
    {"cellfinder-stpt-cells/ch0", {667, 510, 30}, VoxelType::U16, {1, 1, 1}, "", 1, 0, 16075, 262.348320056,
     205.007461877},
    // Detached header with "data file: quarter.%d 1 93 1".
    {"vtk-headsq-quarter/quarter.nhdr", {64, 64, 93}, VoxelType::I16, {3.2, 3.2, 1.5}, "", 1, 0, 3926, 507.687324114,
     579.96602072},
    {"vtk-headmr/HeadMRVolume.mhd", {48, 62, 42}, VoxelType::U8, {4, 4, 4}, "", 1, 0, 255, 24.4682219662, 35.6058361488},
    // ASPECT_RATIO for spacing; one byte more than the data.
    {"vtk-ironprot/ironProt.vtk", {68, 68, 68}, VoxelType::U8, {1, 1, 1}, "", 1, 0, 255, 13.1382588286, 39.6846308498},
    {"vtk-hydrogen/hydrogen.vti", {64, 64, 64}, VoxelType::F32, {1, 1, 1}, "", 1, 0, 1, 0.018524204141, 0.0655665579902},
    // 66³, not 64³; run-length coded slices after a 100×100 RGB icon. Unit code 1 = mm.
    {"vtk-neghip/neghip.slc", {66, 66, 66}, VoxelType::U8, {1, 1, 1}, "mm", 1, 0, 255, 16.7799795475, 43.0719403213},
    {"tcia-mr-scout-dicom", {512, 512, 3}, VoxelType::U16, {0.9765625, 0.9765625, 12}, "mm", 1, 0, 346, 4.3737932841,
     23.9170532976},
};

class SharedDataTest : public ::testing::TestWithParam<Reference> {};

TEST_P(SharedDataTest, MatchesIndependentTools) {
  const Reference& reference = GetParam();
  FATHOM_REQUIRE_SHARED(path, reference.path);
  Volume volume = readVolume(path);
  EXPECT_EQ(volume.dims(), reference.dims);
  EXPECT_EQ(volume.storedType(), reference.type) << toString(volume.storedType());
  EXPECT_EQ(volume.channelCount(), reference.channels);
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(volume.grid().spacing[axis], reference.spacing[axis], 1e-6) << axis;
  EXPECT_EQ(volume.grid().unit, reference.unit);
  Moments moments = momentsOf(volume);
  EXPECT_EQ(moments.min, reference.min);
  EXPECT_EQ(moments.max, reference.max);
  expectRelative(moments.mean, reference.mean, 1e-6, "mean");
  expectRelative(moments.std, reference.std, 1e-6, "std");
}

INSTANTIATE_TEST_SUITE_P(AllFiles, SharedDataTest, ::testing::ValuesIn(kReferences),
                         [](const ::testing::TestParamInfo<Reference>& info) {
                           std::string name = info.param.path;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(SharedDataQuirks, HyperstackChannelsAreInterleavedPages) {
  // tifffile, per channel of the (45, 2, 130, 133) ZCYX array.
  FATHOM_REQUIRE_SHARED(path, "neubias-dna-confocal-widefield/xyzc_16bit__dna_conf_wf.tif");
  Volume volume = readVolume(path);
  ASSERT_EQ(volume.channelCount(), 2);
  Moments confocal = momentsOf(volume, 0), widefield = momentsOf(volume, 1);
  EXPECT_EQ(confocal.min, 0);
  EXPECT_EQ(confocal.max, 61711);
  expectRelative(confocal.mean, 448.142867425, 1e-6, "channel 0 mean");
  expectRelative(confocal.std, 2948.35238287, 1e-6, "channel 0 std");
  EXPECT_EQ(widefield.min, 608);
  EXPECT_EQ(widefield.max, 7480);
  expectRelative(widefield.mean, 965.153853865, 1e-6, "channel 1 mean");
  expectRelative(widefield.std, 772.364034747, 1e-6, "channel 1 std");
}

TEST(SharedDataQuirks, ObliqueCtKeepsTheSformRotation) {
  // nibabel: affine[:3,:3] / column norms, and affine[:3,3].
  FATHOM_REQUIRE_SHARED(path, "ct-head-pitch/CT_pitch.nii.gz");
  Volume volume = readVolume(path);
  const Grid& grid = volume.grid();
  const double expected[9] = {1, 0, 0, 0, 0.958819732, 0.284015312, 0, -0.284015355, 0.958819745};
  for (int index = 0; index < 9; ++index) EXPECT_NEAR(grid.direction[size_t(index)], expected[index], 1e-6) << index;
  EXPECT_NEAR(grid.origin.x, -69.02075958, 1e-5);
  EXPECT_NEAR(grid.origin.y, -134.38560486, 1e-5);
  EXPECT_NEAR(grid.origin.z, -13.56882095, 1e-5);
  EXPECT_TRUE(grid.hasOrientation());
  EXPECT_EQ(volume.metadata.at("nifti.sform_code"), "2");
}

TEST(SharedDataQuirks, EngineOriginFromTheAffine) {
  FATHOM_REQUIRE_SHARED(path, "ct-engine/engine.nii.gz");
  Volume volume = readVolume(path);
  EXPECT_EQ(volume.grid().origin, (Vec3{-127, -127, -64}));
  EXPECT_FALSE(volume.grid().hasOrientation());
}

TEST(SharedDataQuirks, DicomSeriesSortedAlongTheNormal) {
  // pydicom: ImagePositionPatient of the first slice after sorting is (-250, -250, -12); slices at
  // z = -12, 0, 12 along the normal (0, 0, 1).
  FATHOM_REQUIRE_SHARED(path, "tcia-mr-scout-dicom");
  Volume volume = readVolume(path);
  EXPECT_EQ(volume.grid().origin, (Vec3{-250, -250, -12}));
  EXPECT_EQ(volume.metadata.at("space"), "LPS");
}

TEST(SharedDataQuirks, GlobOfSlicesEqualsTheFolder) {
  FATHOM_REQUIRE_SHARED(folder, "cellfinder-stpt-cells/ch0");
  Volume fromGlob = readVolume(folder / "ch0000*.tif");  // ch00000 .. ch00009
  EXPECT_EQ(fromGlob.dims(), (Index3{667, 510, 10}));
  Volume firstSlice = readVolume(folder / "ch00003.tif");
  for (int64_t x = 0; x < 667; x += 37) EXPECT_EQ(fromGlob.at(x, 200, 3), firstSlice.at(x, 200, 0));
}

}  // namespace
}  // namespace fathom
