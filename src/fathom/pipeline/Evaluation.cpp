#include "fathom/pipeline/Evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/core/Parallel.h"
#include "fathom/ops/OperationRegistry.h"
#include "fathom/pipeline/CostModel.h"
#include "fathom/pipeline/LazyField.h"

namespace fathom {

namespace {

constexpr const char* kSuperseded = "the evaluation was superseded by a newer request";

uint64_t hashBytes(uint64_t hash, std::string_view bytes) {
  // FNV-1a, then a final avalanche so nearby inputs land far apart.
  hash ^= 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  hash ^= hash >> 33;
  hash *= 0xff51afd7ed558ccdull;
  hash ^= hash >> 33;
  return hash;
}

std::string canonicalValue(const ParamValue& value) {
  char text[64];
  if (const auto* number = std::get_if<double>(&value)) {
    std::snprintf(text, sizeof text, "%a", *number);  // exact: 1.5 and 1.5000000001 differ
    return text;
  }
  if (const auto* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  if (const auto* name = std::get_if<std::string>(&value)) return "'" + *name + "'";
  std::string points = "[";
  for (const auto& point : std::get<ControlPoints>(value)) {
    std::snprintf(text, sizeof text, "[%a,%a]", point[0], point[1]);
    points += text;
  }
  return points + "]";
}

int64_t nanosecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
}

// Copies the voxels of `what` from a block over `fromBox` to a block over `toBox` (both contain `what`).
void copyBox(const float* from, const Box& fromBox, float* to, const Box& toBox, const Box& what) {
  const int64_t rowLength = what.size().x;
  if (rowLength <= 0) return;
  for (int64_t z = what.lower.z; z < what.upper.z; ++z)
    for (int64_t y = what.lower.y; y < what.upper.y; ++y)
      std::memcpy(to + toBox.offset({what.lower.x, y, z}), from + fromBox.offset({what.lower.x, y, z}),
                  size_t(rowLength) * sizeof(float));
}

Box boundingBox(const Box& a, const Box& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {{std::min(a.lower.x, b.lower.x), std::min(a.lower.y, b.lower.y), std::min(a.lower.z, b.lower.z)},
          {std::max(a.upper.x, b.upper.x), std::max(a.upper.y, b.upper.y), std::max(a.upper.z, b.upper.z)}};
}

// What must be computed to go from `valid` to `target` (valid inside target): the difference when
// it is a box (both agree on two axes and share one end on the third), else all of `target`.
Box missingPart(const Box& valid, const Box& target) {
  if (valid.empty()) return target;
  for (int axis = 0; axis < 3; ++axis) {
    bool othersEqual = true;
    for (int other = 0; other < 3; ++other)
      if (other != axis)
        othersEqual = othersEqual && valid.lower[other] == target.lower[other] && valid.upper[other] == target.upper[other];
    if (!othersEqual) continue;
    Box part = target;
    if (valid.lower[axis] == target.lower[axis]) {
      part.lower[axis] = valid.upper[axis];
      return part;
    }
    if (valid.upper[axis] == target.upper[axis]) {
      part.upper[axis] = valid.lower[axis];
      return part;
    }
  }
  return target;
}

// The bricks of a grid (edge `brickSize`) that `region` touches, each clipped to `region`.
std::vector<std::pair<Index3, Box>> bricksOf(const Box& region, const Box& bounds, int brickSize) {
  std::vector<std::pair<Index3, Box>> bricks;
  if (region.empty()) return bricks;
  const int64_t size = brickSize;
  Index3 first{region.lower.x / size, region.lower.y / size, region.lower.z / size};
  Index3 last{(region.upper.x - 1) / size, (region.upper.y - 1) / size, (region.upper.z - 1) / size};
  for (int64_t z = first.z; z <= last.z; ++z)
    for (int64_t y = first.y; y <= last.y; ++y)
      for (int64_t x = first.x; x <= last.x; ++x) {
        Box brick = Box{{x * size, y * size, z * size}, {(x + 1) * size, (y + 1) * size, (z + 1) * size}};
        bricks.push_back({{x, y, z}, brick.intersected(bounds).intersected(region)});
      }
  return bricks;
}

}  // namespace

uint64_t sourceKey(int channel) { return hashBytes(0x5eed, "source channel " + std::to_string(channel)); }

uint64_t chainKey(uint64_t upstream, const Operation& op) {
  std::string text = op.info().name + "(";
  for (const auto& [name, value] : op.params().values()) text += name + "=" + canonicalValue(value) + ";";
  text += ")";
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "%016llx|", (unsigned long long)upstream);
  return hashBytes(upstream, std::string(prefix) + text);
}

