#include "fathom/render/RenderMode.h"

#include "fathom/core/Error.h"

namespace fathom::raycast {

Mode parseMode(const std::string& name) {
  if (name == "dvr") return Mode::Dvr;
  if (name == "mip") return Mode::Mip;
  if (name == "minip") return Mode::Minip;
  if (name == "average") return Mode::Average;
  if (name == "attenuated_mip") return Mode::AttenuatedMip;
  if (name == "iso") return Mode::Iso;
  if (name == "boundary") return Mode::Boundary;
  throw ParameterError("unknown render mode '" + name + "' (dvr, mip, minip, average, attenuated_mip, iso, boundary)");
}

}  // namespace fathom::raycast
