// Agreement with independent implementations on real data: the outputs in reference/ were made by
// reference/make_references.py (scipy.ndimage with mode='nearest'; numpy for diffusion and
// equalize) on a 16³ crop of vtk-headmr/HeadMRVolume.raw (VTK's example data, BSD-3-Clause), kept
// beside them as reference/headmr-crop16.u8 (4 KiB, z slowest) so a fresh clone runs these tests.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "OpsTestSupport.h"

namespace fathom {
using namespace fathom::test;

namespace {
constexpr int64_t edge = 16;

Volume loadCrop(bool squareRoot) {
  std::ifstream stream(std::string(FATHOM_SOURCE_DIR) + "/tests/ops/reference/headmr-crop16.u8", std::ios::binary);
  std::vector<unsigned char> bytes(size_t(edge * edge * edge));
  stream.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  EXPECT_EQ(stream.gcount(), std::streamsize(bytes.size()));
  return makeVolume({edge, edge, edge}, [&](int64_t x, int64_t y, int64_t z) {
    float value = float(bytes[size_t((z * edge + y) * edge + x)]);
    // The "f32" input: sqrt and the product are correctly rounded in numpy and here alike.
    return squareRoot ? std::sqrt(value) * 1.7f : value;
  });
}

std::vector<float> loadReference(const std::string& name) {
  std::ifstream stream(std::string(FATHOM_SOURCE_DIR) + "/tests/ops/reference/" + name + ".f32", std::ios::binary);
  std::vector<float> values(size_t(edge * edge * edge));
  stream.read(reinterpret_cast<char*>(values.data()), std::streamsize(values.size() * sizeof(float)));
  EXPECT_EQ(stream.gcount(), std::streamsize(values.size() * sizeof(float))) << name;
  return values;
}

enum class Tolerance { Exact, Convolution, Iterative };

struct ReferenceCase {
  std::string reference;
  std::string op;
  ParamMap params;
  Tolerance tolerance;
};
}  // namespace

class ReferenceAgreement : public ::testing::TestWithParam<ReferenceCase> {};

TEST_P(ReferenceAgreement, MatchesTheIndependentImplementation) {
  const ReferenceCase& c = GetParam();
  const bool floatInput = c.reference.find("_f32") != std::string::npos;
  Volume volume = loadCrop(floatInput);
  auto op = makeOp(c.op, c.params, volume);
  auto result = computeWhole(*op, volume);
  auto expected = loadReference(c.reference);
  SourceInfo source = sourceOf(volume);
  const double range = source.max - source.min;
  // Exact: selections (median, min, max) and the mean, whose passes sum in double and round to
  // float as scipy's do (scipy keeps a running sum, fathom sums each window; on these crops that
  // never changes a bit). Convolution: 1e-4 of the input's value range; Iterative (diffusion,
  // equalize): 1e-3 of it.
  double tolerance = c.tolerance == Tolerance::Exact         ? 0.0
                     : c.tolerance == Tolerance::Convolution ? 1e-4 * range
                                                             : 1e-3 * range;
  double worst = 0;
  size_t outside = 0;
  for (size_t index = 0; index < expected.size(); ++index) {
    double difference = std::abs(double(result[index]) - double(expected[index]));
    worst = std::max(worst, difference);
    outside += difference > tolerance;
  }
  EXPECT_EQ(outside, 0u) << c.reference << ": worst difference " << worst << ", tolerance " << tolerance;
}

INSTANTIATE_TEST_SUITE_P(
    HeadMR, ReferenceAgreement,
    ::testing::Values(
        ReferenceCase{"median3", "median", {{"size", 3.0}}, Tolerance::Exact},
        ReferenceCase{"median5_f32", "median", {{"size", 5.0}}, Tolerance::Exact},
        ReferenceCase{"median7", "median", {{"size", 7.0}}, Tolerance::Exact},
        ReferenceCase{"dilate3_f32", "dilate", {{"size", 3.0}}, Tolerance::Exact},
        ReferenceCase{"erode5", "erode", {{"size", 5.0}}, Tolerance::Exact},
        ReferenceCase{"mean3_f32", "mean", {{"size", 3.0}}, Tolerance::Exact},
        ReferenceCase{"mean5", "mean", {{"size", 5.0}}, Tolerance::Exact},
        ReferenceCase{"gaussian1.5", "gaussian", {{"sigma", 1.5}}, Tolerance::Convolution},
        ReferenceCase{"gaussian_aniso_f32", "gaussian", {{"sigma_x", 0.8}, {"sigma_y", 1.2}, {"sigma_z", 2.0}},
                      Tolerance::Convolution},
        ReferenceCase{"laplacian_sharpen0.5", "laplacian_sharpen", {{"strength", 0.5}}, Tolerance::Convolution},
        ReferenceCase{"unsharp2_size3", "unsharp", {{"k", 2.0}, {"size", 3.0}}, Tolerance::Convolution},
        ReferenceCase{"gradient_magnitude", "gradient_magnitude", {}, Tolerance::Convolution},
        ReferenceCase{"diffusion_exp", "diffusion",
                      {{"iterations", 5.0}, {"dt", 1.0 / 7.0}, {"conductance", 10.0}, {"function", std::string("exp")}},
                      Tolerance::Iterative},
        ReferenceCase{"diffusion_quadratic_f32", "diffusion",
                      {{"iterations", 4.0}, {"dt", 0.1}, {"conductance", 0.5}, {"function", std::string("quadratic")}},
                      Tolerance::Iterative},
        ReferenceCase{"equalize256", "equalize", {{"bins", 256.0}}, Tolerance::Iterative}),
    [](const ::testing::TestParamInfo<ReferenceCase>& info) {
      std::string name = info.param.reference;
      for (char& character : name)
        if (!std::isalnum(static_cast<unsigned char>(character))) character = '_';
      return name;
    });

}  // namespace fathom
