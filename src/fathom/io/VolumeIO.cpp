// Dispatch: a folder or glob is a series of one format's files; a file's reader is chosen by
// extension and confirmed by magic bytes (a clear magic of another format wins, so a misnamed file
// still reads). Which formats exist and how each is recognized is FormatRegistry's.
#include "fathom/io/VolumeIO.h"

#include <cmath>
#include <cstdio>
#include <fnmatch.h>

#include <algorithm>

#include "fathom/core/Error.h"
#include "fathom/core/NumberText.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/FormatRegistry.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/OutputFile.h"

namespace fathom {
namespace {

bool hasWildcard(const std::string& text) { return text.find_first_of("*?[") != std::string::npos; }

std::string joined(const std::vector<std::string>& names, const std::string& separator) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : separator) + name;
  return text;
}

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

// The first format (in the registry's order) with a series reader that claims one of the files:
// by magic, or by extension where the format trusts its extensions.
const FormatInfo* seriesFormat(const std::vector<std::filesystem::path>& files) {
  std::vector<const FormatInfo*> byMagic, byName;
  for (const auto& file : files) {
    byMagic.push_back(formatFromMagic(readFilePrefix(file, kMagicBytes)));
    byName.push_back(formatFromExtension(file));
  }
  for (const FormatInfo& format : allFormats()) {
    if (!format.readSeries) continue;
    for (size_t index = 0; index < files.size(); ++index)
      if (byMagic[index] == &format || (format.trustExtension && byName[index] == &format)) return &format;
  }
  return nullptr;
}

Volume readMany(const std::vector<std::filesystem::path>& files, const std::string& name, const ReadOptions& options) {
  if (files.empty()) throw InputError(name + ": no files to read");
  const FormatInfo* format = options.format.empty() ? seriesFormat(files) : findFormat(options.format);
  if (format && format->readSeries) return format->readSeries(files, name, options);
  std::vector<std::string> titles;
  for (const FormatInfo& candidate : allFormats())
    if (candidate.readSeries) titles.push_back(candidate.title);
  throw InputError(name + ": holds no " + joined(titles, " or ") + " files fathom can read");
}

const FormatInfo& detectFormat(const std::filesystem::path& path) {
  const std::string file = path.string();
  fileSizeOf(path);  // a missing file is reported as such, not as an unknown format
  const FormatInfo* byName = formatFromExtension(path);
  if (const FormatInfo* byMagic = formatFromMagic(readFilePrefix(path, kMagicBytes))) return *byMagic;
  if (!byName) throw UnsupportedError(file + ": unknown file format (extension and first bytes not recognized)");
  if (!byName->trustExtension)
    throw InputError(file + ": does not look like a " + byName->name + " file (its first bytes do not match)");
  return *byName;
}

Volume readFile(const std::filesystem::path& path, const ReadOptions& options) {
  if (options.format.empty()) return detectFormat(path).read(path, options);
  const FormatInfo* format = findFormat(options.format);
  if (!format)
    throw ParameterError(path.string() + ": unknown format '" + options.format + "' (expected one of " +
                         joined(readableFormats(), ", ") + ")");
  return format->read(path, options);
}

}  // namespace

namespace {

// Whatever the format, a geometry the renderer and the physical-unit operations can use: finite
// spacings within 1e-12..1e12 (denormal, infinite or 1e300 spacings crashed the ray caster) and
// no more than a million times apart, a finite origin and finite direction cosines.
void checkGeometry(const Volume& volume, const std::string& source) {
  const Grid& grid = volume.grid();
  double smallest = INFINITY, largest = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double spacing = grid.spacing[axis];
    if (!std::isfinite(spacing) || spacing < 1e-12 || spacing > 1e12)
      throw InputError(source + ": voxel spacing " + formatNumber(spacing) + " along axis " + std::to_string(axis) +
                       " is not usable (it must be finite, within 1e-12..1e12)");
    smallest = std::min(smallest, spacing), largest = std::max(largest, spacing);
  }
  if (largest > 1e6 * smallest)
    throw InputError(source + ": voxel spacings " + formatNumber(smallest) + " and " + formatNumber(largest) +
                     " are more than a million times apart");
  for (int axis = 0; axis < 3; ++axis)
    if (!std::isfinite(grid.origin[axis])) throw InputError(source + ": the origin is not finite");
  for (double cosine : grid.direction)
    if (!std::isfinite(cosine)) throw InputError(source + ": the direction cosines are not finite");
}

Volume readAny(const std::filesystem::path& path, const ReadOptions& options) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    for (const FormatInfo& format : allFormats())
      if (format.isStore && (options.format.empty() || options.format == format.name) && format.isStore(path))
        return format.read(path, options);
    return readMany(listFiles(path, ""), path.string(), options);
  }
  if (!std::filesystem::exists(path, error) && hasWildcard(path.filename().string())) {
    auto folder = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    auto files = listFiles(folder, path.filename().string());
    if (files.empty()) throw IoError(path.string() + ": no files match");
    return readMany(files, path.string(), options);
  }
  return readFile(path, options);
}

}  // namespace

Volume readVolume(const std::filesystem::path& path, const ReadOptions& options) {
  Volume volume = readAny(path, options);
  checkGeometry(volume, path.string());
  return volume;
}

void writeVolume(const Volume& volume, const std::filesystem::path& path, const WriteOptions& options) {
  const FormatInfo* format = options.format.empty() ? formatFromExtension(path) : findFormat(options.format);
  if (!format || !format->write) {
    std::vector<std::string> extensions;
    for (const FormatInfo& candidate : allFormats())
      extensions.insert(extensions.end(), candidate.writeExtensions.begin(), candidate.writeExtensions.end());
    throw ParameterError(path.string() + ": cannot choose a writer (use " + joined(extensions, ", ") +
                         "; formats: " + joined(writableFormats(), ", ") + ")");
  }
  if (volume.voxelCount() <= 0 || volume.channelCount() <= 0) throw ParameterError(path.string() + ": empty volume");
  auto write = [&](const std::filesystem::path& temporary) { format->write(volume, temporary, path, options); };
  if (format->isStore) writeFolderAtomically(path, options.overwrite, format->isStore, write);
  else writeAtomically(path, options.overwrite, write);
}

void checkVolumeWritable(const std::filesystem::path& path, bool overwrite, const std::string& formatName) {
  const FormatInfo* format = formatName.empty() ? formatFromExtension(path) : findFormat(formatName);
  if (!format || !format->isStore) return checkWritable(path, overwrite);
  std::error_code error;
  if (std::filesystem::exists(path, error)) {
    if (!std::filesystem::is_directory(path, error))
      throw IoError(path.string() + ": exists and is not a folder; an " + format->title + " store is one");
    if (!format->isStore(path))
      throw IoError(path.string() + ": is a folder but not an " + format->title + " store; fathom replaces only stores");
    if (!overwrite) throw IoError(path.string() + ": exists (use --force to replace it)");
  }
  auto parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, error))
    throw IoError(path.string() + ": folder " + parent.string() + " does not exist");
}

std::vector<std::string> readableFormats() {
  std::vector<std::string> names;
  for (const FormatInfo& format : allFormats()) names.push_back(format.name);
  return names;
}

std::vector<std::string> writableFormats() {
  std::vector<std::string> names;
  for (const FormatInfo& format : allFormats())
    if (format.write) names.push_back(format.name);
  return names;
}

}  // namespace fathom
