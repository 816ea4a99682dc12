#pragma once
// The default look of each channel of a volume (analysis/DisplayDefaults.h), computed once per
// channel and range rule, and the coloring a document leaves to it made concrete: the range from
// the rule, and, where the coloring has neither opacity points nor layers, the opacity ramp that
// keeps the background transparent. Every front end resolves colorings here, so a command, the
// explorer and a slice show the same default picture.
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

#include "fathom/analysis/DisplayDefaults.h"
#include "fathom/render/RenderSettings.h"
#include "fathom/volume/Box.h"
#include "fathom/volume/Volume.h"

namespace fathom {

class ChannelDisplays {
 public:
  explicit ChannelDisplays(std::shared_ptr<const Volume> volume) : volume_(std::move(volume)) {}

  // Thread-safe; computed on first use (a few passes over the channel).
  DisplayDefaults get(int channel, RangeRule rule);
  // `coloring` of `channel`, rendered in `mode`, with what it leaves open filled in. In the modes
  // that composite (dvr, iso, boundary) the colormap's top is where the default opacity is full,
  // so a body shows the colors of its own values rather than the dark end of the map; in the
  // projections (mip, average, ...) it is the 99.99th percentile, so the brightest objects do not
  // saturate; for `mode` "slice" the 99.9th, as in the range rule.
  ColoringSettings resolve(ColoringSettings coloring, int channel, const std::string& mode = "dvr");

  // The box of what the default pictures of all channels show clearly (scene/ContentBox.h: the
  // voxels five noise deviations above the background), computed once; empty when there is none.
  std::optional<Box> content();

 private:
  std::shared_ptr<const Volume> volume_;
  std::mutex mutex_;
  std::map<std::pair<int, RangeRule>, DisplayDefaults> defaults_;
  std::once_flag contentOnce_;
  std::optional<Box> content_;
};

}  // namespace fathom
