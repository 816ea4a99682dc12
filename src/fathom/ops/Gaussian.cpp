#include "fathom/ops/Gaussian.h"

#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/ops/LinePass.h"

namespace fathom {

namespace {
constexpr double maximumSigma = 64;

ParamSpec sigmaSpec(const char* name, const char* help) {
  return ParamSpec{.name = name, .type = ParamType::Number, .defaultValue = 1.0, .minimum = 0,
                   .maximum = maximumSigma, .minimumExclusive = true, .unit = "voxels (spacing units if physical)",
                   .voxelLength = true, .voxelLengthUnless = "physical", .help = help, .optional = true};
}
}  // namespace

const OperationInfo& Gaussian::describe() {
  static const OperationInfo info{
      "gaussian",
      OperationKind::Neighborhood,
      "Gaussian smoothing, separable, truncated at 4 sigma",
      {sigmaSpec("sigma", "standard deviation on every axis (default 1 when no sigma is given)"),
       sigmaSpec("sigma_x", "standard deviation along x (give all three of sigma_x/y/z instead of sigma)"),
       sigmaSpec("sigma_y", "standard deviation along y"),
       sigmaSpec("sigma_z", "standard deviation along z"),
       ParamSpec{.name = "physical", .type = ParamType::Boolean, .defaultValue = false,
                 .help = "sigmas are in the volume's spacing units (e.g. mm), not voxels"}}};
  return info;
}

Gaussian::Gaussian(ParamSet params, const SourceInfo& source) {
  const bool isotropic = params.has("sigma");
  const bool anyAxis = params.has("sigma_x") || params.has("sigma_y") || params.has("sigma_z");
  const bool allAxes = params.has("sigma_x") && params.has("sigma_y") && params.has("sigma_z");
  if (isotropic && anyAxis)
    throw ParameterError("gaussian: give either 'sigma' or 'sigma_x', 'sigma_y', 'sigma_z', not both");
  if (anyAxis && !allAxes)
    throw ParameterError("gaussian: 'sigma_x', 'sigma_y' and 'sigma_z' must be given together (or use 'sigma')");
  const char* axisNames[3] = {"sigma_x", "sigma_y", "sigma_z"};
  for (int axis = 0; axis < 3; ++axis) {
    double sigma = allAxes ? params.number(axisNames[axis]) : isotropic ? params.number("sigma") : 1.0;
    if (params.boolean("physical")) {
      double spacing = source.grid.spacing[axis];
      if (!(spacing > 0))
        throw ParameterError("gaussian: 'physical' needs a positive spacing, axis " + std::to_string(axis) +
                             " has " + std::to_string(spacing));
      sigma /= spacing;
    }
    if (!(sigma > 0) || sigma > maximumSigma)
      throw ParameterError("gaussian: sigma along axis " + std::to_string(axis) + " = " + std::to_string(sigma) +
                           " voxels; allowed: (0, 64] voxels");
    sigma_[size_t(axis)] = sigma;
    int64_t reach = int64_t(std::ceil(4 * sigma));
    radius_[axis] = reach;
    std::vector<double> weights(size_t(2 * reach + 1));
    double sum = 0;
    // The center's weight is exp(-0) = 1 for every sigma; written out, because for a sigma whose
    // square underflows (1e-300) the formula gives 0/0 = NaN and the whole output would be NaN.
    for (int64_t d = -reach; d <= reach; ++d)
      sum += weights[size_t(d + reach)] = d == 0 ? 1.0 : std::exp(-0.5 * double(d * d) / (sigma * sigma));
    auto& target = weights_[size_t(axis)];
    target.resize(weights.size());
    for (size_t index = 0; index < weights.size(); ++index) target[index] = float(weights[index] / sum);
  }
  params_ = std::move(params);
}

void Gaussian::compute(const ConstBlock& input, const Block& output) const {
  detail::separablePasses(input, output, radius_, [&](int axis) {
    const std::vector<float>& weights = weights_[size_t(axis)];
    const int64_t reach = int64_t(weights.size() / 2);
    return [&weights, reach](const float* const* taps, float* out, int64_t width) {
      const float* center = taps[reach];
      const float centerWeight = weights[size_t(reach)];
      for (int64_t i = 0; i < width; ++i) out[i] = centerWeight * center[i];
      // Symmetric taps share one multiply; the order of additions is fixed, so every brick gives
      // the same bits.
      for (int64_t d = 0; d < reach; ++d) {
        const float weight = weights[size_t(d)];
        const float* before = taps[d];
        const float* after = taps[2 * reach - d];
        for (int64_t i = 0; i < width; ++i) out[i] += weight * (before[i] + after[i]);
      }
    };
  });
}

}  // namespace fathom
