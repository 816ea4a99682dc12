#pragma once
// One evaluable snapshot of a chain: the enabled steps of one channel with their parameters
// frozen, planned for one evaluation mode. Building it creates (and validates) the operations;
// asking it for a region computes exactly what that region needs, using and filling the engine's
// caches. All three modes give bit-identical values (docs/evaluation.md explains why).
//
// The plan is a list of stages. Stage 0 is dense (the source channel, or a group of steps
// reconstructed whole); every later stage is one neighborhood operation evaluated in bricks, with
// the pointwise steps before it folded into its input gathering (applied value by value as the
// input is copied, never into a separate volume). Pointwise steps after the last neighborhood step
// are applied to the output the same way.
//   reconstruct: all steps form one group, so stage 0 is the final result;
//   integrated:  no groups;
//   hybrid:      the document's groups, or a leading group chosen by the cost model (CostModel.h).
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "fathom/core/CancelToken.h"
#include "fathom/pipeline/Engine.h"
#include "fathom/pipeline/EvaluationMode.h"
#include "fathom/pipeline/Field.h"
#include "fathom/pipeline/Chain.h"

namespace fathom {

struct EvaluationRequest {
  int channel = 0;
  std::vector<TransferStep> steps;
  EvaluationMode mode = EvaluationMode::Integrated;
  std::vector<std::vector<int>> groups;  // hybrid: document step indices; empty = cost model
  double expectedFraction = 0.25;       // hybrid cost model: fraction of the output that will be read
  CancelToken token;                     // checked between bricks and between steps
};

// How one document step is evaluated in this snapshot (for stats and messages).
struct StepPlan {
  int step = 0;
  std::string op;
  bool enabled = true;
  uint64_t key = 0;        // chain key: the step, its parameters and everything upstream
  std::string evaluation;  // "cached", "folded", "materialized", "disabled"
};

class Evaluation : public std::enable_shared_from_this<Evaluation> {
 public:
  // Validates and builds the operations (ParameterError names "/steps/K (op)"), prepares the
  // operations that need their whole input, and materializes the groups (reconstruct, hybrid).
  static std::shared_ptr<const Evaluation> build(std::shared_ptr<Engine> engine, const EvaluationRequest& request);

  const Grid& grid() const { return engine_->grid(); }
  int channel() const { return channel_; }
  EvaluationMode mode() const { return mode_; }
  uint64_t key() const { return key_; }  // of the whole chain's output
  const std::vector<StepPlan>& steps() const { return plan_; }
  const std::shared_ptr<Engine>& engine() const { return engine_; }
  const CancelToken& token() const { return token_; }

  // The chain's output over `region` (inside the grid) into `out` (region.voxelCount() values, x
  // fastest). Thread-safe; computes only what `region` needs and what the caches miss. `hint`, a
  // box the caller will want soon (e.g. all bricks of one ensure()), lets upstream bricks be
  // computed as far as the hint needs in one go instead of piecemeal. Throws CancelledError when
  // the token is cancelled (between bricks; finished bricks stay cached).
  void evaluate(const Box& region, std::span<float> out) const { evaluate(region, out, region); }
  void evaluate(const Box& region, std::span<float> out, const Box& hint) const;
  // The whole output (shared when the plan is fully materialized).
  std::shared_ptr<const std::vector<float>> evaluateVolume() const;
  // What the renderer samples: a DenseField when fully materialized, otherwise a LazyField that
  // computes bricks on demand through evaluate().
  std::shared_ptr<Field> field() const;
  bool fullyMaterialized() const { return stages_.size() == 1; }
  // A conservative range of the chain's output over `region` without computing anything: the
  // source's brick ranges around it (grown by the chain's radii) carried through every step's
  // outputBound, widened for rounding. False when a step cannot bound its output or the source
  // holds non-finite values there.
  bool bound(const Box& region, ValueBound& result) const;
  // For streaming callers (fathom apply) that will never again ask for output below z = `z`:
  // drops the cached bricks that only such requests would need, so the caches hold a few layers
  // of bricks per step instead of the volume.
  void releaseBelow(int64_t z) const;

