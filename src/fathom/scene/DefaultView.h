#pragma once
// The view a volume is first shown from when the document gives none. A patient's volume (in RAS
// or LPS patient coordinates, as NIfTI, DICOM and NRRD files say) faces the camera with its front, three
// quarters turned, as a radiologist's 3D view opens; a thin slab (a confocal stack of 25 slices
// over a wide field) is seen from well above, not edge-on; anything else from the usual corner.
#include <nlohmann/json.hpp>

#include "fathom/render/RenderSettings.h"
#include "fathom/volume/Volume.h"

namespace fathom {

ViewSettings defaultView(const Volume& volume);

// Sets the azimuth and elevation of `settings.view` to defaultView's where the document's render
// section (`renderSection`, its JSON; null when absent) does not give them.
void applyDefaultView(RenderSettings& settings, const nlohmann::json& renderSection, const Volume& volume);

}  // namespace fathom
