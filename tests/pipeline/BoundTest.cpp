// Evaluation::bound, what lets the renderer skip space it has not computed, must never be wrong:
// for every operation and for random chains, over random boxes, the values actually computed lie
// inside the bound. It must also be useful: where the source is constant, smoothing, order and
// sharpening steps keep it exactly that constant (up to the rounding margin), and each
// operation's own bound holds for brute-forced inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "EngineTestSupport.h"
#include "TestData.h"

namespace fathom {
namespace {

using test::sampleStep;

// A constant region (x < 24) beside noise on a ramp: tight bounds on one side, loose on the other.
std::shared_ptr<const Volume> boundVolume() {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> noise(-0.2f, 0.2f);
  return std::make_shared<const Volume>(test::makeVolume({41, 27, 19}, [&](int64_t x, int64_t y, int64_t) {
    return x < 24 ? 0.25 : 0.3 + 0.02 * double(x) + 0.01 * double(y) + noise(random);
  }));
}

std::shared_ptr<const Evaluation> build(const std::shared_ptr<const Volume>& volume, std::vector<TransferStep> steps) {
  auto engine = std::make_shared<Engine>(volume, EngineOptions{64 << 20, 8});
  EvaluationRequest request;
  request.steps = std::move(steps);
  request.mode = EvaluationMode::Integrated;
  return Evaluation::build(engine, request);
}

// Returns how many boxes had a bound; fails on any value outside one.
int expectBoundsHold(const std::vector<TransferStep>& steps, const std::string& what) {
  auto volume = boundVolume();
  auto evaluation = build(volume, steps);
  auto values = evaluation->evaluateVolume();
  const Grid& grid = volume->grid();
  std::mt19937 random(5);
  int bounded = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Index3 lower, upper;
    for (int axis = 0; axis < 3; ++axis) {
      lower[axis] = std::uniform_int_distribution<int64_t>(0, grid.dims[axis] - 1)(random);
      upper[axis] = std::uniform_int_distribution<int64_t>(lower[axis] + 1, grid.dims[axis])(random);
    }
    Box box{lower, upper};
    ValueBound bound;
    if (!evaluation->bound(box, bound)) continue;
    ++bounded;
    for (int64_t z = lower.z; z < upper.z; ++z)
      for (int64_t y = lower.y; y < upper.y; ++y)
        for (int64_t x = lower.x; x < upper.x; ++x) {
          float value = (*values)[size_t(grid.index(x, y, z))];
          if (!(value >= bound.low && value <= bound.high)) {
            ADD_FAILURE() << what << ": value " << value << " at " << x << "," << y << "," << z << " outside ["
                          << bound.low << ", " << bound.high << "]";
            return bounded;
          }
        }
  }
  return bounded;
}

TEST(Bound, HoldsForEveryOperation) {
  for (const std::string& op : test::allOperationNames()) {
    int bounded = expectBoundsHold({sampleStep(op)}, op);
    // Equalize and depth_normalize depend on their whole input, so they do not bound; every other
    // step can.
    if (op == "equalize" || op == "depth_normalize") EXPECT_EQ(bounded, 0);
    else EXPECT_GT(bounded, 0) << op;
  }
}

TEST(Bound, HoldsForRandomChains) {
  std::mt19937 random(23);
  std::vector<std::string> names = test::allOperationNames();
  int bounded = 0, withoutEqualize = 0;
  for (int chain = 0; chain < 16; ++chain) {
    std::vector<TransferStep> steps;
    std::string what;
    int length = std::uniform_int_distribution<int>(1, 4)(random);
    for (int index = 0; index < length; ++index) {
      const std::string& op = names[size_t(std::uniform_int_distribution<int>(0, int(names.size()) - 1)(random))];
      steps.push_back(sampleStep(op, index % 2));
      what += (index ? " -> " : "") + op;
    }
    const int chainBounded = expectBoundsHold(steps, what);
    bounded += chainBounded;
    // A chain without a step that needs its whole input bounds some of its 40 boxes.
    bool whole = std::any_of(steps.begin(), steps.end(),
                             [](const TransferStep& step) { return step.op == "equalize" || step.op == "depth_normalize"; });
    if (!whole) {
      ++withoutEqualize;
      EXPECT_GT(chainBounded, 0) << what << " bounded no box";
    }
  }
  // Otherwise the test would pass while checking nothing.
  EXPECT_GT(withoutEqualize, 4);
  EXPECT_GT(bounded, 40);
}

TEST(Bound, AConstantRegionStaysThatConstantThroughSmoothingOrderAndSharpening) {
  auto evaluation = build(boundVolume(), {sampleStep("median"), sampleStep("gaussian"), sampleStep("laplacian_sharpen"),
                                          sampleStep("unsharp"), sampleStep("diffusion")});
  ValueBound bound;
  // Far enough from x = 24 that no step's reach (1 + 4 + 1 + 1 + 2 voxels), rounded out to the
  // source's 8^3 range cells, gets to the noise.
  ASSERT_TRUE(evaluation->bound(Box{{0, 0, 0}, {2, 27, 19}}, bound));
  EXPECT_NEAR(bound.low, 0.25, 1e-5);
  EXPECT_NEAR(bound.high, 0.25, 1e-5);
  // A gradient magnitude of a constant is 0.
  auto gradient = build(boundVolume(), {sampleStep("gradient_magnitude")});
  ASSERT_TRUE(gradient->bound(Box{{0, 0, 0}, {8, 27, 19}}, bound));
  EXPECT_NEAR(bound.high, 0.0, 1e-6);
}

}  // namespace
}  // namespace fathom
