#pragma once
// An exploration session: one volume, one chain of steps, the caches, and the evaluation mode.
// Front ends (the command, the renderer, later the browser UI) edit parameters and ask for fields
// or regions; the session keeps whatever unchanged upstream steps computed.
//
//   Session session(volume, readTransferFunction("tf.json").chain(), {.mode = EvaluationMode::Integrated});
//   auto field = session.field(0);          // LazyField (integrated/hybrid) or DenseField
//   field->ensure(box);                     // compute what the renderer needs
//   session.setStepParameter(2, "strength", 0.8);   // steps 0..1 stay cached
//   field = session.field(0);               // the new chain; the old field's work is cancelled
//
// Thread safety: every method may be called from any thread. Edits supersede earlier requests:
// an evaluation of an older chain stops at its next brick with CancelledError, keeping the bricks
// it finished (an unchanged prefix of the chain shares them with the new request).
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json_fwd.hpp>

#include <span>

#include "fathom/pipeline/Evaluation.h"
#include "fathom/pipeline/StepCounters.h"
#include "fathom/pipeline/Chain.h"

namespace fathom {

struct SessionOptions {
  EvaluationMode mode = EvaluationMode::Integrated;
  uint64_t memoryBudget = 0;       // bytes for all caches; 0 = defaultMemoryBudget()
  int brickSize = 32;
  double expectedFraction = 0.25;  // hybrid cost model: fraction of the output the consumer reads
  // previewField's level: the volume downsampled by the smallest power of two that leaves at most
  // this many voxels (128^3 by default: a 256^3 volume previews at 2, 512^3 at 4); 0 = no preview
  // level (previewField gives field()).
  int64_t previewVoxels = int64_t(1) << 21;
  size_t recycledVolumes = 0;  // EngineOptions::recycledVolumes (the preview level keeps a few)
};

class Session {
 public:
  Session(std::shared_ptr<const Volume> volume, Chain chain = {}, SessionOptions options = {});

  const Volume& volume() const { return engine_->volume(); }
  Chain chain() const;
  EvaluationMode mode() const;
  const std::shared_ptr<Engine>& engine() const { return engine_; }

  // Edits. Each is validated first (ParameterError with the JSON path, nothing changed on error)
  // and supersedes earlier requests. `channel` -1 edits the chain's steps; a channel index edits
  // that channel's own step list when it has one (the chain's otherwise).
  void setChain(Chain chain);
  void setSteps(std::vector<TransferStep> steps, int channel = -1);
  void setStepParameter(size_t step, const std::string& name, ParamValue value, int channel = -1);
  void setStepEnabled(size_t step, bool enabled, int channel = -1);
  void setMode(EvaluationMode mode);
  void setMemoryBudget(uint64_t bytes);
  // Supersedes every request in flight without changing anything.
  void cancel();

  // The current chain of `channel`, planned for the current mode (built once per edit).
  std::shared_ptr<const Evaluation> evaluation(int channel = 0);
  // What the renderer samples (see Field.h / LazyField.h); the same object until the next edit.
  std::shared_ptr<Field> field(int channel = 0);
  // The first picture after an edit, as a multi-resolution viewer shows its coarsest level while a
  // slider moves: the same chain (voxel lengths scaled, see CoarserLevel.h) on the volume
  // downsampled by previewFactor(), each step materialized whole (an edit recomputes the steps
  // from the edited one on). Its grid has the same physical frame: a renderer of its own, told the
  // factor (VolumeRenderer's levelFactor), shows the same view. The level and its caches are made
  // on the first call (one downsampling pass), within an eighth of the memory budget, and follow
  // every edit; factor 1 gives field() itself.
  std::shared_ptr<Field> previewField(int channel = 0);
  int previewFactor() const { return previewFactor_; }

  // The chain's output over `region` into `out` (x fastest).
  void evaluate(const Box& region, std::span<float> out, int channel = 0);

  // Counters of the current chain of `channel`, per document step (see StepCounters.h).
  SessionStats stats(int channel = 0) const;

 private:
  void supersede();  // with mutex_ held
  void replaceChain(Chain chain);  // setChain without validating: for chains made from a valid one
  std::shared_ptr<Session> previewSession();
  std::vector<TransferStep>& editableSteps(int channel);

  std::shared_ptr<Engine> engine_;
  mutable std::mutex mutex_;  // guards everything below; never held while computing
  Chain chain_;
  SessionOptions options_;
  CancelSource requests_;  // cancelled by every edit: the snapshots' tokens come from it
  std::map<int, std::shared_ptr<const Evaluation>> evaluations_;
  std::map<int, std::shared_ptr<Field>> fields_;
  int previewFactor_ = 1;
  std::mutex previewMutex_;  // guards preview_ (its creation is a downsampling pass); taken before mutex_, never while it is held
  std::shared_ptr<Session> preview_;
};

nlohmann::json toJson(const SessionStats& stats);

}  // namespace fathom
