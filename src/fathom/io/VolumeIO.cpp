#include "fathom/io/VolumeIO.h"

#include "fathom/core/Error.h"

namespace fathom {

// Placeholder dispatcher: the format readers replace it.
Volume readVolume(const std::filesystem::path& path, const ReadOptions&) {
  throw UnsupportedError(path.string() + ": no reader is built yet");
}

void writeVolume(const Volume&, const std::filesystem::path& path, const WriteOptions&) {
  throw UnsupportedError(path.string() + ": no writer is built yet");
}

std::vector<std::string> readableFormats() { return {}; }
std::vector<std::string> writableFormats() { return {}; }

}  // namespace fathom
