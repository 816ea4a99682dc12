#pragma once
// The CPU ray caster. One renderer holds one or more channels (a field and its coloring each),
// all on the same grid, and renders them composited in one pass. It keeps what it learned about
// the fields' bricks (which are computed, their value ranges) between frames, so a turntable or
// an interactive session skips empty space better with every frame; after an edit of the chain,
// replaceField() starts a channel over on the new field and keeps the renderer's memory.
//
// Modes: dvr (front-to-back compositing, early termination at opacity 0.99), mip, minip, average,
// attenuated_mip, iso (first crossing of any iso-value, refined, shaded), boundary (opacity from
// the processed field's gradient magnitude, optionally only above a threshold).
#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <vector>  // before Field.h, which uses std::vector without including it

#include "fathom/core/CancelToken.h"
#include "fathom/pipeline/Field.h"
#include "fathom/image/Image.h"
#include "fathom/render/RenderSettings.h"

namespace fathom {

struct RenderChannel {
  std::shared_ptr<Field> field;
  ColoringSettings coloring;
  // The intensities the colormap spans when the coloring has no range (e.g. the raw channel's
  // range: the same in every evaluation mode, and a lazy field need not be computed whole). Without
  // it, the field's known range or, last, the range of all its values.
  std::optional<std::array<double, 2>> fallbackRange;
};

struct RenderStats {
  double prepareSeconds = 0;  // value ranges, tables
  double traceSeconds = 0;    // casting the rays
  int64_t rays = 0;           // rays that met the volume
  int64_t samples = 0;        // positions sampled (all channels at once count as one)
  int64_t skippedSamples = 0; // positions skipped in empty bricks
  int64_t touchedVoxels = 0;  // voxels of the bricks the rays read
  int64_t totalVoxels = 0;
  double touchedFraction() const { return totalVoxels ? double(touchedVoxels) / double(totalVoxels) : 0; }
  // Adds another frame of the same view or turntable: times and counts add up, the touched voxels
  // are the most any frame read (the bricks stay the same).
  void accumulate(const RenderStats& frame) {
    prepareSeconds += frame.prepareSeconds;
    traceSeconds += frame.traceSeconds;
    rays += frame.rays;
    samples += frame.samples;
    skippedSamples += frame.skippedSamples;
    touchedVoxels = std::max(touchedVoxels, frame.touchedVoxels);
    totalVoxels = frame.totalVoxels;
  }
};

class VolumeRenderer {
 public:
  // Throws ParameterError if there are no channels or their grids differ. `levelFactor` > 1: the
  // fields are a level of the volume that many times coarser (Session::previewField), and the
  // settings keep the full volume's meaning: opacity per length and attenuation refer to its
  // smallest spacing, crop box and clip planes to its voxel indices. Rays then take a sample per
  // half coarse voxel, as many times fewer.
  explicit VolumeRenderer(std::vector<RenderChannel> channels, int levelFactor = 1);
  ~VolumeRenderer();
  VolumeRenderer(const VolumeRenderer&) = delete;
  VolumeRenderer& operator=(const VolumeRenderer&) = delete;

  // Renders settings.view.width x height. Throws ParameterError on bad settings, CancelledError
  // when `cancel` is cancelled (checked before the frame and per 16x16-pixel tile; the renderer
  // stays usable, and what the frame learned about the bricks is kept).
  // `jitterSeed` picks another set of per-pixel ray offsets (renderSamples averages several).
  Image render(const RenderSettings& settings, RenderStats* stats = nullptr, const CancelToken& cancel = {},
               uint32_t jitterSeed = 0);
  // The average of `samples` frames with different ray offsets: the grain of jittered sampling
  // (on surfaces, in thin layers) falls as 1/sqrt(samples). samples 1 is render().
  Image renderSamples(const RenderSettings& settings, int samples, RenderStats* stats = nullptr,
                      const CancelToken& cancel = {});
  // Renders at 1/factor of the size and scales it up: the first, fast image while a user drags.
  Image renderPreview(const RenderSettings& settings, int factor = 4, RenderStats* stats = nullptr,
                      const CancelToken& cancel = {});

  // Renders channel `index` from another field of the same grid (the session's field after an
  // edit), forgetting what was learned about the old one but keeping its buffers. Not while a
  // frame renders. Throws ParameterError for another grid or brick size.
  void replaceField(int index, std::shared_ptr<Field> field);

  int channelCount() const { return int(channels_.size()); }
  // The intensity range channel `index`'s colormap spans (resolved once: the coloring's range, the
  // fallback, the field's known range, or the field's values).
  std::array<double, 2> colorRange(int index);

 private:
  struct Channel;
  std::vector<std::unique_ptr<Channel>> channels_;
  int levelFactor_ = 1;
};

// One frame of one channel, for callers that render once.
Image renderField(std::shared_ptr<Field> field, const ColoringSettings& coloring, const RenderSettings& settings,
                  RenderStats* stats = nullptr);

}  // namespace fathom
