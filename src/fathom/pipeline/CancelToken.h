#pragma once
// Cooperative cancellation: a request remembers the generation it was made in; when its owner
// (a Session) moves to a newer generation, the request stops at the next brick boundary with
// CancelledError. Work already finished (cached bricks) is kept for whoever needs it next.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "fathom/core/Error.h"

namespace fathom {

class CancelToken {
 public:
  CancelToken() = default;  // never cancelled
  CancelToken(std::shared_ptr<const std::atomic<uint64_t>> generation, uint64_t expected)
      : generation_(std::move(generation)), expected_(expected) {}

  bool cancelled() const { return generation_ && generation_->load(std::memory_order_relaxed) != expected_; }
  void check() const {
    if (cancelled()) throw CancelledError("the evaluation was superseded by a newer request");
  }

 private:
  std::shared_ptr<const std::atomic<uint64_t>> generation_;
  uint64_t expected_ = 0;
};

}  // namespace fathom
