#include "fathom/io/FormatDetection.h"

#include <cstring>
#include <string_view>

#include "fathom/io/HeaderText.h"

namespace fathom {

std::string formatFromExtension(const std::filesystem::path& path) {
  std::string name = toLower(path.filename().string());
  auto endsWith = [&](std::string_view suffix) {
    return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (endsWith(".nrrd") || endsWith(".nhdr")) return "nrrd";
  if (endsWith(".mha") || endsWith(".mhd")) return "metaimage";
  if (endsWith(".nii") || endsWith(".nii.gz") || endsWith(".hdr") || endsWith(".img") || endsWith(".img.gz")) return "nifti";
  if (endsWith(".tif") || endsWith(".tiff") || endsWith(".btf") || endsWith(".tf8") || endsWith(".tf2")) return "tiff";
  if (endsWith(".dcm") || endsWith(".dicom") || endsWith(".ima")) return "dicom";
  if (endsWith(".vtk")) return "vtk";
  if (endsWith(".vti")) return "vti";
  if (endsWith(".slc")) return "slc";
  if (endsWith(".raw") || endsWith(".bin") || endsWith(".dat")) return "raw";
  return "";
}

std::string formatFromMagic(std::span<const uint8_t> prefix) {
  std::string_view text(reinterpret_cast<const char*>(prefix.data()), prefix.size());
  auto startsWith = [&](std::string_view magic) { return text.substr(0, magic.size()) == magic; };
  if (startsWith("NRRD00")) return "nrrd";
  if (prefix.size() >= 4 && ((prefix[0] == 'I' && prefix[1] == 'I' && (prefix[2] == 42 || prefix[2] == 43) && prefix[3] == 0) ||
                             (prefix[0] == 'M' && prefix[1] == 'M' && prefix[2] == 0 && (prefix[3] == 42 || prefix[3] == 43))))
    return "tiff";
  if (prefix.size() >= 2 && prefix[0] == 0x1f && prefix[1] == 0x8b) return "gzip";
  if (prefix.size() >= 348) {
    int32_t size;
    std::memcpy(&size, prefix.data(), 4);
    int32_t swapped = int32_t(__builtin_bswap32(uint32_t(size)));
    if ((size == 348 || swapped == 348) && (text.substr(344, 3) == "n+1" || text.substr(344, 3) == "ni1")) return "nifti";
    if ((size == 540 || swapped == 540) && (text.substr(4, 3) == "n+2" || text.substr(4, 3) == "ni2")) return "nifti";
  }
  if (prefix.size() >= 132 && text.substr(128, 4) == "DICM") return "dicom";
  if (startsWith("# vtk DataFile")) return "vtk";
  std::string_view head = text.substr(0, 512);
  if (head.find("<VTKFile") != std::string_view::npos) return "vti";
  if (startsWith("11111")) return "slc";
  for (std::string_view key : {"ObjectType", "NDims", "DimSize"})
    if (startsWith(key)) return "metaimage";
  return "";
}

}  // namespace fathom
