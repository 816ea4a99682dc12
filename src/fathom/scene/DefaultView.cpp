#include "fathom/scene/DefaultView.h"

#include <algorithm>

namespace fathom {

ViewSettings defaultView(const Volume& volume) {
  ViewSettings view;
  const Grid& grid = volume.grid();
  auto space = volume.metadata.find("space");
  // The space tag alone is enough: an axial scan's index axes are the patient's axes.
  if (space != volume.metadata.end()) {
    // The camera looks along +y at azimuth 0: from behind in RAS (+y anterior), from the front in
    // LPS (+y posterior).
    if (space->second == "RAS") view.azimuth = 150;
    else if (space->second == "LPS") view.azimuth = -30;
  }
  double extent[3] = {double(grid.dims.x) * grid.spacing.x, double(grid.dims.y) * grid.spacing.y,
                      double(grid.dims.z) * grid.spacing.z};
  if (extent[2] < 0.4 * std::min(extent[0], extent[1])) view.elevation = 60;
  return view;
}

void applyDefaultView(RenderSettings& settings, const nlohmann::json& renderSection, const Volume& volume) {
  const nlohmann::json* view = nullptr;
  if (renderSection.is_object())
    if (auto found = renderSection.find("view"); found != renderSection.end() && found->is_object()) view = &*found;
  ViewSettings fallback = defaultView(volume);
  if (!view || !view->contains("azimuth")) settings.view.azimuth = fallback.azimuth;
  if (!view || !view->contains("elevation")) settings.view.elevation = fallback.elevation;
}

}  // namespace fathom
