#pragma once
// Cooperative cancellation, one way for all long work (an evaluation, a render). The work keeps a
// CancelToken and checks it at points where stopping leaves everything consistent (between bricks,
// between image tiles), then throws CancelledError; whoever owns the work keeps the CancelSource
// and cancels from any thread. A token remembers the source's generation: cancel() moves the source
// to the next one, so the tokens made before are cancelled and the ones made after are live (a
// Session supersedes its old requests that way). Work already finished (cached bricks, prepared
// tiles) is kept for whoever needs it next.
#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>

#include "fathom/core/Error.h"

namespace fathom {

class CancelToken {
 public:
  CancelToken() = default;  // never cancelled
  CancelToken(std::shared_ptr<const std::atomic<uint64_t>> generation, uint64_t expected)
      : generation_(std::move(generation)), expected_(expected) {}

  bool cancelled() const { return generation_ && generation_->load(std::memory_order_relaxed) != expected_; }
  // `what` says what was cancelled, for the message.
  void check(const char* what) const {
    if (cancelled()) throw CancelledError(what);
  }

 private:
  std::shared_ptr<const std::atomic<uint64_t>> generation_;
  uint64_t expected_ = 0;
};

class CancelSource {
 public:
  // Live until the next cancel().
  CancelToken token() const { return CancelToken(generation_, generation_->load()); }
  void cancel() { generation_->fetch_add(1); }

 private:
  std::shared_ptr<std::atomic<uint64_t>> generation_ = std::make_shared<std::atomic<uint64_t>>(0);
};

}  // namespace fathom