std::shared_ptr<const Evaluation> Evaluation::build(std::shared_ptr<Engine> engine, const EvaluationRequest& request) {
  std::shared_ptr<Evaluation> evaluation(new Evaluation());
  evaluation->engine_ = std::move(engine);
  evaluation->channel_ = request.channel;
  evaluation->mode_ = request.mode;
  evaluation->token_ = request.token;
  evaluation->plan(request);
  return evaluation;
}

void Evaluation::plan(const EvaluationRequest& request) {
  source_ = engine_->sourceInfo(channel_);
  planChain(request.steps);
  buildStages(materializedRanges(request));
  // The chain steps now live in plan_/stages_; the request (and its TransferStep pointers) may go.
  for (auto& step : chain_) step.document = nullptr;
}

void Evaluation::planChain(const std::vector<TransferStep>& steps) {
  uint64_t key = sourceKey(channel_);
  for (size_t index = 0; index < steps.size(); ++index) {
    const TransferStep& step = steps[index];
    StepPlan entry{int(index), step.op, step.enabled, 0, step.enabled ? "" : "disabled"};
    if (step.enabled) {
      OperationPtr op = createStep(step, index);
      key = chainKey(key, *op);
      chain_.push_back({int(index), &step, key, op});
      entry.key = key;
    }
    plan_.push_back(entry);
  }
  key_ = key;
}

OperationPtr Evaluation::createStep(const TransferStep& step, size_t index) const {
  std::string path = "/steps/" + std::to_string(index);
  validateStep(step, path);
  try {
    return createOperation(step.op, step.params, source_, path + " (" + step.op + ")");
  } catch (const ParameterError& error) {
    // Checks across parameters happen in the operation's constructor, which does not know the path.
    if (std::string_view(error.what()).rfind(path, 0) == 0) throw;
    throw ParameterError(path + " (" + step.op + "): " + error.what());
  }
}

std::vector<Evaluation::PositionRange> Evaluation::materializedRanges(const EvaluationRequest& request) const {
  if (chain_.empty()) return {};
  if (mode_ == EvaluationMode::Reconstruct) return {{0, chain_.size() - 1}};
  if (mode_ != EvaluationMode::Hybrid) return {};
  if (!request.groups.empty()) return documentRanges(request.groups);
  return costModelRange(request.expectedFraction);
}

std::vector<Evaluation::PositionRange> Evaluation::documentRanges(const std::vector<std::vector<int>>& groups) const {
  std::vector<PositionRange> ranges;
  for (const auto& group : groups) {
    if (group.empty()) continue;
    size_t first = chain_.size(), last = 0;
    for (size_t position = 0; position < chain_.size(); ++position)
      if (chain_[position].step >= group.front() && chain_[position].step <= group.back()) {
        first = std::min(first, position);
        last = position;
      }
    if (first < chain_.size()) ranges.push_back({first, last});
  }
  return ranges;
}

std::vector<Evaluation::PositionRange> Evaluation::costModelRange(double expectedFraction) const {
  std::vector<CostStep> costs;
  for (const auto& step : chain_) costs.push_back({step.op->radius(), step.op->isPointwise()});
  size_t prefix = CostModel{}.materializedPrefix(costs, grid().dims, engine_->brickSize(), expectedFraction);
  if (prefix == 0) return {};
  return {{0, prefix - 1}};
}

