#include "fathom/pipeline/Engine.h"


#include <algorithm>
#include <cmath>
#include <limits>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"
#include "fathom/pipeline/EvaluationMode.h"

namespace fathom {

Engine::Engine(std::shared_ptr<const Volume> volume, EngineOptions options)
    : volume_(std::move(volume)),
      brickSize_(options.brickSize),
      buffers_(std::make_shared<BufferPool>(options.recycledVolumes)),
      cache_(options.memoryBudget ? options.memoryBudget : defaultMemoryBudget()) {
  if (!volume_ || volume_->channelCount() == 0) throw ParameterError("the engine needs a volume with at least one channel");
  if (brickSize_ < 4 || (brickSize_ & (brickSize_ - 1)) != 0)
    throw ParameterError("brick size " + std::to_string(brickSize_) + " must be a power of two >= 4");
}

void Engine::setMemoryBudget(uint64_t bytes) { cache_.setBudget(bytes ? bytes : defaultMemoryBudget()); }

bool Engine::sourceBound(int channel, const Box& box, ValueBound& bound) {
  std::shared_ptr<SourceCells> cells;
  {
    std::lock_guard lock(mutex_);
    auto& entry = sourceCells_[channel];
    if (!entry) entry = std::make_shared<SourceCells>();
    cells = entry;
  }
  const Grid& grid = volume_->grid();
  // Ranges per 8^3 cell (not per cache brick): bounds are only as tight as these cells are small.
  constexpr int64_t size = 8;
  auto computeCells = [&] {
    const Index3 dims = grid.dims;
    cells->counts = {(dims.x + size - 1) / size, (dims.y + size - 1) / size, (dims.z + size - 1) / size};
    const int64_t count = cells->counts.product();
    cells->minimum.assign(size_t(count), 0.f);
    cells->maximum.assign(size_t(count), 0.f);
    auto values = volume_->channel(channel);
    parallelFor(0, count, 1, [&](int64_t begin, int64_t end) {
      for (int64_t cell = begin; cell < end; ++cell) {
        Index3 b{cell % cells->counts.x, (cell / cells->counts.x) % cells->counts.y,
                 cell / (cells->counts.x * cells->counts.y)};
        Index3 lower{b.x * size, b.y * size, b.z * size};
        Box area = Box{lower, lower + Index3{size, size, size}}.intersected(grid.bounds());
        float low = std::numeric_limits<float>::infinity(), high = -low;
        bool finite = true;
        for (int64_t z = area.lower.z; z < area.upper.z; ++z)
          for (int64_t y = area.lower.y; y < area.upper.y; ++y) {
            const float* row = values.data() + grid.index(area.lower.x, y, z);
            for (int64_t x = 0; x < area.upper.x - area.lower.x; ++x) {
              finite = finite && std::isfinite(row[x]);
              low = std::min(low, row[x]);
              high = std::max(high, row[x]);
            }
          }
        cells->minimum[size_t(cell)] = finite ? low : std::numeric_limits<float>::quiet_NaN();
        cells->maximum[size_t(cell)] = finite ? high : std::numeric_limits<float>::quiet_NaN();
      }
    });
  };
  // Isolated, as prepared() is: a thread waiting for this loop must not take up a task that needs
  // these cells (it would wait on this once_flag), and a cancelled caller must not cut it short.
  std::call_once(cells->once, [&] { runIsolated(computeCells); });
  Box area = box.intersected(grid.bounds());
  if (area.empty()) return false;
  bound = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int64_t bz = area.lower.z / size; bz <= (area.upper.z - 1) / size; ++bz)
    for (int64_t by = area.lower.y / size; by <= (area.upper.y - 1) / size; ++by)
      for (int64_t bx = area.lower.x / size; bx <= (area.upper.x - 1) / size; ++bx) {
        size_t cell = size_t((bz * cells->counts.y + by) * cells->counts.x + bx);
        if (std::isnan(cells->minimum[cell])) return false;
        bound.low = std::min(bound.low, double(cells->minimum[cell]));
        bound.high = std::max(bound.high, double(cells->maximum[cell]));
      }
  return true;
}

