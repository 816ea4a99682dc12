#pragma once
// A whole chain's output as a new volume, for `fathom apply`, a server's export and Python alike.
// In integrated and hybrid evaluation the output is computed slab by slab of bricks, releasing
// what the next slab no longer needs, so the caches hold a few slabs, not one volume per step;
// without a budget of its own the session is sized for exactly that.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "fathom/pipeline/Chain.h"
#include "fathom/pipeline/EvaluationMode.h"
#include "fathom/pipeline/StepCounters.h"
#include "fathom/volume/Volume.h"

namespace fathom {

struct ApplyOptions {
  EvaluationMode mode = EvaluationMode::Integrated;
  std::optional<uint64_t> memoryBudget;  // bytes for the caches; absent: what streaming needs
  std::vector<int> channels;             // the channels to compute, in this order; empty: all
  // Called after each slab with the channel and the fraction of it done (for a progress bar).
  std::function<void(int channel, double fraction)> progress;
};

struct AppliedChain {
  Volume output;                   // float32, one channel per requested channel, the input's metadata
  std::vector<SessionStats> stats;  // per requested channel
};

// Throws ParameterError for a channel the volume does not have (path "channel"), and whatever the
// chain's steps throw.
AppliedChain applyChain(std::shared_ptr<const Volume> volume, const Chain& chain, const ApplyOptions& options = {});

}  // namespace fathom
