#pragma once
// One volume being explored: its transfer-function document, the session that evaluates the
// document's chain (its caches outlive every edit, so an edit or an undo recomputes only the steps
// it changed), and the renderers of the full and the preview level, kept between frames. What the
// explorer's server answers comes from here; the server adds only HTTP, security and who-wins
// between clients. Other front ends (bindings, tests) can drive it directly.
//
//   Exploration exploration(volume, "ct.nii.gz");
//   exploration.setDocument(json);                     // ParameterError with the JSON path
//   auto frame = exploration.render({.view = {{"azimuth", 90}}, .width = 768, .height = 768});
//
// Thread safety: every method may be called from any thread. Renders of one level take turns
// (one renderer per level); an edit supersedes the evaluations of renders still running, which
// then throw CancelledError.
#include <nlohmann/json.hpp>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "fathom/analysis/BoundaryIsovalues.h"
#include "fathom/analysis/Histogram.h"
#include "fathom/core/CancelToken.h"
#include "fathom/document/TransferFunction.h"
#include "fathom/image/Image.h"
#include "fathom/pipeline/Session.h"
#include "fathom/render/VolumeRenderer.h"
#include "fathom/scene/ChannelDisplays.h"

namespace fathom {

struct FrameRequest {
  nlohmann::json view = nlohmann::json::object();  // keys of the render section's view, over the document's
  int width = 512, height = 512;
  bool preview = false;  // the session's preview level at half the size, scaled up
  int samples = 1;       // frames with different ray offsets averaged (a still refined against grain)
};

struct Frame {
  Image image;
  nlohmann::json timings;  // {"quality", "level", "evaluate_ms", "trace_ms", "total_ms", "rays", ...}
};

class Exploration {
 public:
  static constexpr int kMaxImageSide = 8192;

  // Throws ParameterError when the document does not fit the volume (a channel it lacks).
  Exploration(std::shared_ptr<const Volume> volume, std::string file, TransferFunction document = {},
              SessionOptions options = {});
  ~Exploration();

  const Volume& volume() const { return *volume_; }
  const std::string& file() const { return file_; }
  // What `fathom info --json` says of the volume, plus "preview_factor"; computed once.
  const nlohmann::json& summary() const { return summary_; }

  nlohmann::json document() const;
  TransferFunction transferFunction() const;
  // Increases with every change of the document.
  int version() const;
  // Makes `document` current, or throws ParameterError with its JSON path and changes nothing.
  // Returns the new version. Steps that did not change keep their cached results.
  int setDocument(const nlohmann::json& document);
  int setTransferFunction(TransferFunction transferFunction);

  // Throws ParameterError for bad view keys or sizes, CancelledError when `cancel` is cancelled
  // or an edit supersedes the frame's evaluation.
  Frame render(const FrameRequest& request, const CancelToken& cancel = {});

  // Of the source channel, or of the processed one on the preview level (the whole processed
  // field without computing the full level's bricks).
  Histogram histogram(int channel, bool processed, int bins);
  // The boundary histogram of the paper's Fig. 3 and its peaks (cached per channel and sigma).
  ScaleIsovalues boundaries(int channel, double sigma);
  // An automatic transfer function document (as `fathom autotf`), not applied; `channel` -1: every
  // channel, each with its own layers.
  nlohmann::json autoTransferFunction(int channel, double sigma, const std::vector<int>& ranks);
  // An orthogonal slice of the source or the processed channel through the document's coloring;
  // `index` absent: the middle one.
  Image slice(int axis, std::optional<int64_t> index, int channel, bool processed);

  // The coloring channel `channel` is drawn with: the document's, with what it leaves open filled
  // in from the data (ChannelDisplays), {"coloring": {...}, "display": {background, noise, rule}}.
  nlohmann::json resolvedColoring(int channel);

  // Renders so far, the last frame's timings, and the session's counters per channel.
  nlohmann::json stats() const;

 private:
  struct Level;
  void checkChannel(int channel) const;
  Level& level(bool preview);

  std::shared_ptr<const Volume> volume_;
  std::string file_;
  nlohmann::json summary_;

  mutable std::mutex mutex_;  // guards the document, the session's edits and the stats below
  TransferFunction document_;
  int version_ = 0;
  std::unique_ptr<Session> session_;
  std::unique_ptr<Session> original_;  // the empty chain: the source channels as fields
  std::shared_ptr<ChannelDisplays> displays_;
  std::unique_ptr<Level> full_, preview_;
  std::atomic<int64_t> renders_{0};
  nlohmann::json lastTimings_;

  std::mutex boundariesMutex_;  // guards boundaries_; held while one is computed
  std::map<std::pair<int, double>, ScaleIsovalues> boundaries_;
};

}  // namespace fathom
