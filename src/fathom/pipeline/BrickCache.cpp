#include "fathom/pipeline/BrickCache.h"

#include <algorithm>

namespace fathom {

BrickEntry::BrickEntry(Box box_, std::shared_ptr<StepCounters> counters, std::shared_ptr<std::atomic<int64_t>> cacheBytes,
                       std::shared_ptr<BrickMemory> memory)
    : box(box_), values(memory->acquire(size_t(box_.voxelCount()))), valid{box_.lower, box_.lower},
      counters_(std::move(counters)), cacheBytes_(std::move(cacheBytes)), memory_(std::move(memory)),
      bytes_(box_.voxelCount() * int64_t(sizeof(float)) + int64_t(sizeof(BrickEntry))) {
  if (counters_) counters_->bytesHeld.fetch_add(bytes_, std::memory_order_relaxed);
  cacheBytes_->fetch_add(bytes_, std::memory_order_relaxed);
}

BrickEntry::~BrickEntry() {
  memory_->release(values, size_t(box.voxelCount()));
  if (counters_) counters_->bytesHeld.fetch_sub(bytes_, std::memory_order_relaxed);
  cacheBytes_->fetch_sub(bytes_, std::memory_order_relaxed);
}

size_t BrickCache::KeyHash::operator()(const BrickKey& key) const {
  uint64_t hash = key.stage;
  for (int64_t part : {key.brick.x, key.brick.y, key.brick.z}) {
    hash ^= uint64_t(part) + 0x9e3779b97f4a7c15ull + (hash << 6) + (hash >> 2);
    hash *= 0xff51afd7ed558ccdull;
  }
  return size_t(hash ^ (hash >> 33));
}

BrickCache::BrickCache(uint64_t budgetBytes)
    : budget_(budgetBytes), bytes_(std::make_shared<std::atomic<int64_t>>(0)), shards_(shardCount) {}

BrickCache::~BrickCache() = default;

std::shared_ptr<BrickEntry> BrickCache::acquire(const BrickKey& key, const Box& box,
                                                const std::shared_ptr<StepCounters>& counters) {
  Shard& shard = shards_[(KeyHash{}(key) >> 7) % shardCount];
  std::shared_ptr<BrickEntry> entry;
  bool created = false;
  {
    std::lock_guard lock(shard.mutex);
    auto& slot = shard.entries[key];
    if (!slot) {
      slot = std::make_shared<BrickEntry>(box, counters, bytes_, memory_);
      created = true;
    }
    entry = slot;
  }
  entry->lastUse.store(clock_.fetch_add(1, std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  if (created && uint64_t(bytes_->load(std::memory_order_relaxed)) > budget_.load(std::memory_order_relaxed))
    evictIfNeeded();
  return entry;
}

void BrickCache::erase(const BrickKey& key) {
  Shard& shard = shards_[(KeyHash{}(key) >> 7) % shardCount];
  std::lock_guard lock(shard.mutex);
  shard.entries.erase(key);
}

void BrickCache::setBudget(uint64_t bytes) {
  budget_.store(bytes);
  evictIfNeeded();
}

uint64_t BrickCache::entryCount() const {
  uint64_t count = 0;
  for (auto& shard : const_cast<std::vector<Shard>&>(shards_)) {
    std::lock_guard lock(shard.mutex);
    count += shard.entries.size();
  }
  return count;
}

void BrickCache::clear() {
  for (auto& shard : shards_) {
    std::lock_guard lock(shard.mutex);
    shard.entries.clear();
  }
}

void BrickCache::evictIfNeeded() {
  // Whoever finds the cache over budget evicts for everyone; others go on (the budget is a target
  // that a burst of inserts may exceed briefly, never a reason to block a computing thread).
  std::unique_lock lock(evictionMutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const int64_t budget = int64_t(budget_.load());
  if (bytes_->load() <= budget) return;
  struct Candidate {
    uint64_t lastUse;
    int shard;
    BrickKey key;
    int64_t bytes;
  };
  std::vector<Candidate> candidates;
  for (int index = 0; index < shardCount; ++index) {
    std::lock_guard shardLock(shards_[size_t(index)].mutex);
    for (const auto& [key, entry] : shards_[size_t(index)].entries)
      candidates.push_back({entry->lastUse.load(std::memory_order_relaxed), index, key,
                            entry->box.voxelCount() * int64_t(sizeof(float)) + int64_t(sizeof(BrickEntry))});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.lastUse < b.lastUse; });
  // Evict down to 90% so that the next few inserts do not each trigger a scan.
  int64_t excess = bytes_->load() - budget * 9 / 10;
  for (const auto& candidate : candidates) {
    if (excess <= 0) break;
    Shard& shard = shards_[size_t(candidate.shard)];
    std::lock_guard shardLock(shard.mutex);
    auto found = shard.entries.find(candidate.key);
    // Skip entries used again since the scan: they are not the least recently used any more.
    if (found == shard.entries.end() || found->second->lastUse.load(std::memory_order_relaxed) != candidate.lastUse)
      continue;
    shard.entries.erase(found);
    excess -= candidate.bytes;
    evictions_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace fathom
