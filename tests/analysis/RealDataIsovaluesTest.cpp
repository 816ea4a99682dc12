// Boundary iso-values on the real CT heads in ../shared/data (skipped when absent).
//
// Reference intensity ranges were established independently with numpy/nibabel on the raw data:
// - CT_pitch.nii.gz (8-bit, windowed): the volume histogram has modes at 0 (air, 1.6M voxels),
//   4-30 (brain and scalp, dark in this window), 152-160 (the phantom's geometric inserts) and
//   236-248 (bone). Lines through the skull (e.g. z=10, y=124 along x: 0, 18, 28, 42, 55, 61, 63,
//   ..., 212, 241, 240 ...) show scalp at 18-63 next to air and bone at 220-245. So air/skin lies
//   between 0 and ~30 (midpoint ~15) and soft tissue/bone between ~30 and ~240 (midpoint ~135).
// - headsq quarter (16-bit): air ~85-120 (x-line z=46, y=32: 106, 108, 110, 101, 202, 971, 943 ...),
//   soft tissue 940-1150, bone 1440-2300 in 2-3 voxels; VTK's Medical examples use 500 (skin)
//   and 1150 (bone) on this very file. Air/skin midpoint ~550, soft/bone ~1300-1600 (thin bone at
//   3.2 mm spacing loses its peak when blurred, so the surface sits low, near VTK's 1150).
#include <gtest/gtest.h>

#include "TestData.h"
#include "fathom/analysis/BoundaryIsovalues.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

bool hasPeakIn(const ScaleIsovalues& result, double low, double high, size_t top) {
  for (size_t rank = 0; rank < std::min(top, result.peaks.size()); ++rank)
    if (result.peaks[rank].value >= low && result.peaks[rank].value <= high) return true;
  return false;
}

std::string listPeaks(const ScaleIsovalues& result) {
  std::string text;
  for (const Isovalue& peak : result.peaks) text += " " + std::to_string(peak.value);
  return text;
}

TEST(RealDataIsovalues, CtPitchHasSkinAndBoneBoundaries) {
  FATHOM_REQUIRE_SHARED(path, "ct-head-pitch/CT_pitch.nii.gz");
  Volume volume = readVolume(path);
  for (double sigma : {0.7, 1.0}) {
    ScaleIsovalues result = findIsovalues(volume, 0, {.sigma = sigma});
    EXPECT_TRUE(hasPeakIn(result, 5, 30, 4)) << "air/skin, sigma " << sigma << ":" << listPeaks(result);
    EXPECT_TRUE(hasPeakIn(result, 100, 160, 4)) << "soft tissue/bone, sigma " << sigma << ":" << listPeaks(result);
  }
}

TEST(RealDataIsovalues, HeadsqQuarterHasSkinAndBoneBoundaries) {
  FATHOM_REQUIRE_SHARED(path, "vtk-headsq-quarter/quarter.nhdr");
  Volume volume = readVolume(path);
  for (double sigma : {0.7, 1.0}) {
    ScaleIsovalues result = findIsovalues(volume, 0, {.sigma = sigma});
    EXPECT_TRUE(hasPeakIn(result, 400, 750, 4)) << "air/skin, sigma " << sigma << ":" << listPeaks(result);
    EXPECT_TRUE(hasPeakIn(result, 1000, 1600, 4)) << "soft tissue/bone, sigma " << sigma << ":" << listPeaks(result);
  }
}

}  // namespace
}  // namespace fathom
