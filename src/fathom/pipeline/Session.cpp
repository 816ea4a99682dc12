#include "fathom/pipeline/Session.h"

#include <nlohmann/json.hpp>

#include "fathom/core/Error.h"
#include "fathom/ops/OperationRegistry.h"
#include "fathom/pipeline/CoarserLevel.h"
#include "fathom/volume/Downsample.h"

namespace fathom {

namespace {
// Each step of the level is materialized whole (a few milliseconds), so the level needs room for
// one chain's results and the next edit's, not for every parameter value tried: a tight budget
// evicts the old ones as soon as an edit replaces them, and their memory (BufferPool) serves the
// following edit without fresh pages, which cost more than the kernels here. Never more than an
// eighth of the session's budget (materialized results may take half of a budget).
size_t previewSteps(const Chain& chain) { return std::min<size_t>(chain.steps.size(), 4); }
uint64_t previewBudget(uint64_t sessionBudget, const Volume& level, size_t steps) {
  const uint64_t share = (sessionBudget ? sessionBudget : defaultMemoryBudget()) / 8;
  return std::min(share, 2 * (steps + 1) * level.memoryBytes());
}
}  // namespace

Session::Session(std::shared_ptr<const Volume> volume, Chain chain, SessionOptions options)
    : engine_(std::make_shared<Engine>(std::move(volume),
                                       EngineOptions{options.memoryBudget, options.brickSize, options.recycledVolumes})),
      chain_(std::move(chain)),
      options_(options) {
  if (options_.previewVoxels > 0)
    while (engine_->volume().voxelCount() > options_.previewVoxels * int64_t(previewFactor_) * previewFactor_ * previewFactor_)
      previewFactor_ *= 2;
  for (const auto& settings : chain_.channels)
    if (settings.channel < 0 || settings.channel >= engine_->volume().channelCount())
      throw ParameterError("/channels: channel " + std::to_string(settings.channel) + " does not exist (the volume has " +
                           std::to_string(engine_->volume().channelCount()) + ")");
}

Chain Session::chain() const {
  std::lock_guard lock(mutex_);
  return chain_;
}

EvaluationMode Session::mode() const {
  std::lock_guard lock(mutex_);
  return options_.mode;
}

void Session::supersede() {
  requests_.cancel();
  evaluations_.clear();
  fields_.clear();
}

std::vector<TransferStep>& Session::editableSteps(int channel) {
  return channel < 0 ? chain_.steps : chain_.mutableStepsFor(channel);
}

void Session::setChain(Chain chain) {
  for (size_t index = 0; index < chain.steps.size(); ++index) validateStep(chain.steps[index], "/steps/" + std::to_string(index));
  for (const ChannelChain& own : chain.channels)
    for (size_t index = 0; index < own.steps.size(); ++index)
      validateStep(own.steps[index], "/channels/" + std::to_string(own.channel) + "/steps/" + std::to_string(index));
  replaceChain(std::move(chain));
}

void Session::replaceChain(Chain chain) {
  std::lock_guard lock(mutex_);
  chain_ = std::move(chain);
  supersede();
}

void Session::setSteps(std::vector<TransferStep> steps, int channel) {
  for (size_t index = 0; index < steps.size(); ++index) validateStep(steps[index], "/steps/" + std::to_string(index));
  std::lock_guard lock(mutex_);
  editableSteps(channel) = std::move(steps);
  // Document groups refer to step indices; a new step list makes them meaningless.
  if (channel < 0) chain_.groups.clear();
  supersede();
}

void Session::setStepParameter(size_t step, const std::string& name, ParamValue value, int channel) {
  std::lock_guard lock(mutex_);
  auto& steps = editableSteps(channel);
  if (step >= steps.size())
    throw ParameterError("/steps/" + std::to_string(step) + ": no such step (the chain has " +
                         std::to_string(steps.size()) + ")");
  TransferStep edited = steps[step];
  edited.params[name] = std::move(value);
  validateStep(edited, "/steps/" + std::to_string(step));
  if (edited == steps[step]) return;  // nothing changed: keep the current evaluation
  steps[step] = std::move(edited);
  supersede();
}

void Session::setStepEnabled(size_t step, bool enabled, int channel) {
  std::lock_guard lock(mutex_);
  auto& steps = editableSteps(channel);
  if (step >= steps.size())
    throw ParameterError::at("/steps/" + std::to_string(step), "no such step (the chain has " + std::to_string(steps.size()) + ")");
  if (steps[step].enabled == enabled) return;
  steps[step].enabled = enabled;
  supersede();
}

void Session::setMode(EvaluationMode mode) {
  std::lock_guard lock(mutex_);
  if (options_.mode == mode) return;
  options_.mode = mode;
  supersede();
}

void Session::setMemoryBudget(uint64_t bytes) {
  engine_->setMemoryBudget(bytes);
  std::lock_guard lock(previewMutex_);
  if (preview_) preview_->setMemoryBudget(previewBudget(bytes, preview_->volume(), previewSteps(preview_->chain())));
}

void Session::cancel() {
  {
    std::lock_guard lock(mutex_);
    supersede();
  }
  std::lock_guard lock(previewMutex_);
  if (preview_) preview_->cancel();
}

std::shared_ptr<const Evaluation> Session::evaluation(int channel) {
  if (channel < 0 || channel >= engine_->volume().channelCount())
    throw ParameterError("channel " + std::to_string(channel) + " does not exist (the volume has " +
                         std::to_string(engine_->volume().channelCount()) + ")");
  EvaluationRequest request;
  {
    std::lock_guard lock(mutex_);
    if (auto found = evaluations_.find(channel); found != evaluations_.end()) return found->second;
    request.channel = channel;
    request.steps = chain_.stepsFor(channel);
    request.mode = options_.mode;
    if (!chain_.hasOwnSteps(channel)) request.groups = chain_.groups;
    request.expectedFraction = options_.expectedFraction;
    request.token = requests_.token();
  }
  // Built without the lock: materializing groups may take long, and an edit meanwhile cancels it.
  auto built = Evaluation::build(engine_, request);
  std::lock_guard lock(mutex_);
  if (request.token.cancelled()) throw CancelledError("the transfer function changed while it was being planned");
  auto& slot = evaluations_[channel];
  if (!slot) slot = built;
  return slot;
}

std::shared_ptr<Field> Session::field(int channel) {
  auto current = evaluation(channel);
  {
    std::lock_guard lock(mutex_);
    if (auto found = fields_.find(channel); found != fields_.end()) return found->second;
  }
  auto made = current->field();
  std::lock_guard lock(mutex_);
  if (evaluations_.count(channel) == 0 || evaluations_[channel] != current) return made;  // superseded meanwhile
  auto& slot = fields_[channel];
  if (!slot) slot = made;
  return slot;
}

std::shared_ptr<Session> Session::previewSession() {
  std::lock_guard previewLock(previewMutex_);
  if (preview_) return preview_;
  Chain chain;
  SessionOptions options;
  {
    std::lock_guard lock(mutex_);
    chain = chain_;
    options = options_;
  }
  auto coarse = std::make_shared<const Volume>(downsample(volume(), previewFactor_));
  const size_t steps = previewSteps(chain);
  options.memoryBudget = previewBudget(options.memoryBudget, *coarse, steps);
  options.previewVoxels = 0;
  // The first chain and the first edit's results (an edit of step k recomputes steps k.. whole)
  // find their memory faulted in already, made now with the level; later edits take the memory
  // of the results they evicted.
  options.recycledVolumes = 2 * steps + 2;
  auto preview = std::make_shared<Session>(coarse, atCoarserLevel(chain, previewFactor_), options);
  preview->engine()->volumeBuffers().reserve(size_t(coarse->voxelCount()), 2 * steps);
  // Window and threshold map the source's value range; averaging narrows it, so the level keeps
  // the full volume's, and the preview's colors match the image that follows it.
  for (int channel = 0; channel < volume().channelCount(); ++channel) {
    const SourceInfo full = engine_->sourceInfo(channel);
    preview->engine()->setSourceRange(channel, full.min, full.max);
  }
  preview_ = preview;
  return preview_;
}

std::shared_ptr<Field> Session::previewField(int channel) {
  if (previewFactor_ == 1) return field(channel);
  std::shared_ptr<Session> preview = previewSession();
  Chain wanted;
  {
    std::lock_guard lock(mutex_);
    wanted = atCoarserLevel(chain_, previewFactor_);
  }
  // Every step materialized whole, whatever this session's mode: on a level this small a whole
  // step costs a few milliseconds, less than computing it brick by brick, and an edit recomputes
  // only the steps from the edited one on.
  wanted.groups.clear();
  for (int step = 0; step < int(wanted.steps.size()); ++step) wanted.groups.push_back({step});
  // Not validated again: the scaled copy of a valid chain stays in its ranges (CoarserLevel.h).
  if (preview->chain() != wanted) preview->replaceChain(std::move(wanted));
  preview->setMode(EvaluationMode::Hybrid);
  return preview->field(channel);
}

void Session::evaluate(const Box& region, std::span<float> out, int channel) { evaluation(channel)->evaluate(region, out); }

SessionStats Session::stats(int channel) const {
  SessionStats stats;
  std::shared_ptr<const Evaluation> current;
  std::vector<TransferStep> steps;
  {
    std::lock_guard lock(mutex_);
    stats.mode = std::string(toString(options_.mode));
    if (auto found = evaluations_.find(channel); found != evaluations_.end()) current = found->second;
    steps = chain_.stepsFor(channel);
  }
  stats.channel = channel;
  stats.memoryBudget = engine_->memoryBudget();
  stats.bytesHeld = engine_->cache().bytesHeld() + engine_->materializedBytes();
  stats.cachedBricks = engine_->cache().entryCount();
  stats.evictions = engine_->cache().evictions();
  std::vector<StepPlan> plan;
  if (current) {
    plan = current->steps();
  } else {
    // Not evaluated yet: the keys alone, so counters of earlier evaluations still show.
    SourceInfo source = engine_->sourceInfo(channel);
    uint64_t key = sourceKey(channel);
    for (size_t index = 0; index < steps.size(); ++index) {
      StepPlan entry{int(index), steps[index].op, steps[index].enabled, 0, steps[index].enabled ? "pending" : "disabled"};
      if (steps[index].enabled) {
        auto op = createOperation(steps[index].op, steps[index].params, source, "/steps/" + std::to_string(index));
        key = chainKey(key, *op);
        entry.key = key;
      }
      plan.push_back(entry);
    }
  }
  for (const auto& entry : plan) {
    StepStats step;
    step.step = entry.step;
    step.op = entry.op;
    step.enabled = entry.enabled;
    step.evaluation = entry.evaluation;
    if (auto counters = entry.enabled ? engine_->findCounters(entry.key) : nullptr) {
      step.bricksComputed = counters->bricksComputed.load();
      step.voxelsComputed = counters->voxelsComputed.load();
      step.cacheHits = counters->cacheHits.load();
      step.cacheMisses = counters->cacheMisses.load();
      step.bytesHeld = counters->bytesHeld.load();
      step.seconds = double(counters->nanoseconds.load()) * 1e-9;
    }
    stats.steps.push_back(step);
  }
  return stats;
}

nlohmann::json toJson(const SessionStats& stats) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& step : stats.steps)
    steps.push_back({{"step", step.step},
                     {"op", step.op},
                     {"enabled", step.enabled},
                     {"evaluation", step.evaluation},
                     {"bricks_computed", step.bricksComputed},
                     {"voxels_computed", step.voxelsComputed},
                     {"cache_hits", step.cacheHits},
                     {"cache_misses", step.cacheMisses},
                     {"bytes_held", step.bytesHeld},
                     {"seconds", step.seconds}});
  return {{"mode", stats.mode},
          {"channel", stats.channel},
          {"memory_budget", stats.memoryBudget},
          {"bytes_held", stats.bytesHeld},
          {"cached_bricks", stats.cachedBricks},
          {"evictions", stats.evictions},
          {"steps", steps}};
}

}  // namespace fathom
