// libFuzzer entry for DICOM files: fathom's structure walk, then GDCM (which reads only from a
// file or stream), as the helper process fathom-dicom reads a user's file. GDCM aborts on some
// damaged files; an abort here is a finding the walk must learn to refuse first (the helper's
// process would end with it, and the user would get a refusal without the walk's reason).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/io/gdcm/GdcmSeriesReader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("fathom-fuzz-dicom-" + std::to_string(getpid()) + ".dcm");
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    fathom::readDicomSeriesWithGdcm({path}, path.string(), "");
  } catch (const fathom::Error&) {
  }
  return 0;
}
