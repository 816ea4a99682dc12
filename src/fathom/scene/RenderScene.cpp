#include "fathom/scene/RenderScene.h"

#include "fathom/core/Error.h"

namespace fathom {

RenderScene makeRenderScene(std::shared_ptr<const Volume> volume, const TransferFunction& transferFunction,
                            const SessionOptions& options) {
  RenderScene scene;
  const int channelCount = volume->channelCount();
  for (size_t index = 0; index < transferFunction.channels.size(); ++index)
    if (int channel = transferFunction.channels[index].channel; channel >= channelCount)
      throw ParameterError::at("/channels/" + std::to_string(index) + "/channel",
                               "channel " + std::to_string(channel) + " does not exist (the volume has " +
                                   std::to_string(channelCount) + ")");
  scene.session = std::make_unique<Session>(volume, transferFunction.chain(), options);
  scene.settings = transferFunction.renderSettings();
  for (int channel = 0; channel < channelCount; ++channel) {
    RenderChannel renderChannel;
    renderChannel.coloring = transferFunction.coloringFor(channel, channelCount);
    SourceInfo source = scene.session->engine()->sourceInfo(channel);
    renderChannel.fallbackRange = std::array<double, 2>{source.min, source.max};
    renderChannel.field = scene.session->field(channel);
    scene.channels.push_back(std::move(renderChannel));
  }
  return scene;
}

std::vector<RenderChannel> RenderScene::previewChannels() const {
  std::vector<RenderChannel> preview = channels;
  for (size_t channel = 0; channel < preview.size(); ++channel) preview[channel].field = session->previewField(int(channel));
  return preview;
}

}  // namespace fathom
