// The ray caster against answers known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "RenderTestSupport.h"
#include "fathom/render/VolumeRenderer.h"
#include "fathom/volume/Downsample.h"

namespace fathom {
namespace {

using test::frontPixelPosition;
using test::orthographicFront;

constexpr Index3 kDims{64, 64, 64};
constexpr double kCenter = 31.5, kRadius = 20, kPixel = 0.5;
constexpr int kSize = 128;

double distanceFromCenter(double x, double y, double z) {
  return std::sqrt((x - kCenter) * (x - kCenter) + (y - kCenter) * (y - kCenter) + (z - kCenter) * (z - kCenter));
}

// The field's 0.5 level is the sphere (a clamped distance ramp is exact under trilinear
// interpolation away from the ramp's kinks).
Volume sphereRamp() {
  return test::makeVolume(kDims, [](int64_t x, int64_t y, int64_t z) {
    return std::clamp(kRadius - distanceFromCenter(double(x), double(y), double(z)) + 0.5, 0.0, 1.0);
  });
}

// Opacity a step at 0.5, `opacityPerVoxel` per unit length inside; no shading.
ColoringSettings stepOpacity(double opacityPerVoxel) {
  ColoringSettings coloring;
  coloring.range = std::array<double, 2>{0, 1};
  coloring.opacityPoints = {{0, 0}, {0.4995, 0}, {0.5005, opacityPerVoxel}, {1, opacityPerVoxel}};
  coloring.shading = false;
  return coloring;
}

// Each checked pixel's opacity against 1 - exp(-tau * chord) of the sphere, tau = -ln(1 - a):
// how many are off by more than `tolerance`, and the mean error. `kept(x, z)`: the pixel's ray is
// inside the crop and clip planes; `skipped(x, z, d)`: it straddles an edge (d from the center).
struct SphereCheck {
  int wrong = 0;
  double meanError = 0;
};
template <class Kept, class Skipped>
SphereCheck checkBeerLambert(const Image& image, double opacityPerVoxel, double tolerance, Kept kept, Skipped skipped) {
  const double tau = -std::log(1 - opacityPerVoxel);
  SphereCheck check;
  double errorSum = 0;
  int checked = 0;
  for (int py = 0; py < kSize; ++py)
    for (int px = 0; px < kSize; ++px) {
      auto [x, z] = frontPixelPosition(kDims, kSize, kPixel, px, py);
      double d = std::hypot(x - kCenter, z - kCenter);
      if (skipped(x, z, d)) continue;
      double chord = kept(x, z) && d < kRadius ? 2 * std::sqrt(kRadius * kRadius - d * d) : 0;
      double error = image.pixel(px, py)[3] / 255.0 - (1 - std::exp(-tau * chord));
      check.wrong += std::fabs(error) > tolerance;
      errorSum += error;
      ++checked;
    }
  check.meanError = errorSum / checked;
  return check;
}

// A sphere of constant density seen orthographically: the opacity of a ray at distance d from the
// center is 1 - exp(-tau * chord), chord = 2 sqrt(R^2 - d^2), with tau = -ln(1 - a) for the
// table's opacity a per unit length.
TEST(RenderAnalytic, DvrSphereOpacityFollowsBeerLambert) {
  Volume volume = sphereRamp();
  constexpr double opacityPerVoxel = 0.05;
  ColoringSettings coloring = stepOpacity(opacityPerVoxel);
  RenderSettings settings = orthographicFront(kDims, kSize, kPixel);
  settings.sampleDistance = 0.25;
  Image image = renderField(test::denseField(volume), coloring, settings);
  // The silhouette is skipped, where a pixel straddles the edge.
  SphereCheck check = checkBeerLambert(image, opacityPerVoxel, 0.02, [](double, double) { return true; },
                                       [](double, double, double d) { return std::fabs(d - kRadius) < 1.0; });
  EXPECT_EQ(check.wrong, 0);
  // Jittered sampling is unbiased: the errors average out.
  EXPECT_LT(std::fabs(check.meanError), 0.004);
}

// The same sphere on a level twice as coarse (the first picture after an edit): a renderer told
// the level keeps the full volume's opacity per length, crop box and clip planes, so the opacity
// still follows Beer-Lambert, and the left upper quarter is what remains of the crop (x < 31.5)
// and the plane (z >= 31.5), both given in the full volume's indices.
TEST(RenderAnalytic, PreviewLevelKeepsBeerLambertAndTheCrop) {
  Volume coarse = downsample(sphereRamp(), 2);
  constexpr double opacityPerVoxel = 0.05;
  ColoringSettings coloring = stepOpacity(opacityPerVoxel);
  RenderSettings settings = orthographicFront(kDims, kSize, kPixel);
  settings.sampleDistance = 0.25;
  settings.crop = std::array<double, 6>{-0.5, kCenter, -0.5, 63.5, -0.5, 63.5};
  settings.clipPlanes = {{0, 0, 1, -kCenter}};
  VolumeRenderer renderer({{test::denseField(coarse), coloring, std::nullopt}}, 2);
  Image image = renderer.render(settings);
  // Averaging 2^3 blocks widens the sphere's edge to about two voxels; the cuts are skipped too.
  SphereCheck check = checkBeerLambert(
      image, opacityPerVoxel, 0.03, [](double x, double z) { return x < kCenter && z > kCenter; },
      [](double x, double z, double d) {
        return std::fabs(d - kRadius) < 2.0 || std::fabs(x - kCenter) < 1.5 || std::fabs(z - kCenter) < 1.5;
      });
  EXPECT_EQ(check.wrong, 0);
  EXPECT_LT(std::fabs(check.meanError), 0.006);
}

TEST(RenderAnalytic, MipEqualsTheMaximumAlongEachRay) {
  // g(x, z) times a profile along y with a flat top of 1: the maximum along y is g(x, z).
  constexpr double sigma = 10;
  auto g = [&](double x, double z) {
    return std::exp(-((x - 30) * (x - 30) + (z - 34) * (z - 34)) / (2 * sigma * sigma));
  };
  Volume volume = test::makeVolume(kDims, [&](int64_t x, int64_t y, int64_t z) {
    double profile = std::clamp(1.5 - std::fabs(double(y) - 40) / 10, 0.0, 1.0);
    return g(double(x), double(z)) * profile;
  });
  ColoringSettings coloring;
  coloring.range = std::array<double, 2>{0, 1};
  RenderSettings settings = orthographicFront(kDims, kSize, kPixel);
  settings.mode = "mip";
  Image image = renderField(test::denseField(volume), coloring, settings);
  for (int py = 0; py < kSize; py += 3)
    for (int px = 0; px < kSize; px += 3) {
      auto [x, z] = frontPixelPosition(kDims, kSize, kPixel, px, py);
      if (x < 0 || z < 0 || x > 63 || z > 63) continue;
      ASSERT_NEAR(image.pixel(px, py)[0], 255 * g(x, z), 1.5) << "pixel " << px << "," << py;
    }
}

TEST(RenderAnalytic, IsoSurfaceOfASphereIsADiskOfItsRadius) {
  Volume volume = test::makeVolume(kDims, [](int64_t x, int64_t y, int64_t z) {
    return kRadius - distanceFromCenter(double(x), double(y), double(z));
  });
  ColoringSettings coloring;
  RenderSettings settings = orthographicFront(kDims, kSize, kPixel);
  settings.mode = "iso";
  settings.isoValues = {0};
  Image image = renderField(test::denseField(volume), coloring, settings);
  double area = 0;
  for (int py = 0; py < kSize; ++py)
    for (int px = 0; px < kSize; ++px) {
      bool hit = image.pixel(px, py)[3] > 0;
      area += hit;
      auto [x, z] = frontPixelPosition(kDims, kSize, kPixel, px, py);
      double radiusInPixels = std::hypot(x - kCenter, z - kCenter) / kPixel;
      if (radiusInPixels < kRadius / kPixel - 1) {
        EXPECT_TRUE(hit) << px << "," << py;
      }
      if (radiusInPixels > kRadius / kPixel + 1) {
        EXPECT_FALSE(hit) << px << "," << py;
      }
    }
  EXPECT_NEAR(std::sqrt(area / M_PI), kRadius / kPixel, 1.0);
}

// A plane tilted by theta from facing the viewer, lit by the headlight with diffuse light only,
// is as bright as cos(theta) times its color.
TEST(RenderAnalytic, ShadingOfAPlaneFollowsLambert) {
  for (double degrees : {0.0, 30.0, 60.0, 75.0}) {
    double theta = degrees * M_PI / 180;
    // Normal (sin theta, -cos theta, 0): at theta = 0 it points at the camera (which looks along +y).
    Volume volume = test::makeVolume(kDims, [&](int64_t x, int64_t y, int64_t z) {
      return std::sin(theta) * (double(x) - kCenter) - std::cos(theta) * (double(y) - kCenter);
    });
    ColoringSettings coloring;
    coloring.range = std::array<double, 2>{-1, 1};  // iso 0 is mid grey, 0.5
    coloring.ambient = 0;
    coloring.diffuse = 1;
    coloring.specular = 0;
    RenderSettings settings = orthographicFront(kDims, kSize, kPixel);
    settings.mode = "iso";
    settings.isoValues = {0};
    Image image = renderField(test::denseField(volume), coloring, settings);
    const uint8_t* center = image.pixel(kSize / 2, kSize / 2);
    EXPECT_EQ(center[3], 255) << degrees;
    EXPECT_NEAR(center[0] / 255.0, 0.5 * std::cos(theta), 1.0 / 255) << degrees << " degrees";
  }
}

// Anisotropic voxels: 10 x 10 x 10 voxels spaced 1, 1, 3 are a box three times as tall as wide.
TEST(RenderAnalytic, AnisotropicSpacingKeepsPhysicalProportions) {
  Volume volume = test::makeVolume({10, 10, 10}, [](int64_t, int64_t, int64_t) { return 1.0; }, Vec3{1, 1, 3});
  ColoringSettings coloring;
  coloring.range = std::array<double, 2>{0, 1};
  coloring.opacityPoints = {{0, 1}, {1, 1}};
  coloring.shading = false;
  RenderSettings settings;
  settings.view.perspective = false;
  settings.view.azimuth = 0;
  settings.view.elevation = 0;
  settings.view.width = settings.view.height = 200;
  settings.background = {0, 0, 0, 0};
  Image image = renderField(test::denseField(volume), coloring, settings);
  int left = image.width, right = -1, top = image.height, bottom = -1;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.pixel(x, y)[3] > 127) left = std::min(left, x), right = std::max(right, x), top = std::min(top, y), bottom = std::max(bottom, y);
  ASSERT_GE(right, left);
  double width = right - left + 1, height = bottom - top + 1;
  // Physical extent 10 x 30; the view spans the bounding sphere's diameter sqrt(10^2+10^2+30^2).
  double pixelsPerUnit = 200 / std::sqrt(1100.0);
  EXPECT_NEAR(width, 10 * pixelsPerUnit, 1.0);
  EXPECT_NEAR(height, 30 * pixelsPerUnit, 1.0);
  EXPECT_NEAR(height / width, 3.0, 0.06);
}

}  // namespace
}  // namespace fathom
