// All evaluation modes give the same values, bit for bit: for every operation, for random chains
// of 1-6 steps, for regions, lazily ensured fields and a real volume. Bricks of 8 voxels on a
// grid that is no multiple of 8 put seams and partial bricks everywhere.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "EngineTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/pipeline/LazyField.h"

namespace fathom {
namespace {

using test::bitDifferences;
using test::cut;
using test::sampleStep;

// Noise on a sphere: edges for the neighborhood steps, a spread histogram for the tables.
std::shared_ptr<const Volume> testVolume(Index3 dims = {37, 29, 23}, uint32_t seed = 7) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> noise(-0.15f, 0.15f);
  Vec3 center{dims.x * 0.45, dims.y * 0.55, dims.z * 0.5};
  double radius = std::min({dims.x, dims.y, dims.z}) * 0.35;
  return std::make_shared<const Volume>(test::makeVolume(dims, [&](int64_t x, int64_t y, int64_t z) {
    double distance = std::sqrt((x - center.x) * (x - center.x) + (y - center.y) * (y - center.y) +
                                (z - center.z) * (z - center.z));
    return (distance < radius ? 0.75 : 0.25) + noise(random);
  }));
}

std::shared_ptr<const Evaluation> build(const std::shared_ptr<const Volume>& volume, std::vector<TransferStep> steps,
                                        EvaluationMode mode, std::vector<std::vector<int>> groups = {},
                                        double fraction = 0.25, int brickSize = 8) {
  auto engine = std::make_shared<Engine>(volume, EngineOptions{64 << 20, brickSize});
  EvaluationRequest request;
  request.steps = std::move(steps);
  request.mode = mode;
  request.groups = std::move(groups);
  request.expectedFraction = fraction;
  return Evaluation::build(engine, request);
}

// Checks every mode and access path against reconstruction; returns the reconstructed values.
std::vector<float> expectAllModesEqual(const std::shared_ptr<const Volume>& volume, const std::vector<TransferStep>& steps,
                                       const std::string& what, uint32_t seed = 1) {
  auto reference = build(volume, steps, EvaluationMode::Reconstruct)->evaluateVolume();
  const Grid& grid = volume->grid();

  EXPECT_EQ(bitDifferences(*reference, *build(volume, steps, EvaluationMode::Integrated)->evaluateVolume(),
                           what + " integrated"), 0);
  // Hybrid with the cost model at both extremes, and with a group around each step.
  EXPECT_EQ(bitDifferences(*reference, *build(volume, steps, EvaluationMode::Hybrid, {}, 0.01)->evaluateVolume(),
                           what + " hybrid (auto, 1%)"), 0);
  EXPECT_EQ(bitDifferences(*reference, *build(volume, steps, EvaluationMode::Hybrid, {}, 1.0)->evaluateVolume(),
                           what + " hybrid (auto, 100%)"), 0);
  for (int step = 0; step < int(steps.size()); ++step)
    EXPECT_EQ(bitDifferences(*reference, *build(volume, steps, EvaluationMode::Hybrid, {{step}})->evaluateVolume(),
                             what + " hybrid group [" + std::to_string(step) + "]"), 0);

  // Regions on cold caches (exact-region requests at every step) and a lazily ensured field.
  std::mt19937 random(seed);
  auto regions = build(volume, steps, EvaluationMode::Integrated);
  for (int trial = 0; trial < 4; ++trial) {
    Box box = test::randomBox(random, grid.dims);
    std::vector<float> values(size_t(box.voxelCount()));
    regions->evaluate(box, values);
    EXPECT_EQ(bitDifferences(cut(*reference, grid, box), values, what + " region " + std::to_string(trial)), 0);
  }
  auto field = build(volume, steps, EvaluationMode::Integrated)->field();
  Box ensured = test::randomBox(random, grid.dims);
  field->ensure(ensured);
  EXPECT_EQ(bitDifferences(cut(*reference, grid, ensured), cut(field->values(), grid, ensured), what + " field"), 0);
  return *reference;
}

TEST(Equivalence, EveryOperationInEveryMode) {
  auto volume = testVolume();
  for (const auto& name : test::allOperationNames()) {
    SCOPED_TRACE(name);
    auto reconstructed = expectAllModesEqual(volume, {sampleStep(name)}, name);
    // The step must do something, or the comparison proves nothing.
    EXPECT_GT(test::countDifferences(volume->channel(0), reconstructed), 0) << name << " changed nothing";
  }
}

TEST(Equivalence, RandomChainsOfOneToSixSteps) {
  auto volume = testVolume({29, 31, 19}, 11);
  auto names = test::allOperationNames();
  std::mt19937 random(2026);
  for (int chain = 0; chain < 24; ++chain) {
    std::uniform_int_distribution<int> length(1, 6), pick(0, int(names.size()) - 1), variant(0, 2);
    std::vector<TransferStep> steps;
    std::string what = "chain";
    for (int index = 0, count = length(random); index < count; ++index) {
      steps.push_back(sampleStep(names[size_t(pick(random))], variant(random)));
      what += " " + formatStep(steps.back());
    }
    SCOPED_TRACE(what);
    expectAllModesEqual(volume, steps, what, uint32_t(chain));
    // And groups from a document: a random split into consecutive groups.
    std::vector<std::vector<int>> groups;
    for (int index = 0; index < int(steps.size()); ++index) {
      if (groups.empty() || random() % 2) groups.push_back({});
      groups.back().push_back(index);
    }
    if (groups.size() > 1) groups.erase(groups.begin() + 1);  // leave a stretch integrated
    auto reference = build(volume, steps, EvaluationMode::Reconstruct)->evaluateVolume();
    EXPECT_EQ(bitDifferences(*reference, *build(volume, steps, EvaluationMode::Hybrid, groups)->evaluateVolume(),
                             what + " hybrid document groups"), 0);
  }
}

TEST(Equivalence, BrickSeamsOfEverySize) {
  // The same chain with bricks of 4, 8, 16 and 32 voxels, against one whole-volume pass.
  auto volume = testVolume({41, 23, 17}, 5);
  std::vector<TransferStep> steps{sampleStep("median"), sampleStep("gaussian", 1), sampleStep("laplacian_sharpen"),
                                  sampleStep("window")};
  auto reference = build(volume, steps, EvaluationMode::Reconstruct)->evaluateVolume();
  for (int brickSize : {4, 8, 16, 32}) {
    auto integrated = build(volume, steps, EvaluationMode::Integrated, {}, 0.25, brickSize);
    EXPECT_EQ(bitDifferences(*reference, *integrated->evaluateVolume(), "bricks of " + std::to_string(brickSize)), 0);
    // Brick by brick through the field, in an order that leaves every upstream brick half done.
    auto field = build(volume, steps, EvaluationMode::Integrated, {}, 0.25, brickSize)->field();
    const Index3 dims = volume->dims();
    for (int64_t z = dims.z - 1; z >= 0; z -= brickSize)
      for (int64_t y = 0; y < dims.y; y += brickSize)
        for (int64_t x = dims.x - 1; x >= 0; x -= brickSize) field->ensure({{x, y, z}, {x + 1, y + 1, z + 1}});
    EXPECT_EQ(bitDifferences(*reference, std::vector<float>(field->values().begin(), field->values().end()),
                             "field bricks of " + std::to_string(brickSize)), 0);
  }
}

TEST(Equivalence, DisabledStepsAreSkipped) {
  auto volume = testVolume();
  std::vector<TransferStep> withDisabled{sampleStep("median"), sampleStep("gaussian"), sampleStep("window")};
  withDisabled[1].enabled = false;
  std::vector<TransferStep> without{sampleStep("median"), sampleStep("window")};
  auto a = build(volume, withDisabled, EvaluationMode::Integrated);
  auto b = build(volume, without, EvaluationMode::Reconstruct);
  EXPECT_EQ(a->key(), b->key());
  EXPECT_EQ(bitDifferences(*b->evaluateVolume(), *a->evaluateVolume(), "disabled step"), 0);
  EXPECT_EQ(a->steps()[1].evaluation, "disabled");
}

TEST(Equivalence, EmptyChainIsTheSource) {
  auto volume = testVolume();
  for (auto mode : {EvaluationMode::Reconstruct, EvaluationMode::Integrated, EvaluationMode::Hybrid}) {
    auto values = build(volume, {}, mode)->evaluateVolume();
    EXPECT_EQ(bitDifferences(volume->channel(0), *values, "empty chain"), 0);
  }
}

TEST(Equivalence, BadParametersNameTheStep) {
  auto volume = testVolume();
  try {
    build(volume, {sampleStep("median"), {"gaussian", {{"sigma", 1.0}, {"sigma_x", 2.0}}}}, EvaluationMode::Integrated);
    FAIL() << "accepted sigma together with sigma_x";
  } catch (const ParameterError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/steps/1", 0), 0u) << error.what();
  }
}

TEST(Equivalence, RealVolume) {
  FATHOM_REQUIRE_SHARED(path, "vtk-headmr/HeadMRVolume.mhd");
  auto volume = std::make_shared<const Volume>(readVolume(path));
  const std::vector<std::vector<TransferStep>> chains{
      {{"median", {{"size", 3.0}}}, {"gaussian", {{"sigma", 1.5}}}, {"laplacian_sharpen", {{"strength", 0.5}}}},
      {{"equalize", {}}, {"gradient_magnitude", {}}},
      {{"window", {{"low", 20.0}, {"high", 160.0}}}, {"diffusion", {{"conductance", 10.0}}}, {"dilate", {}},
       {"unsharp", {}}, {"threshold", {{"low", 0.2}, {"high", 0.8}}}, {"erode", {}}},
  };
  for (const auto& steps : chains) {
    std::string what = "headmr";
    for (const auto& step : steps) what += " " + formatStep(step);
    SCOPED_TRACE(what);
    auto reference = build(volume, steps, EvaluationMode::Reconstruct, {}, 0.25, 32)->evaluateVolume();
    EXPECT_EQ(bitDifferences(*reference, *build(volume, steps, EvaluationMode::Integrated, {}, 0.25, 32)->evaluateVolume(),
                             what + " integrated"), 0);
    EXPECT_EQ(bitDifferences(*reference, *build(volume, steps, EvaluationMode::Hybrid, {{0}}, 0.25, 32)->evaluateVolume(),
                             what + " hybrid"), 0);
  }
}

}  // namespace
}  // namespace fathom
