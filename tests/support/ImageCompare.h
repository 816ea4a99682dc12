#pragma once
// How different two images are: the largest per-channel difference, the mean absolute difference,
// and a structural similarity (SSIM on luminance over 8x8 windows, 1 = identical, below ~0.9 =
// visibly different structure). Image tests and baselines use it.
#include "fathom/image/Image.h"

namespace fathom {

struct ImageDifference {
  int maxChannelDifference = 0;        // 0..255 over R, G, B, A
  double meanAbsoluteDifference = 0;   // per channel value, 0..255
  double ssim = 1;                     // structural similarity of the luminance
};

// Throws ParameterError when the sizes differ.
ImageDifference compareImages(const Image& a, const Image& b);

}  // namespace fathom