void Evaluation::buildStages(const std::vector<PositionRange>& groups) {
  Stage source;
  source.owner = engine_->volumePointer();
  source.dense = engine_->volume().channel(channel_).data();
  stages_.push_back(source);
  std::vector<PointwiseStep> pending;
  size_t nextGroup = 0;
  for (size_t position = 0; position < chain_.size(); ++position) {
    token_.check(kSuperseded);
    if (nextGroup < groups.size() && groups[nextGroup].first == position) {
      const PositionRange group = groups[nextGroup++];
      materializeGroup(group, pending);
      position = group.second;
      continue;
    }
    addStep(chain_[position], pending);
  }
  finalMaps_ = std::move(pending);
}

void Evaluation::materializeGroup(PositionRange group, std::vector<PointwiseStep>& pending) {
  const auto [first, last] = group;
  auto values = engine_->findMaterialized(chain_[last].key);
  if (!values) {
    if (stages_.size() == 1 && pending.empty()) {
      values = reconstruct(first, last, stages_[0].dense);
    } else {
      auto input = std::make_shared<const std::vector<float>>(evaluateWholeSoFar(pending));
      values = reconstruct(first, last, input->data());
    }
    engine_->storeMaterialized(chain_[last].key, values);
  }
  for (size_t inGroup = first; inGroup <= last; ++inGroup) plan_[size_t(chain_[inGroup].step)].evaluation = "materialized";
  materialized_ = values;
  Stage dense;
  dense.owner = values;
  dense.dense = values->data();
  stages_.assign(1, dense);
  // Only the result of the last group stays reachable as a whole volume.
  pending.clear();
}

void Evaluation::addStep(ChainStep& step, std::vector<PointwiseStep>& pending) {
  StepPlan& entry = plan_[size_t(step.step)];
  if (step.op->needsWholeInput()) {
    // Its whole input is computed once through the stages so far (filling their caches), the
    // operation is prepared from it and kept by the engine under this step's key.
    step.op = preparedOperation(step, [&](Operation& fresh) {
      std::vector<float> whole = evaluateWholeSoFar(pending);
      fresh.prepare(ConstBlock{grid().bounds(), whole.data()});
    });
  }
  if (step.op->isPointwise()) {
    pending.push_back({step.op, engine_->counters(step.key)});
    entry.evaluation = "folded";
    return;
  }
  Stage stage;
  stage.op = step.op;
  stage.radius = step.op->radius();
  stage.key = step.key;
  stage.counters = engine_->counters(step.key);
  stage.inputMaps = std::move(pending);
  pending.clear();
  stages_.push_back(std::move(stage));
  entry.evaluation = "cached";
}

OperationPtr Evaluation::preparedOperation(const ChainStep& step, const std::function<void(Operation&)>& prepare) const {
  return engine_->prepared(step.key, [&]() -> OperationPtr {
    auto counters = engine_->counters(step.key);
    auto start = std::chrono::steady_clock::now();
    std::unique_ptr<Operation> fresh = createOperation(step.document->op, step.document->params, source_,
                                                       "/steps/" + std::to_string(step.step));
    prepare(*fresh);
    counters->addTime(uint64_t(nanosecondsSince(start)));
    return OperationPtr(std::move(fresh));
  });
}

std::vector<float> Evaluation::evaluateWholeSoFar(const std::vector<PointwiseStep>& pending) const {
  const Box bounds = grid().bounds();
  checkAllocation(uint64_t(bounds.voxelCount()) * sizeof(float), "a whole intermediate volume");
  std::vector<float> whole;
  assignLarge(whole, size_t(bounds.voxelCount()));
  // The plan is still being built: evaluate with the stages so far and `pending` as the tail.
  auto* self = const_cast<Evaluation*>(this);
  std::vector<PointwiseStep> saved = std::move(self->finalMaps_);
  self->finalMaps_ = pending;
  try {
    evaluate(bounds, whole, bounds);
  } catch (...) {
    self->finalMaps_ = std::move(saved);
    throw;
  }
  self->finalMaps_ = std::move(saved);
  return whole;
}

