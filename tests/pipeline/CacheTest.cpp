// Caches, sessions, concurrency and cancellation, checked through the counters and the values.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <random>
#include <set>
#include <thread>

#include "EngineTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"
#include "fathom/pipeline/LazyField.h"
#include "fathom/pipeline/Session.h"

namespace fathom {
namespace {

using test::bitDifferences;
using test::cut;
using test::sampleStep;

std::shared_ptr<const Volume> noise(Index3 dims, uint32_t seed = 3) {
  return std::make_shared<const Volume>(test::makeNoiseVolume(dims, seed));
}

Chain threeSteps() {
  Chain tf;
  tf.steps = {sampleStep("median"), sampleStep("gaussian"), sampleStep("laplacian_sharpen")};
  return tf;
}

std::vector<float> reconstructed(const std::shared_ptr<const Volume>& volume, const std::vector<TransferStep>& steps) {
  Session session(volume, Chain{steps}, {.mode = EvaluationMode::Reconstruct});
  return *session.evaluation()->evaluateVolume();
}

std::vector<float> evaluateAll(Session& session) {
  std::vector<float> values(size_t(session.volume().voxelCount()));
  session.evaluate(session.volume().grid().bounds(), values);
  return values;
}

TEST(Cache, EditingAStepKeepsTheStepsBeforeItCached) {
  auto volume = noise({40, 36, 30});
  Session session(volume, threeSteps(), {.mode = EvaluationMode::Integrated, .brickSize = 16});
  evaluateAll(session);
  SessionStats first = session.stats();
  ASSERT_EQ(first.steps.size(), 3u);
  EXPECT_GT(first.steps[0].cacheMisses, 0u);
  EXPECT_GT(first.steps[1].cacheMisses, 0u);
  EXPECT_EQ(first.steps[0].evaluation, "cached");

  // Edit the last step: steps 0 and 1 answer from the cache, only step 2 computes again.
  session.setStepParameter(2, "strength", 0.9);
  auto edited = evaluateAll(session);
  SessionStats second = session.stats();
  EXPECT_EQ(second.steps[0].cacheMisses, first.steps[0].cacheMisses);
  EXPECT_EQ(second.steps[0].bricksComputed, first.steps[0].bricksComputed);
  EXPECT_EQ(second.steps[1].cacheMisses, first.steps[1].cacheMisses);
  EXPECT_EQ(second.steps[1].bricksComputed, first.steps[1].bricksComputed);
  EXPECT_GT(second.steps[1].cacheHits, first.steps[1].cacheHits);
  EXPECT_GT(second.steps[2].bricksComputed, 0u);  // a new key: its own counters
  auto editedSteps = threeSteps().steps;
  editedSteps[2].params["strength"] = 0.9;
  EXPECT_EQ(bitDifferences(reconstructed(volume, editedSteps), edited, "after editing step 2"), 0);

  // Edit the middle step: step 0 stays cached, step 1 computes under its new key.
  session.setStepParameter(1, "sigma", 2.0);
  evaluateAll(session);
  SessionStats third = session.stats();
  EXPECT_EQ(third.steps[0].cacheMisses, first.steps[0].cacheMisses);
  EXPECT_GT(third.steps[1].cacheMisses, 0u);
  EXPECT_GT(third.steps[0].cacheHits, second.steps[0].cacheHits);

  // Back to the earlier sigma: its bricks are still there, nothing of steps 0-1 is computed.
  session.setStepParameter(1, "sigma", 1.0);
  auto back = evaluateAll(session);
  SessionStats fourth = session.stats();
  EXPECT_EQ(fourth.steps[1].cacheMisses, first.steps[1].cacheMisses);
  EXPECT_EQ(fourth.steps[1].bricksComputed, first.steps[1].bricksComputed);
  EXPECT_EQ(fourth.steps[0].bricksComputed, first.steps[0].bricksComputed);
  EXPECT_EQ(bitDifferences(reconstructed(volume, editedSteps), back, "back to sigma 1"), 0);
}

TEST(Cache, RegionsComputeOnlyWhatTheyNeed) {
  auto volume = noise({64, 64, 64});
  Session session(volume, threeSteps(), {.mode = EvaluationMode::Integrated, .brickSize = 16});
  // One 16^3 brick in the middle: the last step computes exactly it, earlier steps its halo.
  Box box{{16, 16, 16}, {32, 32, 32}};
  std::vector<float> values(size_t(box.voxelCount()));
  session.evaluate(box, values);
  auto stats = session.stats();
  EXPECT_EQ(stats.steps[2].voxelsComputed, uint64_t(box.voxelCount()));
  EXPECT_EQ(stats.steps[1].voxelsComputed, uint64_t(18 * 18 * 18));  // grown by the Laplacian's radius 1
  EXPECT_LT(stats.steps[0].voxelsComputed, uint64_t(volume->voxelCount()) / 4);
  EXPECT_EQ(bitDifferences(cut(reconstructed(volume, threeSteps().steps), volume->grid(), box), values, "region"), 0);
}

TEST(Cache, ACallerThatWillReadTheNeighborsGetsWholeUpstreamBricks) {
  // The ray caster's ensure(region, likely = the volume): the last step still computes exactly the
  // region, but every upstream brick it needs is computed whole, not just its halo.
  auto volume = noise({64, 64, 64});
  Session session(volume, threeSteps(), {.mode = EvaluationMode::Integrated, .brickSize = 16});
  auto field = session.field();
  const Box box{{16, 16, 16}, {32, 32, 32}};
  field->ensure(box, volume->grid().bounds());
  auto stats = session.stats();
  EXPECT_EQ(stats.steps[2].voxelsComputed, uint64_t(box.voxelCount()));
  // The Laplacian's halo [15, 33)^3 lies in bricks 0..2 along each axis: 27 whole 16^3 bricks.
  EXPECT_EQ(stats.steps[1].voxelsComputed, uint64_t(27 * 16 * 16 * 16));
  EXPECT_EQ(stats.steps[1].bricksComputed, 27u);
  auto expected = reconstructed(volume, threeSteps().steps);
  EXPECT_EQ(bitDifferences(cut(expected, volume->grid(), box), cut(field->values(), volume->grid(), box), "box"), 0);
}

TEST(Cache, TinyBudgetEvictsAndStaysCorrect) {
  // Small: without a cache every brick recomputes its upstream bricks, 27-fold per step.
  auto volume = noise({21, 18, 17});
  auto expected = reconstructed(volume, threeSteps().steps);
  // A budget smaller than one brick: every entry is evicted right after use.
  Session session(volume, threeSteps(), {.mode = EvaluationMode::Integrated, .memoryBudget = 1, .brickSize = 8});
  EXPECT_EQ(bitDifferences(expected, evaluateAll(session), "budget of one byte"), 0);
  SessionStats stats = session.stats();
  EXPECT_GT(stats.evictions, 0u);
  // A budget of a few bricks: LRU keeps the recent ones; the values are still right.
  Session small(volume, threeSteps(), {.mode = EvaluationMode::Integrated, .memoryBudget = 40 << 10, .brickSize = 8});
  auto field = small.field();
  std::mt19937 random(9);
  for (int trial = 0; trial < 6; ++trial) field->ensure(test::randomBox(random, volume->dims()));
  field->ensure(volume->grid().bounds());
  EXPECT_EQ(bitDifferences(expected, std::vector<float>(field->values().begin(), field->values().end()), "small budget"), 0);
  EXPECT_GT(small.stats().evictions, 0u);
}

TEST(Cache, ConcurrentEnsureComputesEachBrickOnce) {
  auto volume = noise({48, 40, 36});
  Session session(volume, threeSteps(), {.mode = EvaluationMode::Integrated, .brickSize = 8});
  auto field = session.field();
  auto* lazy = dynamic_cast<LazyField*>(field.get());
  ASSERT_NE(lazy, nullptr);
  // Many tasks asking for overlapping boxes at once.
  std::vector<Box> boxes;
  std::mt19937 random(4);
  for (int index = 0; index < 64; ++index) boxes.push_back(test::randomBox(random, volume->dims()));
  std::set<std::tuple<int64_t, int64_t, int64_t>> touched;
  for (const auto& box : boxes)
    for (int64_t z = box.lower.z / 8; z <= (box.upper.z - 1) / 8; ++z)
      for (int64_t y = box.lower.y / 8; y <= (box.upper.y - 1) / 8; ++y)
        for (int64_t x = box.lower.x / 8; x <= (box.upper.x - 1) / 8; ++x) touched.insert({x, y, z});
  parallelFor(0, int64_t(boxes.size()), 1, [&](int64_t begin, int64_t end) {
    for (int64_t index = begin; index < end; ++index) field->ensure(boxes[size_t(index)]);
  });
  EXPECT_EQ(lazy->bricksComputed(), touched.size());
  // The last step is not cached separately: the field is its cache, so its compute count equals the bricks.
  EXPECT_EQ(session.stats().steps[2].bricksComputed, touched.size());
  for (const auto& [x, y, z] : touched) EXPECT_TRUE(field->isComputed({x, y, z}));
  auto expected = reconstructed(volume, threeSteps().steps);
  for (const auto& box : boxes)
    ASSERT_EQ(bitDifferences(cut(expected, volume->grid(), box), cut(field->values(), volume->grid(), box), "box"), 0);
  // Asking again computes nothing.
  field->ensure(boxes.front());
  EXPECT_EQ(lazy->bricksComputed(), touched.size());
}

TEST(Cache, ConcurrentRequestsWhileParametersChange) {
  // Threads evaluate regions while another edits the last step back and forth; every request
  // either completes with the values of the chain it was made for, or is cancelled.
  auto volume = noise({40, 40, 32});
  auto stepsA = threeSteps().steps;
  auto stepsB = stepsA;
  stepsB[2].params["strength"] = 1.5;
  auto expectedA = reconstructed(volume, stepsA);
  auto expectedB = reconstructed(volume, stepsB);
  Session session(volume, Chain{stepsA}, {.mode = EvaluationMode::Integrated, .brickSize = 8});
  const uint64_t keyA = session.evaluation()->key();
  std::atomic<int> completed{0}, cancelled{0}, wrong{0};
  parallelFor(0, 48, 1, [&](int64_t begin, int64_t end) {
    for (int64_t index = begin; index < end; ++index) {
      if (index % 6 == 0) {
        session.setStepParameter(2, "strength", index % 12 == 0 ? 1.5 : 0.5);
        continue;
      }
      std::mt19937 random{uint32_t(index)};
      Box box = test::randomBox(random, volume->dims());
      try {
        auto evaluation = session.evaluation();
        std::vector<float> values(size_t(box.voxelCount()));
        evaluation->evaluate(box, values);
        // Which chain the evaluation was for is known from its key.
        const auto& expected = evaluation->key() == keyA ? expectedA : expectedB;
        if (bitDifferences(cut(expected, volume->grid(), box), values, "concurrent") != 0) ++wrong;
        ++completed;
      } catch (const CancelledError&) {
        ++cancelled;
      }
    }
  });
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_GT(completed.load() + cancelled.load(), 0);
}

// The load a server puts on the library (make sanitize runs this under ASan and UBSan): several
// sessions over one shared volume, each with a budget of a few bricks so that every request
// evicts, edited, cancelled, evaluated and previewed from many tasks at once. Every evaluation
// that completes has the values of the chain it was made for.
TEST(Cache, ManySessionsEditEvaluateAndCancelAtOnceUnderATinyBudget) {
  auto volume = noise({40, 36, 30});
  auto stepsA = threeSteps().steps;
  auto stepsB = stepsA;
  stepsB[2].params["strength"] = 1.5;
  auto expectedA = reconstructed(volume, stepsA);
  auto expectedB = reconstructed(volume, stepsB);
  constexpr int kSessions = 4;
  std::vector<std::unique_ptr<Session>> sessions;
  for (int index = 0; index < kSessions; ++index)
    sessions.push_back(std::make_unique<Session>(
        volume, Chain{stepsA},
        SessionOptions{.mode = index % 2 ? EvaluationMode::Hybrid : EvaluationMode::Integrated,
                       .memoryBudget = 48 << 10, .brickSize = 8, .previewVoxels = 4096}));
  const uint64_t keyA = sessions[0]->evaluation()->key();
  std::atomic<int> completed{0}, cancelled{0}, wrong{0};
  parallelFor(0, 160, 1, [&](int64_t begin, int64_t end) {
    for (int64_t index = begin; index < end; ++index) {
      Session& session = *sessions[size_t(index % kSessions)];
      std::mt19937 random{uint32_t(index)};
      try {
        switch (index / kSessions % 5) {
          case 0: session.setStepParameter(2, "strength", index % 3 ? 1.5 : 0.5); break;
          case 1: session.cancel(); break;
          case 2: session.previewField()->ensure(session.previewField()->grid().bounds()); break;
          default: {
            Box box = test::randomBox(random, volume->dims());
            auto evaluation = session.evaluation();
            std::vector<float> values(size_t(box.voxelCount()));
            evaluation->evaluate(box, values);
            const auto& expected = evaluation->key() == keyA ? expectedA : expectedB;
            if (bitDifferences(cut(expected, volume->grid(), box), values, "many sessions") != 0) ++wrong;
            ++completed;
          }
        }
      } catch (const CancelledError&) {
        ++cancelled;
      }
    }
  });
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_GT(completed.load(), 0);
  uint64_t evictions = 0;
  for (const auto& session : sessions) evictions += session->stats().evictions;
  EXPECT_GT(evictions, 0u);
}

TEST(Cancellation, AnEditCancelsTheOldFieldButKeepsItsBricks) {
  auto volume = noise({48, 48, 48});
  Session session(volume, threeSteps(), {.mode = EvaluationMode::Integrated, .brickSize = 16});
  auto oldField = session.field();
  oldField->ensure({{0, 0, 0}, {16, 16, 16}});
  auto before = session.stats();
  session.setStepParameter(2, "strength", 0.7);
  // The old chain is superseded: asking it for more work fails, computed bricks stay readable.
  EXPECT_THROW(oldField->ensure({{32, 32, 32}, {48, 48, 48}}), CancelledError);
  EXPECT_TRUE(oldField->isComputed({0, 0, 0}));
  oldField->ensure({{0, 0, 0}, {16, 16, 16}});  // nothing to compute: no error
  // The new field reuses the upstream bricks the old one computed.
  auto newField = session.field();
  EXPECT_NE(newField, oldField);
  newField->ensure({{0, 0, 0}, {16, 16, 16}});
  auto after = session.stats();
  EXPECT_EQ(after.steps[0].cacheMisses, before.steps[0].cacheMisses);
  EXPECT_EQ(after.steps[1].cacheMisses, before.steps[1].cacheMisses);
}

TEST(Cancellation, StopsBetweenBricksAndTheNextRequestFinishes) {
  auto volume = noise({96, 96, 96});
  CancelSource requests;
  auto engine = std::make_shared<Engine>(volume, EngineOptions{256 << 20, 8});
  EvaluationRequest request;
  request.steps = threeSteps().steps;
  request.token = requests.token();
  auto evaluation = Evaluation::build(engine, request);
  auto firstStep = engine->counters(evaluation->steps()[0].key);
  // Another front-end thread (a UI) supersedes the request as soon as its first brick is done.
  std::thread canceller([&] {
    while (firstStep->bricksComputed.load() == 0) std::this_thread::yield();
    requests.cancel();
  });
  std::vector<float> values(size_t(volume->voxelCount()));
  EXPECT_THROW(evaluation->evaluate(volume->grid().bounds(), values), CancelledError);
  canceller.join();
  const uint64_t allBricks = 12 * 12 * 12;
  EXPECT_LT(firstStep->bricksComputed.load(), allBricks);
  // A new request on the same engine completes and reuses the finished bricks.
  uint64_t missesBefore = firstStep->cacheMisses.load();
  request.token = requests.token();
  auto next = Evaluation::build(engine, request);
  next->evaluate(volume->grid().bounds(), values);
  EXPECT_EQ(bitDifferences(reconstructed(volume, request.steps), values, "after cancellation"), 0);
  EXPECT_LT(firstStep->cacheMisses.load() - missesBefore, allBricks);  // finished bricks were reused
}

TEST(Session, StatsAreJson) {
  auto volume = noise({20, 20, 20});
  Chain tf = threeSteps();
  tf.groups = {{0, 1}};  // materialized; step 2 integrated
  Session session(volume, tf, {.mode = EvaluationMode::Hybrid});
  evaluateAll(session);
  auto json = toJson(session.stats());
  EXPECT_EQ(json["mode"], "hybrid");
  ASSERT_EQ(json["steps"].size(), 3u);
  EXPECT_EQ(json["steps"][0]["op"], "median");
  EXPECT_EQ(json["steps"][0]["evaluation"], "materialized");
  EXPECT_EQ(json["steps"][0]["voxels_computed"], 8000);
  EXPECT_EQ(json["steps"][2]["evaluation"], "cached");
  EXPECT_EQ(json["steps"][2]["voxels_computed"], 8000);
  EXPECT_GT(json["steps"][2]["seconds"].get<double>(), 0.0);
  EXPECT_GT(json["bytes_held"].get<uint64_t>(), 0u);
}

TEST(Session, RejectsBadEditsAndKeepsTheChain) {
  auto volume = noise({16, 16, 16});
  Session session(volume, threeSteps());
  EXPECT_THROW(session.setStepParameter(0, "size", 4.0), ParameterError);
  EXPECT_THROW(session.setStepParameter(0, "sizee", 3.0), ParameterError);
  EXPECT_THROW(session.setStepParameter(7, "size", 3.0), ParameterError);
  EXPECT_EQ(session.chain(), threeSteps());
  // A channel's own steps are checked too, with their path.
  Chain badChannel = threeSteps();
  badChannel.channels.push_back({1, {{"median", {{"size", 4.0}}}}});
  try {
    session.setChain(badChannel);
    ADD_FAILURE() << "accepted median size 4 in a channel's steps";
  } catch (const ParameterError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/channels/1/steps/0", 0), 0u) << error.what();
  }
  EXPECT_EQ(session.chain(), threeSteps());
  try {
    session.setStepParameter(1, "sigma", -2.0);
  } catch (const ParameterError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/steps/1/sigma", 0), 0u) << error.what();
  }
}

// The explorer's checkbox: a disabled step is skipped (the chain's output is the chain without
// it) and enabling it again brings back the first result, from the caches.
TEST(Session, DisablingAStepSkipsItAndEnablingRestoresIt) {
  auto volume = noise({20, 18, 16});
  Session session(volume, threeSteps(), {.mode = EvaluationMode::Integrated, .brickSize = 8});
  std::vector<float> all(size_t(volume->voxelCount())), without(all.size()), again(all.size());
  session.evaluate(volume->grid().bounds(), all);
  session.setStepEnabled(1, false);
  EXPECT_FALSE(session.chain().steps[1].enabled);
  session.evaluate(volume->grid().bounds(), without);
  std::vector<TransferStep> skipped = threeSteps().steps;
  skipped.erase(skipped.begin() + 1);
  EXPECT_EQ(bitDifferences(reconstructed(volume, skipped), without, "step 1 disabled"), 0);
  session.setStepEnabled(1, true);
  session.evaluate(volume->grid().bounds(), again);
  EXPECT_EQ(bitDifferences(all, again, "step 1 enabled again"), 0);
  EXPECT_THROW(session.setStepEnabled(3, false), ParameterError);
}

TEST(Session, ModesAgreeThroughTheSession) {
  auto volume = noise({30, 26, 22});
  auto expected = reconstructed(volume, threeSteps().steps);
  Session session(volume, threeSteps(), {.mode = EvaluationMode::Reconstruct});
  for (auto mode : {EvaluationMode::Integrated, EvaluationMode::Hybrid, EvaluationMode::Reconstruct}) {
    session.setMode(mode);
    auto field = session.field();
    field->ensure(volume->grid().bounds());
    EXPECT_EQ(bitDifferences(expected, std::vector<float>(field->values().begin(), field->values().end()),
                             std::string(toString(mode))), 0);
  }
  EXPECT_NE(dynamic_cast<DenseField*>(session.field().get()), nullptr);  // reconstruct: dense
}

TEST(Session, ChannelsUseTheirOwnSteps) {
  Grid grid;
  grid.dims = {12, 10, 8};
  auto volume = std::make_shared<Volume>(grid, 2, VoxelType::F32);
  std::mt19937 random(1);
  for (int channel = 0; channel < 2; ++channel)
    for (auto& value : volume->channel(channel)) value = float(random() % 1000) / 1000.0f;
  Chain tf = threeSteps();
  tf.channels.push_back({1, {sampleStep("mean")}});
  Session session(volume, tf);
  std::vector<float> zero(size_t(volume->voxelCount())), one(zero.size());
  session.evaluate(grid.bounds(), zero, 0);
  session.evaluate(grid.bounds(), one, 1);
  auto channel1 = std::make_shared<const Volume>(volume->extractChannel(1));
  auto channel0 = std::make_shared<const Volume>(volume->extractChannel(0));
  EXPECT_EQ(bitDifferences(reconstructed(channel0, threeSteps().steps), zero, "channel 0"), 0);
  EXPECT_EQ(bitDifferences(reconstructed(channel1, {sampleStep("mean")}), one, "channel 1"), 0);
  EXPECT_THROW(session.field(2), ParameterError);
}

TEST(MemorySize, ParsesUnits) {
  EXPECT_EQ(parseMemorySize("1024"), 1024u);
  EXPECT_EQ(parseMemorySize("512M"), 512ull << 20);
  EXPECT_EQ(parseMemorySize("2G"), 2ull << 30);
  EXPECT_EQ(parseMemorySize("1.5GiB"), 3ull << 29);
  EXPECT_EQ(parseMemorySize("64k"), 64ull << 10);
  EXPECT_THROW(parseMemorySize("lots"), ParameterError);
  EXPECT_THROW(parseMemorySize("-5M"), ParameterError);
  EXPECT_THROW(parseMemorySize("5X"), ParameterError);
}

}  // namespace
}  // namespace fathom
