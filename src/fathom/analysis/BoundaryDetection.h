#pragma once
// The boundary detector behind boundary iso-values (paper 3.3): smooth at a scale sigma, take the
// gradient magnitude, and find where along the gradient it peaks. Plain thresholding of the
// magnitude selects a band around each boundary whose intensities pile up near the band's edges
// (a blurred step spends most of its voxels where its gradient is low); keeping only the ridge
// of the magnitude along the gradient (Canny's non-maximum suppression) and reading the
// original intensity at the ridge's sub-voxel position puts the samples on the boundary itself.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

enum class BoundaryMethod {
  Plain,       // every voxel above the gradient threshold, its own intensity
  Suppressed,  // only ridge voxels (magnitude >= both neighbors along the gradient), own intensity
  Subvoxel,    // ridge voxels, intensity interpolated at the ridge's sub-voxel position
};
std::string_view toString(BoundaryMethod method);
BoundaryMethod boundaryMethodFromString(std::string_view name);  // plain|nms|subvoxel; ParameterError otherwise

struct BoundaryField {
  Grid grid;
  double sigma = 0;
  std::vector<float> magnitude;  // gradient_magnitude of the gaussian-smoothed channel, per voxel
  std::vector<uint8_t> ridge;    // 1 where the magnitude is a maximum along the gradient direction
  // On ridge voxels: the original intensity at the sub-voxel maximum of the magnitude along the
  // gradient (trilinear); elsewhere the voxel's own intensity.
  std::vector<float> refined;
};

// Runs the detector on channel `channel` at scale `sigma` (voxels; 0 = no smoothing) with the
// operations `gaussian` and `gradient_magnitude` of the catalog, on the whole volume.
// Throws ParameterError for a bad sigma or channel.
BoundaryField detectBoundaries(const Volume& volume, int channel, double sigma);

// The per-voxel intensity a method histograms, and whether a voxel is a candidate at all
// (before the gradient threshold): Plain takes all voxels, the others only ridge voxels.
std::span<const float> boundaryValues(const BoundaryField& field, std::span<const float> original,
                                      BoundaryMethod method);
bool isCandidate(const BoundaryField& field, BoundaryMethod method, size_t voxel);

}  // namespace fathom
