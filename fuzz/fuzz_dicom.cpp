// libFuzzer entry for DICOM files: fathom's structure walk, then GDCM (which reads only from a
// file or stream), through readVolume as a user's file goes. GDCM aborts on some damaged files;
// an abort here is a finding the walk must learn to refuse first.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/io/VolumeIO.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("fathom-fuzz-dicom-" + std::to_string(getpid()) + ".dcm");
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    fathom::readVolume(path);
  } catch (const fathom::Error&) {
  }
  return 0;
}