std::shared_ptr<const std::vector<float>> Evaluation::reconstruct(size_t first, size_t last, const float* input) const {
  std::shared_ptr<const std::vector<float>> result;
  runIsolated([&] { result = reconstructIsolated(first, last, input); });
  return result;
}

std::shared_ptr<const std::vector<float>> Evaluation::reconstructIsolated(size_t first, size_t last,
                                                                          const float* input) const {
  const Box bounds = grid().bounds();
  const int64_t count = bounds.voxelCount();
  std::shared_ptr<std::vector<float>> owned;
  const float* current = input;
  for (size_t position = first; position <= last; ++position) {
    token_.check(kSuperseded);
    const ChainStep& step = chain_[position];
    auto counters = engine_->counters(step.key);
    OperationPtr op = step.op;
    if (op->needsWholeInput())
      op = preparedOperation(step, [&](Operation& fresh) { fresh.prepare(ConstBlock{bounds, current}); });
    auto start = std::chrono::steady_clock::now();
    if (op->isPointwise()) {
      if (!owned) {
        checkAllocation(uint64_t(count) * sizeof(float), "a reconstructed volume");
        owned = engine_->volumeBuffers().take(size_t(count), current);
      }
      float* values = owned->data();
      parallelFor(0, count, 1 << 16, [&](int64_t begin, int64_t end) {
        for (int64_t index = begin; index < end; ++index) values[index] = op->mapValue(values[index]);
      });
    } else {
      checkAllocation(uint64_t(count) * sizeof(float), "a reconstructed volume");
      auto next = engine_->volumeBuffers().take(size_t(count));  // compute() writes every voxel
      op->compute(ConstBlock{bounds, current}, Block{bounds, next->data()});
      owned = std::move(next);
    }
    current = owned->data();
    counters->addTime(uint64_t(nanosecondsSince(start)));
    counters->bricksComputed.fetch_add(1, std::memory_order_relaxed);
    counters->voxelsComputed.fetch_add(uint64_t(count), std::memory_order_relaxed);
  }
  return owned;
}

void Evaluation::applyMaps(const std::vector<PointwiseStep>& maps, std::span<float> values) const {
  if (maps.empty() || values.empty()) return;
  auto start = std::chrono::steady_clock::now();
  auto mapRange = [&](int64_t begin, int64_t end) {
    for (int64_t index = begin; index < end; ++index) {
      float value = values[size_t(index)];
      for (const auto& map : maps) value = map.op->mapValue(value);
      values[size_t(index)] = value;
    }
  };
  if (values.size() > (1u << 16))
    parallelFor(0, int64_t(values.size()), 1 << 15, mapRange);
  else
    mapRange(0, int64_t(values.size()));
  // Time is shared evenly: the maps run interleaved, voxel by voxel.
  uint64_t elapsed = uint64_t(nanosecondsSince(start)) / maps.size();
  for (const auto& map : maps) {
    map.counters->voxelsComputed.fetch_add(values.size(), std::memory_order_relaxed);
    map.counters->addTime(elapsed);
  }
}

