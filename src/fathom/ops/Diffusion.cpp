#include "fathom/ops/Diffusion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fathom/core/Parallel.h"

namespace fathom {

const OperationInfo& Diffusion::describe() {
  static const OperationInfo info{
      "diffusion",
      OperationKind::Iterative,
      "Perona-Malik anisotropic diffusion: smooths inside regions, keeps edges stronger than K",
      {ParamSpec{.name = "iterations", .type = ParamType::Integer, .defaultValue = 5.0, .minimum = 1, .maximum = 100,
                 .help = "number of explicit time steps (each reaches one voxel further)"},
       ParamSpec{.name = "dt", .type = ParamType::Number, .defaultValue = 1.0 / 7.0, .minimum = 0,
                 .maximum = 1.0 / 7.0, .minimumExclusive = true, .help = "time step; at most 1/7 for stability"},
       ParamSpec{.name = "conductance", .type = ParamType::Number, .defaultValue = 1.0, .required = true, .minimum = 0,
                 .minimumExclusive = true, .unit = "intensity",
                 .help = "K: intensity differences well below K are smoothed, well above K kept"},
       ParamSpec{.name = "function", .type = ParamType::Choice, .defaultValue = std::string("exp"),
                 .choices = {"exp", "quadratic"},
                 .help = "conductance g(s): exp(-(s/K)^2) or 1/(1+(s/K)^2)"}}};
  return info;
}

Diffusion::Diffusion(ParamSet params, const SourceInfo&)
    : iterations_(params.integer("iterations")),
      dt_(float(params.number("dt"))),
      inverseConductanceSquared_(float(1.0 / (params.number("conductance") * params.number("conductance")))),
      exponential_(params.choice("function") == "exp") {
  params_ = std::move(params);
}

namespace {
template <bool Exponential>
inline float flux(float difference, float inverseKSquared) {
  float ratio = difference * difference * inverseKSquared;
  float conductance = Exponential ? std::exp(-ratio) : 1.0f / (1.0f + ratio);
  return conductance * difference;
}

template <bool Exponential>
void diffuseStep(const ConstBlock& source, const Block& target, float dt, float inverseKSquared) {
  const Box& in = source.box;
  const Box& out = target.box;
  const int64_t width = out.size().x;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    std::vector<float> padded(size_t(width + 2));
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        for (int64_t i = 0; i < width + 2; ++i)
          padded[size_t(i)] = source.at(std::clamp(out.lower.x - 1 + i, in.lower.x, in.upper.x - 1), y, z);
        const float* center = padded.data() + 1;
        const float* south = &source.at(out.lower.x, std::max(y - 1, in.lower.y), z);
        const float* north = &source.at(out.lower.x, std::min(y + 1, in.upper.y - 1), z);
        const float* below = &source.at(out.lower.x, y, std::max(z - 1, in.lower.z));
        const float* above = &source.at(out.lower.x, y, std::min(z + 1, in.upper.z - 1));
        float* result = &target.at(out.lower.x, y, z);
        for (int64_t i = 0; i < width; ++i) {
          const float value = center[i];
          float sum = flux<Exponential>(center[i - 1] - value, inverseKSquared);
          sum += flux<Exponential>(center[i + 1] - value, inverseKSquared);
          sum += flux<Exponential>(south[i] - value, inverseKSquared);
          sum += flux<Exponential>(north[i] - value, inverseKSquared);
          sum += flux<Exponential>(below[i] - value, inverseKSquared);
          sum += flux<Exponential>(above[i] - value, inverseKSquared);
          result[i] = value + dt * sum;
        }
      }
  });
}
}  // namespace

void Diffusion::compute(const ConstBlock& input, const Block& output) const {
  // Iteration k computes the output box grown by (iterations - k), clipped to the input box (which
  // is the volume there); its neighbors then lie in the previous iteration's box or outside the
  // volume, where clamping to that box equals clamping to the volume.
  std::vector<float> current, next;
  ConstBlock source = input;
  for (int iteration = 1; iteration <= iterations_; ++iteration) {
    int64_t reach = iterations_ - iteration;
    Block target = output;
    if (reach > 0) {
      Box box = output.box.grown({reach, reach, reach}).intersected(input.box);
      next.resize(size_t(box.voxelCount()));
      target = Block{box, next.data()};
    }
    if (exponential_) diffuseStep<true>(source, target, dt_, inverseConductanceSquared_);
    else diffuseStep<false>(source, target, dt_, inverseConductanceSquared_);
    if (reach > 0) {
      std::swap(current, next);
      source = ConstBlock{target.box, current.data()};
    }
  }
}

}  // namespace fathom
