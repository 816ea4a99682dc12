#pragma once
// The view a volume is first shown from when the document gives none. A patient's volume (in RAS
// or LPS patient coordinates, as NIfTI, DICOM and NRRD files say) faces the camera with its front, three
// quarters turned, as a radiologist's 3D view opens; a thin slab (a confocal stack of 25 slices
// over a wide field) is seen from well above, not edge-on; anything else from the usual corner.
// Given the channels' displays, the zoom fits what their default pictures show (the content box):
// a cell in a wide empty field fills the image instead of a tenth of it. The camera turns around
// the volume's center, so the zoom keeps the content in view from every side.
#include <nlohmann/json.hpp>

#include "fathom/render/RenderSettings.h"
#include "fathom/volume/Volume.h"

namespace fathom {

class ChannelDisplays;

ViewSettings defaultView(const Volume& volume, ChannelDisplays* displays = nullptr);

// Sets the azimuth, elevation (and, given the displays, zoom) of `settings.view` to defaultView's
// where the document's render section (`renderSection`, its JSON; null when absent) does not give
// them.
void applyDefaultView(RenderSettings& settings, const nlohmann::json& renderSection, const Volume& volume,
                      ChannelDisplays* displays = nullptr);

}  // namespace fathom
