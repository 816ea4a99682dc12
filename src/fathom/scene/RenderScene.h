#pragma once
// A volume and a transfer-function document made ready to render: one engine session, and per
// channel the processed field (reconstructed, integrated or hybrid, as the session evaluates it)
// with its coloring from the document ("coloring", or the channel's own). Shared by the render and
// slice commands and, later, the browser server.
//
// Colormap range: the coloring's "range" when given, otherwise from the source channel (the raw
// data) by the coloring's range_rule (ChannelDisplays.h). The same rule in every evaluation mode
// keeps reconstruct, integrated and hybrid images identical and lets integrated evaluation compute
// only what the rays touch; give a range for chains that change the scale of the values
// (gradient_magnitude, laplacian_sharpen).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fathom/document/TransferFunction.h"
#include "fathom/pipeline/Session.h"
#include "fathom/scene/ChannelDisplays.h"
#include "fathom/render/RenderSettings.h"
#include "fathom/render/VolumeRenderer.h"

namespace fathom {

struct RenderScene {
  std::unique_ptr<Session> session;
  std::shared_ptr<ChannelDisplays> displays;
  std::vector<RenderChannel> channels;  // one per channel of the volume; disabled ones not visible
  RenderSettings settings;              // the document's render section, or the defaults

  // `channels` on the session's preview level (Session::previewField): the same colorings and
  // colormap ranges, for a renderer of its own that shows the first picture after an edit.
  std::vector<RenderChannel> previewChannels() const;
};

// Throws ParameterError naming the JSON path for channels of the document that a volume with
// `channelCount` channels does not have.
void checkDocumentChannels(const TransferFunction& transferFunction, int channelCount);

// What a front end changes in a channel's coloring before the defaults fill in the rest (the
// command line's flags override the document).
using ColoringOverride = std::function<void(int channel, ColoringSettings& coloring)>;

// One RenderChannel per channel of the session's volume: the session's current fields with the
// document's colorings, overridden, then resolved by `displays` for render mode `mode` (the
// caller's render settings have it already). The session's chain must already be the document's.
std::vector<RenderChannel> renderChannels(Session& session, const TransferFunction& transferFunction,
                                          ChannelDisplays& displays, const std::string& mode,
                                          const ColoringOverride& override = {});

// Throws ParameterError naming the JSON path for bad coloring/render sections and for channels
// the volume does not have.
// `displays`: the volume's, when the caller has them already (else made here).
RenderScene makeRenderScene(std::shared_ptr<const Volume> volume, const TransferFunction& transferFunction,
                            const SessionOptions& options, const ColoringOverride& override = {},
                            std::shared_ptr<ChannelDisplays> displays = nullptr);

}  // namespace fathom