 private:
  struct PointwiseStep {
    OperationPtr op;
    std::shared_ptr<StepCounters> counters;
  };
  struct Stage {
    // Dense stage (index 0): values over the whole grid.
    std::shared_ptr<const void> owner;
    const float* dense = nullptr;
    // Brick-cached stage.
    OperationPtr op;
    Index3 radius;
    uint64_t key = 0;
    std::shared_ptr<StepCounters> counters;
    std::vector<PointwiseStep> inputMaps;  // folded pointwise steps applied to this stage's input
  };
  struct ChainStep {
    int step = 0;
    const TransferStep* document = nullptr;
    uint64_t key = 0;
    OperationPtr op;
  };

  using PositionRange = std::pair<size_t, size_t>;  // chain positions [first, last]

  Evaluation() = default;
  // Planning, in this order: the chain, the groups materialized whole, the stages.
  void plan(const EvaluationRequest& request);
  // Validates and creates the enabled steps' operations, each keyed by everything upstream.
  void planChain(const std::vector<TransferStep>& steps);
  OperationPtr createStep(const TransferStep& step, size_t index) const;
  // Which chain positions are materialized: all (reconstruct), the document's groups or the cost
  // model's leading group (hybrid), none (integrated).
  std::vector<PositionRange> materializedRanges(const EvaluationRequest& request) const;
  // The document's groups (step indices) as chain positions; disabled steps drop out.
  std::vector<PositionRange> documentRanges(const std::vector<std::vector<int>>& groups) const;
  std::vector<PositionRange> costModelRange(double expectedFraction) const;
  // Stage 0 is the source, or the last group's result; every step after it folds into the next
  // stage's input (pointwise) or becomes a brick-cached stage.
  void buildStages(const std::vector<PositionRange>& groups);
  // The group's whole result (computed, or found in the engine) becomes the dense stage 0.
  void materializeGroup(PositionRange group, std::vector<PointwiseStep>& pending);
  // A step outside the groups; prepared first when it needs its whole input.
  void addStep(ChainStep& step, std::vector<PointwiseStep>& pending);
  std::vector<float> evaluateWholeSoFar(const std::vector<PointwiseStep>& pending) const;
  std::shared_ptr<const std::vector<float>> reconstruct(size_t first, size_t last, const float* input) const;
  std::shared_ptr<const std::vector<float>> reconstructIsolated(size_t first, size_t last, const float* input) const;
  void evaluateIsolated(const Box& region, std::span<float> out, const Box& hint) const;
  OperationPtr preparedOperation(const ChainStep& step, const std::function<void(Operation&)>& prepare) const;

  void fetch(size_t stage, const Box& region, float* out, const std::vector<Box>& hints) const;
  void computeStage(size_t stage, const Box& target, float* out, const std::vector<Box>& hints) const;
  void applyMaps(const std::vector<PointwiseStep>& maps, std::span<float> values) const;

  std::shared_ptr<Engine> engine_;
  int channel_ = 0;
  EvaluationMode mode_ = EvaluationMode::Integrated;
  CancelToken token_;
  SourceInfo source_;
  uint64_t key_ = 0;
  std::vector<ChainStep> chain_;
  std::vector<StepPlan> plan_;
  std::vector<Stage> stages_;
  std::shared_ptr<const std::vector<float>> materialized_;  // stage 0 when it is a group's result
  std::vector<PointwiseStep> finalMaps_;
};

// The key of a source channel, the root of every chain key.
uint64_t sourceKey(int channel);
// The chain key of `op` (validated parameters, defaults filled) after `upstream`.
uint64_t chainKey(uint64_t upstream, const Operation& op);

}  // namespace fathom
