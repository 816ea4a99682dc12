// libFuzzer entry for OME-Zarr metadata: the input's first byte picks Zarr v2 (`.zarray` beside a
// fixed `.zattrs`) or v3 (an array's `zarr.json`), the rest is that document; a store holding one
// small chunk of each key layout is read through readVolume, as a user's store is.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/io/VolumeIO.h"

namespace {

void write(const std::filesystem::path& path, const void* data, size_t size) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(static_cast<const char*>(data), std::streamsize(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const std::filesystem::path store =
      std::filesystem::temp_directory_path() / ("fathom-fuzz-zarr-" + std::to_string(getpid()) + ".ome.zarr");
  std::error_code error;
  std::filesystem::remove_all(store, error);
  const bool v3 = data[0] & 1;
  const std::string attributes =
      R"({"multiscales": [{"axes": ["z", "y", "x"], "datasets": [{"path": "0"}]}]})";
  // 32 bytes: a whole chunk of the seeds' 2 x 2 x 4 u16 arrays, so they read to the end.
  const uint8_t chunk[32] = {1, 2, 3, 4, 5, 6, 7, 8};
  if (v3) {
    const std::string group = R"({"zarr_format": 3, "node_type": "group", "attributes": {"ome": )" + attributes + "}}";
    write(store / "zarr.json", group.data(), group.size());
    write(store / "0" / "zarr.json", data + 1, size - 1);
    write(store / "0" / "c" / "0" / "0" / "0", chunk, sizeof chunk);
  } else {
    write(store / ".zattrs", attributes.data(), attributes.size());
    write(store / "0" / ".zarray", data + 1, size - 1);
    write(store / "0" / "0.0.0", chunk, sizeof chunk);
    write(store / "0" / "0" / "0" / "0", chunk, sizeof chunk);
  }
  try {
    fathom::readVolume(store);
  } catch (const fathom::Error&) {
  }
  return 0;
}
