#include "fathom/render/RenderScene.h"

#include "fathom/render/Colormap.h"
#include "fathom/render/RenderSettingsJson.h"

namespace fathom {

RenderScene makeRenderScene(std::shared_ptr<const Volume> volume, const TransferFunction& transferFunction,
                            const SessionOptions& options) {
  RenderScene scene;
  int channelCount = volume->channelCount();
  scene.session = std::make_unique<Session>(volume, transferFunction, options);
  if (!transferFunction.render.is_null()) scene.settings = readRenderSettings(transferFunction.render, "/render");
  for (int channel = 0; channel < channelCount; ++channel) {
    const ChannelSettings* own = nullptr;
    for (size_t index = 0; index < transferFunction.channels.size(); ++index)
      if (transferFunction.channels[index].channel == channel) own = &transferFunction.channels[index];
    nlohmann::json coloringJson = transferFunction.coloring;
    std::string path = "/coloring";
    if (own && !own->coloring.is_null()) {
      coloringJson = own->coloring;
      path = "/channels/" + std::to_string(own - transferFunction.channels.data()) + "/coloring";
    }
    RenderChannel renderChannel;
    renderChannel.coloring = coloringJson.is_null() ? ColoringSettings{} : readColoringSettings(coloringJson, path);
    // Fiji's channel colors unless the document names a colormap.
    if (coloringJson.is_null() || !coloringJson.contains("colormap"))
      renderChannel.coloring.colormap = defaultChannelColormap(channel, channelCount);
    if (own && !own->enabled) renderChannel.coloring.visible = false;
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
