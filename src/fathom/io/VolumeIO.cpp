// Dispatch: a folder or glob is a DICOM series or a TIFF slice stack; a file's reader is chosen by
// extension and confirmed by magic bytes (a clear magic of another format wins, so a misnamed file
// still reads).
#include "fathom/io/VolumeIO.h"

#include <fnmatch.h>

#include <algorithm>

#include "fathom/core/Error.h"
#include "fathom/io/DicomReader.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/FormatDetection.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/MetaImageReader.h"
#include "fathom/io/NiftiReader.h"
#include "fathom/io/NrrdReader.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/RawReader.h"
#include "fathom/io/SlcReader.h"
#include "fathom/io/TiffReader.h"
#include "fathom/io/VtiReader.h"
#include "fathom/io/VtkLegacyReader.h"
#include "fathom/io/VolumeWriters.h"

namespace fathom {
namespace {

const std::vector<std::string> kReadable{"nrrd", "metaimage", "nifti", "tiff", "dicom", "vtk", "vti", "slc", "raw"};
const std::vector<std::string> kWritable{"nrrd", "metaimage", "nifti", "tiff"};

bool hasWildcard(const std::string& text) { return text.find_first_of("*?[") != std::string::npos; }

std::vector<std::filesystem::path> sortedNaturally(std::vector<std::filesystem::path> files) {
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) {
    return naturalLess(a.filename().string(), b.filename().string());
  });
  return files;
}

// Files of a folder (not recursive), or those matching a glob in its last component.
std::vector<std::filesystem::path> listFiles(const std::filesystem::path& folder, const std::string& pattern) {
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    if (!it->is_regular_file(error)) continue;
    std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    if (!pattern.empty() && fnmatch(pattern.c_str(), name.c_str(), 0) != 0) continue;
    files.push_back(it->path());
  }
  if (error) throw IoError(folder.string() + ": cannot list the folder: " + error.message());
  return sortedNaturally(std::move(files));
}

Volume readMany(const std::vector<std::filesystem::path>& files, const std::string& name, const ReadOptions& options) {
  if (files.empty()) throw InputError(name + ": no files to read");
  std::string format = options.format;
  std::vector<std::filesystem::path> tiffs;
  bool anyDicom = false;
  for (const auto& file : files) {
    std::string kind = formatFromMagic(readFilePrefix(file, 132));
    if (kind == "tiff") tiffs.push_back(file);
    if (kind == "dicom" || formatFromExtension(file) == "dicom") anyDicom = true;
  }
  if (format.empty()) format = anyDicom ? "dicom" : !tiffs.empty() ? "tiff" : "";
  if (format == "tiff") {
    if (tiffs.empty()) throw InputError(name + ": holds no TIFF files");
    return readTiffSlices(tiffs, name);
  }
  if (format == "dicom") return readDicomSeries(files, name, options.series);
  throw InputError(name + ": holds no TIFF slices or DICOM files fathom can read");
}

Volume readFile(const std::filesystem::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  std::string format = options.format;
  if (format.empty()) {
    fileSizeOf(path);  // a missing file is reported as such, not as an unknown format
    std::string byName = formatFromExtension(path);
    std::string byMagic = formatFromMagic(readFilePrefix(path, 1024));
    if (byMagic == "gzip") byMagic = byName == "nifti" ? "nifti" : "";
    if (!byMagic.empty()) format = byMagic;
    else if (byName == "raw") throw ParameterError(file + ": a raw file needs --dims X,Y,Z and --type");
    else if (byName == "metaimage" || byName == "nrrd" || byName == "vtk" || byName == "dicom" || byName == "nifti")
      format = byName;  // their readers report a precise error for a bad header
    else if (!byName.empty())
      throw InputError(file + ": does not look like a " + byName + " file (its first bytes do not match)");
    else
      throw UnsupportedError(file + ": unknown file format (extension and first bytes not recognized)");
  }
  if (format == "nrrd") return readNrrd(path);
  if (format == "metaimage") return readMetaImage(path);
  if (format == "nifti") return readNifti(path);
  if (format == "tiff") return readTiff(path);
  if (format == "raw") return readRaw(path, options);
  if (format == "dicom") return readDicomSeries({path}, file, options.series);
  if (format == "vtk") return readVtkLegacy(path);
  if (format == "vti") return readVti(path);
  if (format == "slc") return readSlc(path);
  if (std::find(kReadable.begin(), kReadable.end(), format) != kReadable.end())
    throw UnsupportedError(file + ": the " + format + " reader is not built yet");
  throw ParameterError(file + ": unknown format '" + format + "' (expected one of nrrd, metaimage, nifti, tiff, " +
                       "dicom, vtk, vti, slc, raw)");
}

}  // namespace

Volume readVolume(const std::filesystem::path& path, const ReadOptions& options) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) return readMany(listFiles(path, ""), path.string(), options);
  if (!std::filesystem::exists(path, error) && hasWildcard(path.filename().string())) {
    auto folder = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    auto files = listFiles(folder, path.filename().string());
    if (files.empty()) throw IoError(path.string() + ": no files match");
    return readMany(files, path.string(), options);
  }
  return readFile(path, options);
}

void writeVolume(const Volume& volume, const std::filesystem::path& path, const WriteOptions& options) {
  std::string format = options.format.empty() ? formatFromExtension(path) : options.format;
  std::string name = toLower(path.filename().string());
  if (format != "nrrd" && format != "metaimage" && format != "nifti" && format != "tiff")
    throw ParameterError(path.string() + ": cannot choose a writer (use .nrrd, .mha, .mhd, .nii, .nii.gz, .tif; " +
                         "formats: nrrd, metaimage, nifti, tiff)");
  if (volume.voxelCount() <= 0 || volume.channelCount() <= 0) throw ParameterError(path.string() + ": empty volume");
  bool gzipName = name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0;
  writeAtomically(path, options.overwrite, [&](const std::filesystem::path& temporary) {
    if (format == "nrrd") writeNrrd(volume, temporary, path, options.compress);
    else if (format == "metaimage") writeMetaImage(volume, temporary, path, options.compress, options.overwrite);
    else if (format == "nifti") writeNifti(volume, temporary, gzipName);
    else writeTiffStack(volume, temporary, options.compress);
  });
}

std::vector<std::string> readableFormats() { return kReadable; }
std::vector<std::string> writableFormats() { return kWritable; }

}  // namespace fathom