void Evaluation::fetch(size_t stageIndex, const Box& region, float* out, const std::vector<Box>& hints) const {
  const Stage& stage = stages_[stageIndex];
  const Box bounds = grid().bounds();
  if (stage.dense) {
    copyBox(stage.dense, bounds, out, region, region);
    return;
  }
  auto bricks = bricksOf(region, bounds, engine_->brickSize());
  auto one = [&](const std::pair<Index3, Box>& brick) {
    const Box brickBox = Box{{brick.first.x * engine_->brickSize(), brick.first.y * engine_->brickSize(),
                              brick.first.z * engine_->brickSize()},
                             {(brick.first.x + 1) * engine_->brickSize(), (brick.first.y + 1) * engine_->brickSize(),
                              (brick.first.z + 1) * engine_->brickSize()}}
                             .intersected(bounds);
    const Box& need = brick.second;
    std::shared_ptr<BrickEntry> entry = engine_->cache().acquire({stage.key, brick.first}, brickBox, stage.counters);
    if (entry->complete.load(std::memory_order_acquire)) {
      stage.counters->cacheHits.fetch_add(1, std::memory_order_relaxed);
      copyBox(entry->values, entry->box, out, region, need);
      return;
    }
    {
      std::shared_lock lock(entry->mutex);
      if (entry->valid.contains(need)) {
        stage.counters->cacheHits.fetch_add(1, std::memory_order_relaxed);
        copyBox(entry->values, entry->box, out, region, need);
        return;
      }
    }
    std::unique_lock lock(entry->mutex);
    if (!entry->valid.contains(need)) {
      token_.check(kSuperseded);
      stage.counters->cacheMisses.fetch_add(1, std::memory_order_relaxed);
      // Compute what this request needs, what the entry already had (so `valid` stays one box),
      // and what the rest of the request (the hint) will need of this brick.
      Box target = boundingBox(boundingBox(need, entry->valid), hints[stageIndex].intersected(brickBox));
      // When the entry grows along one axis only (slabs streaming through), compute just the new
      // part; otherwise recompute the whole target (the values are the same, only time is lost).
      Box missing = missingPart(entry->valid, target);
      // Isolated (core/Parallel.h): this thread holds the entry's lock while it waits inside the
      // computation, and the entry must never be marked valid after a cut-short computation.
      runIsolated([&] {
        if (missing == entry->box) {
          computeStage(stageIndex, missing, entry->values, hints);
        } else {
          auto computed = std::make_unique_for_overwrite<float[]>(size_t(missing.voxelCount()));
          computeStage(stageIndex, missing, computed.get(), hints);
          copyBox(computed.get(), missing, entry->values, entry->box, missing);
        }
      });
      entry->valid = target;
      if (target == entry->box) entry->complete.store(true, std::memory_order_release);
    } else {
      stage.counters->cacheHits.fetch_add(1, std::memory_order_relaxed);
    }
    copyBox(entry->values, entry->box, out, region, need);
  };
  if (bricks.size() == 1) {
    one(bricks.front());
  } else {
    parallelFor(0, int64_t(bricks.size()), 1, [&](int64_t begin, int64_t end) {
      for (int64_t index = begin; index < end; ++index) one(bricks[size_t(index)]);
    });
  }
}

void Evaluation::computeStage(size_t stageIndex, const Box& target, float* out, const std::vector<Box>& hints) const {
  const Stage& stage = stages_[stageIndex];
  const Box input = target.grown(stage.radius).intersected(grid().bounds());
  // Uninitialized: fetch writes every value.
  auto buffer = std::make_unique_for_overwrite<float[]>(size_t(input.voxelCount()));
  fetch(stageIndex - 1, input, buffer.get(), hints);
  applyMaps(stage.inputMaps, std::span<float>(buffer.get(), size_t(input.voxelCount())));
  auto start = std::chrono::steady_clock::now();
  stage.op->compute(ConstBlock{input, buffer.get()}, Block{target, out});
  stage.counters->addTime(uint64_t(nanosecondsSince(start)));
  stage.counters->bricksComputed.fetch_add(1, std::memory_order_relaxed);
  stage.counters->voxelsComputed.fetch_add(uint64_t(target.voxelCount()), std::memory_order_relaxed);
}