SourceInfo Engine::sourceInfo(int channel) {
  if (channel < 0 || channel >= volume_->channelCount())
    throw ParameterError("channel " + std::to_string(channel) + " does not exist (the volume has " +
                         std::to_string(volume_->channelCount()) + ")");
  {
    std::lock_guard lock(mutex_);
    if (auto found = sources_.find(channel); found != sources_.end()) return found->second;
  }
  auto values = volume_->channel(channel);
  // Per-chunk ranges, combined afterwards (parallelFor is the one tasking layer).
  const int64_t chunk = 1 << 18;
  const int64_t chunks = (int64_t(values.size()) + chunk - 1) / chunk;
  std::vector<std::pair<float, float>> ranges(size_t(chunks), {std::numeric_limits<float>::infinity(),
                                                                -std::numeric_limits<float>::infinity()});
  parallelFor(0, chunks, 1, [&](int64_t begin, int64_t end) {
    for (int64_t part = begin; part < end; ++part) {
      // In locals: kept in the pair, every minimum and maximum went through memory (the compiler
      // cannot tell the pair from the values), and this pass took 80 ms of CPU on 256^3.
      float low = std::numeric_limits<float>::infinity(), high = -low;
      for (int64_t index = part * chunk; index < std::min<int64_t>(int64_t(values.size()), (part + 1) * chunk); ++index) {
        const float value = values[size_t(index)];
        if (!std::isfinite(value)) continue;
        low = std::min(low, value);
        high = std::max(high, value);
      }
      ranges[size_t(part)] = {low, high};
    }
  });
  std::pair<float, float> range{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  for (const auto& local : ranges) range = {std::min(range.first, local.first), std::max(range.second, local.second)};
  SourceInfo info;
  info.grid = volume_->grid();
  if (range.first <= range.second) {
    info.min = range.first;
    info.max = range.second;
  }
  std::lock_guard lock(mutex_);
  sources_[channel] = info;
  return info;
}

void Engine::setSourceRange(int channel, double min, double max) {
  SourceInfo info;
  info.grid = volume_->grid();
  info.min = min;
  info.max = max;
  std::lock_guard lock(mutex_);
  sources_[channel] = info;
}

std::shared_ptr<StepCounters> Engine::counters(uint64_t key) {
  std::lock_guard lock(mutex_);
  auto& slot = counters_[key];
  if (!slot) slot = std::make_shared<StepCounters>();
  return slot;
}

std::shared_ptr<StepCounters> Engine::findCounters(uint64_t key) const {
  std::lock_guard lock(mutex_);
  auto found = counters_.find(key);
  return found == counters_.end() ? nullptr : found->second;
}

std::shared_ptr<const std::vector<float>> Engine::findMaterialized(uint64_t key) {
  std::lock_guard lock(mutex_);
  auto found = materialized_.find(key);
  if (found == materialized_.end()) return nullptr;
  found->second.lastUse = ++clock_;
  return found->second.values;
}

void Engine::storeMaterialized(uint64_t key, std::shared_ptr<const std::vector<float>> values) {
  std::vector<std::shared_ptr<const std::vector<float>>> dropped;  // freed outside the lock
  std::lock_guard lock(mutex_);
  auto bytesOf = [](const Materialized& entry) { return entry.values->size() * sizeof(float); };
  uint64_t limit = cache_.budget() / 2;
  uint64_t total = values->size() * sizeof(float);
  for (const auto& [otherKey, entry] : materialized_)
    if (otherKey != key) total += bytesOf(entry);
  while (total > limit) {
    auto oldest = materialized_.end();
    for (auto candidate = materialized_.begin(); candidate != materialized_.end(); ++candidate)
      if (candidate->first != key && candidate->second.values.use_count() == 1 &&
          (oldest == materialized_.end() || candidate->second.lastUse < oldest->second.lastUse))
        oldest = candidate;
    if (oldest == materialized_.end()) break;
    total -= bytesOf(oldest->second);
    if (auto counters = counters_.find(oldest->first); counters != counters_.end())
      counters->second->bytesHeld.fetch_sub(int64_t(bytesOf(oldest->second)));
    dropped.push_back(std::move(oldest->second.values));
    materialized_.erase(oldest);
  }
  auto& slot = materialized_[key];
  if (!slot.values) {
    auto& counter = counters_[key];
    if (!counter) counter = std::make_shared<StepCounters>();
    counter->bytesHeld.fetch_add(int64_t(values->size() * sizeof(float)));
  }
  slot.values = std::move(values);
  slot.lastUse = ++clock_;
}

uint64_t Engine::materializedBytes() const {
  std::lock_guard lock(mutex_);
  uint64_t total = 0;
  for (const auto& [key, entry] : materialized_) total += entry.values->size() * sizeof(float);
  return total;
}

OperationPtr Engine::prepared(uint64_t key, const std::function<OperationPtr()>& make) {
  std::shared_ptr<Prepared> slot;
  {
    std::lock_guard lock(mutex_);
    auto& found = prepared_[key];
    if (!found) found = std::make_shared<Prepared>();
    slot = found;
  }
  // Isolated (core/Parallel.h): while `make` waits for its own parallel work this thread must not
  // pick up a task that waits for this same once_flag, and `make` must not be cut short.
  std::call_once(slot->once, [&] { runIsolated([&] { slot->op = make(); }); });
  return slot->op;
}

}  // namespace fathom
