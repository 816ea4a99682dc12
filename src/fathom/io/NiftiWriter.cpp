// NIfTI-1 (.nii, or .nii.gz when the name ends in .gz): float32, sform and qform both set from the
// grid (code 2, "aligned"), channels along the 4th dimension. Grids read from LPS formats (DICOM,
// most NRRD) are turned into NIfTI's RAS+ by negating x and y.
#include <cmath>
#include <cstring>

#include "fathom/core/Error.h"
#include "fathom/io/Endian.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/ParallelDeflate.h"
#include "fathom/io/VolumeWriters.h"
#include "fathom/io/VoxelEncoding.h"

namespace fathom {
namespace {

bool isLps(const Volume& volume) {
  auto it = volume.metadata.find("space");
  if (it == volume.metadata.end()) return false;
  return it->second == "LPS" || it->second == "left-posterior-superior";
}

// nifti1_io's mat44_to_quatern for an orthonormal rotation (columns = axis directions).
void rotationToQuaternion(double r[3][3], double& qfac, double& b, double& c, double& d) {
  double determinant = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
                       r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                       r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
  qfac = determinant < 0 ? -1 : 1;
  if (qfac < 0)
    for (int row = 0; row < 3; ++row) r[row][2] = -r[row][2];
  double a = r[0][0] + r[1][1] + r[2][2] + 1.0;
  if (a > 0.5) {
    a = 0.5 * std::sqrt(a);
    b = 0.25 * (r[2][1] - r[1][2]) / a;
    c = 0.25 * (r[0][2] - r[2][0]) / a;
    d = 0.25 * (r[1][0] - r[0][1]) / a;
  } else {
    double xd = 1.0 + r[0][0] - (r[1][1] + r[2][2]);
    double yd = 1.0 + r[1][1] - (r[0][0] + r[2][2]);
    double zd = 1.0 + r[2][2] - (r[0][0] + r[1][1]);
    if (xd > 1.0) {
      b = 0.5 * std::sqrt(xd);
      c = 0.25 * (r[0][1] + r[1][0]) / b;
      d = 0.25 * (r[0][2] + r[2][0]) / b;
      a = 0.25 * (r[2][1] - r[1][2]) / b;
    } else if (yd > 1.0) {
      c = 0.5 * std::sqrt(yd);
      b = 0.25 * (r[0][1] + r[1][0]) / c;
      d = 0.25 * (r[1][2] + r[2][1]) / c;
      a = 0.25 * (r[0][2] - r[2][0]) / c;
    } else {
      d = 0.5 * std::sqrt(zd);
      b = 0.25 * (r[0][2] + r[2][0]) / d;
      c = 0.25 * (r[1][2] + r[2][1]) / d;
      a = 0.25 * (r[1][0] - r[0][1]) / d;
    }
    if (a < 0) b = -b, c = -c, d = -d;
  }
}

}  // namespace

void writeNifti(const Volume& volume, const std::filesystem::path& target, int level, const ProgressReport& progress) {
  const bool compress = level > 0;
  const Grid& grid = volume.grid();
  std::vector<uint8_t> header(352, 0);
  uint8_t* p = header.data();
  storeValue<int32_t>(p, 348);
  const int channels = volume.channelCount();
  int16_t dims[8] = {int16_t(channels > 1 ? 4 : 3), 1, 1, 1, int16_t(channels), 1, 1, 1};
  for (int axis = 0; axis < 3; ++axis) {
    if (grid.dims[axis] > 32767)
      throw UnsupportedError(target.string() + ": NIfTI-1 cannot store more than 32767 voxels along an axis");
    dims[axis + 1] = int16_t(grid.dims[axis]);
  }
  for (int index = 0; index < 8; ++index) storeValue<int16_t>(p + 40 + 2 * index, dims[index]);
  storeValue<int16_t>(p + 70, 16);  // float32
  storeValue<int16_t>(p + 72, 32);
  storeValue<float>(p + 108, 352.0f);  // vox_offset
  storeValue<float>(p + 112, 1.0f);    // scl_slope
  int unitCode = grid.unit == "mm" ? 2 : grid.unit == "µm" ? 3 : grid.unit == "m" ? 1 : 0;
  p[123] = uint8_t(unitCode);
  std::string description = "fathom";
  std::memcpy(p + 148, description.data(), description.size());

  // World matrix in RAS+.
  double flip[3] = {1, 1, 1};
  if (isLps(volume)) flip[0] = flip[1] = -1;
  double rotation[3][3];
  for (int row = 0; row < 3; ++row)
    for (int axis = 0; axis < 3; ++axis) rotation[row][axis] = flip[row] * grid.direction[size_t(row * 3 + axis)];
  for (int row = 0; row < 3; ++row) {
    for (int axis = 0; axis < 3; ++axis)
      storeValue<float>(p + 280 + 16 * row + 4 * axis, float(rotation[row][axis] * grid.spacing[axis]));
    storeValue<float>(p + 280 + 16 * row + 12, float(flip[row] * grid.origin[row]));
  }
  double qfac = 1, b = 0, c = 0, d = 0;
  rotationToQuaternion(rotation, qfac, b, c, d);
  storeValue<float>(p + 76, float(qfac));
  for (int axis = 0; axis < 3; ++axis) storeValue<float>(p + 80 + 4 * axis, float(grid.spacing[axis]));
  storeValue<float>(p + 92, 1.0f);
  storeValue<int16_t>(p + 252, 2);  // qform: aligned
  storeValue<int16_t>(p + 254, 2);  // sform: aligned
  storeValue<float>(p + 256, float(b));
  storeValue<float>(p + 260, float(c));
  storeValue<float>(p + 264, float(d));
  for (int row = 0; row < 3; ++row) storeValue<float>(p + 268 + 4 * row, float(flip[row] * grid.origin[row]));
  std::memcpy(p + 344, "n+1\0", 4);

  FileSink sink(target, target);
  if (compress) {
    ParallelDeflate deflate(ParallelDeflate::Format::Gzip, level, [&](std::span<const uint8_t> piece) { sink.write(piece); },
                            target.string());
    deflate.write(header);
    forEachPlanarFloatPiece(volume, [&](std::span<const uint8_t> piece) { deflate.write(piece); }, progress);
    deflate.finish();
  } else {
    sink.write(header);
    forEachPlanarFloatPiece(volume, [&](std::span<const uint8_t> piece) { sink.write(piece); }, progress);
  }
  sink.close();
}

}  // namespace fathom