void Evaluation::evaluate(const Box& region, std::span<float> out, const Box& hint) const {
  const Box bounds = grid().bounds();
  if (!bounds.contains(region))
    throw ParameterError("evaluation region is outside the volume");
  if (out.size() != size_t(region.voxelCount()))
    throw ParameterError("evaluation buffer holds " + std::to_string(out.size()) + " values, the region " +
                         std::to_string(region.voxelCount()));
  if (region.empty()) return;
  token_.check(kSuperseded);
  // The whole request runs as its own task tree, so a caller's cancelled task group cannot cut it
  // short silently (core/Parallel.h): it completes or throws.
  runIsolated([&] { evaluateIsolated(region, out, hint); });
}

void Evaluation::evaluateIsolated(const Box& region, std::span<float> out, const Box& hint) const {
  const Box bounds = grid().bounds();
  const size_t last = stages_.size() - 1;
  if (last == 0) {
    fetch(0, region, out.data(), {});
  } else {
    // hints[s]: what the whole request needs of stage s's output.
    std::vector<Box> hints(stages_.size());
    hints[last] = boundingBox(hint.intersected(bounds), region);
    for (size_t stage = last; stage >= 1; --stage)
      hints[stage - 1] = hints[stage].grown(stages_[stage].radius).intersected(bounds);
    auto pieces = bricksOf(region, bounds, engine_->brickSize());
    if (pieces.size() == 1) {
      computeStage(last, region, out.data(), hints);
    } else {
      parallelFor(0, int64_t(pieces.size()), 1, [&](int64_t begin, int64_t end) {
        std::vector<float> piece;
        for (int64_t index = begin; index < end; ++index) {
          const Box& box = pieces[size_t(index)].second;
          piece.resize(size_t(box.voxelCount()));
          computeStage(last, box, piece.data(), hints);
          copyBox(piece.data(), box, out.data(), region, box);
        }
      });
    }
  }
  applyMaps(finalMaps_, out);
}

void Evaluation::releaseBelow(int64_t z) const {
  const int64_t size = engine_->brickSize();
  const Index3 dims = grid().dims;
  // Output rows >= z need stage s's rows >= z - (radii of the stages after s).
  int64_t halo = 0;
  for (size_t stage = stages_.size() - 1; stage >= 1; --stage) {
    if (stage + 1 < stages_.size()) {
      const int64_t limit = z - halo;
      for (int64_t layer = 0; (layer + 1) * size <= limit; ++layer)
        for (int64_t y = 0; y * size < dims.y; ++y)
          for (int64_t x = 0; x * size < dims.x; ++x) engine_->cache().erase({stages_[stage].key, {x, y, layer}});
    }
    halo += stages_[stage].radius.z;
  }
}

std::shared_ptr<const std::vector<float>> Evaluation::evaluateVolume() const {
  if (fullyMaterialized() && finalMaps_.empty() && materialized_) return materialized_;
  const Box bounds = grid().bounds();
  checkAllocation(uint64_t(bounds.voxelCount()) * sizeof(float), "the evaluated volume");
  auto values = makeLargeVector(size_t(bounds.voxelCount()));
  evaluate(bounds, *values, bounds);
  return values;
}

std::shared_ptr<Field> Evaluation::field() const {
  if (fullyMaterialized() && finalMaps_.empty())
    return std::make_shared<DenseField>(grid(), evaluateVolume(), engine_->brickSize());
  return std::make_shared<LazyField>(shared_from_this());
}

bool Evaluation::bound(const Box& region, ValueBound& result) const {
  Index3 reach{0, 0, 0};
  for (const ChainStep& step : chain_) reach = reach + step.op->radius();
  if (!engine_->sourceBound(channel_, region.grown(reach), result)) return false;
  for (const ChainStep& step : chain_) {
    result = step.op->outputBound(result);
    if (!result.bounded()) return false;
  }
  // Float arithmetic may overshoot an exact bound by a few units in the last place.
  const double margin = 1e-5 * std::max({std::fabs(result.low), std::fabs(result.high), result.high - result.low}) + 1e-30;
  result.low -= margin;
  result.high += margin;
  return true;
}

}  // namespace fathom
