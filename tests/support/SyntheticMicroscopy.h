#pragma once
// Fluorescence stacks with known truth, for tests of what the defaults show: round objects of
// several sizes and brightnesses on a background offset, blurred edges (a microscope's PSF, far
// narrower than the objects), bleaching along z, anisotropic voxels, Poisson shot noise on the
// expected photon counts plus Gaussian read noise, rounded to whole counts as a camera stores them.
// Each channel has objects of its own.
#include <cstdint>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom::test {

struct SyntheticObject {
  double x, y, z;     // center, in voxels
  double radius;      // physical units
  double brightness;  // expected photons above the background at the center (before bleaching)
  int channel = 0;
};

struct SyntheticMicroscopyOptions {
  Index3 dims{96, 96, 24};
  Vec3 spacing{0.2, 0.2, 0.6};  // µm: z three times coarser, as in confocal stacks
  int channels = 1;
  double background = 100;      // expected photons of the background
  double readNoise = 3;         // standard deviation, counts
  double bleachLength = 40;     // signal falls as exp(-z / bleachLength) (z in voxels); 0 = none
  double edgeWidth = 0.15;      // physical width of the objects' blurred edge
  int objectsPerChannel = 12;
  uint32_t seed = 1;
};

struct SyntheticMicroscopy {
  Volume volume;
  std::vector<SyntheticObject> objects;
  // Per channel, per voxel (x fastest): 1 inside an object of that channel.
  std::vector<std::vector<uint8_t>> truth;
};

// Objects of radii 0.6-2 µm and brightness 40-150 photons (4 to 14 noise deviations at the default
// background), placed without overlap inside the
// stack (not cut by its faces).
SyntheticMicroscopy makeSyntheticMicroscopy(const SyntheticMicroscopyOptions& options = {});

}  // namespace fathom::test
