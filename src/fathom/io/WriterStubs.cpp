// Temporary: the writers not written yet.
#include "fathom/core/Error.h"
#include "fathom/io/VolumeWriters.h"

namespace fathom {
void writeMetaImage(const Volume&, const std::filesystem::path&, const std::filesystem::path& finalPath, bool, bool) {
  throw UnsupportedError(finalPath.string() + ": the MetaImage writer is not built yet");
}
void writeNifti(const Volume&, const std::filesystem::path& target, bool) {
  throw UnsupportedError(target.string() + ": the NIfTI writer is not built yet");
}
void writeTiffStack(const Volume&, const std::filesystem::path& target, bool) {
  throw UnsupportedError(target.string() + ": the TIFF writer is not built yet");
}
}  // namespace fathom
