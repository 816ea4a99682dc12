#include "fathom/io/gdcm/GdcmSeriesReader.h"

#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmStringFilter.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/io/DicomReader.h"
#include "fathom/io/DicomStructure.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/VoxelDecoding.h"

namespace fathom {
namespace {

struct SliceInfo {
  std::filesystem::path path;
  std::string series;
  std::string description;
  bool hasPosition = false;
  std::array<double, 3> position{0, 0, 0};
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
  int64_t instance = 0;
  double projection = 0;
};

std::vector<double> numbers(const std::string& text) {
  std::vector<double> values;
  std::string copy = text;
  for (char& c : copy)
    if (c == '\\') c = ' ';
  for (const auto& word : splitWords(copy)) {
    char* end = nullptr;
    double value = std::strtod(word.c_str(), &end);
    if (end != word.c_str() && std::isfinite(value)) values.push_back(value);
  }
  return values;
}

bool hasDicomMagic(const std::filesystem::path& path) {
  std::vector<uint8_t> prefix = readFilePrefix(path, 132);
  return prefix.size() >= 132 && std::string_view(reinterpret_cast<const char*>(prefix.data()) + 128, 4) == "DICM";
}

// Reads the header (up to the pixel data) of one file; false when it is not DICOM.
bool readSliceInfo(const std::filesystem::path& path, SliceInfo& info) {
  gdcm::Reader reader;
  reader.SetFileName(path.c_str());
  if (!reader.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010))) return false;
  gdcm::StringFilter filter;
  filter.SetFile(reader.GetFile());
  const gdcm::DataSet& dataSet = reader.GetFile().GetDataSet();
  auto text = [&](uint16_t group, uint16_t element) {
    gdcm::Tag tag(group, element);
    return dataSet.FindDataElement(tag) ? std::string(trim(filter.ToString(tag))) : std::string();
  };
  info.path = path;
  info.series = text(0x0020, 0x000e);
  info.description = text(0x0008, 0x103e);
  std::vector<double> position = numbers(text(0x0020, 0x0032));
  if (position.size() == 3) {
    info.hasPosition = true;
    std::copy(position.begin(), position.end(), info.position.begin());
  }
  std::vector<double> orientation = numbers(text(0x0020, 0x0037));
  if (orientation.size() == 6) std::copy(orientation.begin(), orientation.end(), info.orientation.begin());
  std::vector<double> instance = numbers(text(0x0020, 0x0013));
  if (!instance.empty()) info.instance = int64_t(instance[0]);
  return true;
}

// Slices sorted along the normal must be evenly spaced: two at one position (a duplicate file)
// or one gap wider than the others (a missing slice) would give the stack a wrong geometry.
void checkSliceSpacing(const std::vector<SliceInfo>& slices, const std::string& name) {
  if (slices.size() < 2) return;
  double smallest = INFINITY, largest = 0;
  size_t widest = 1;
  for (size_t index = 1; index < slices.size(); ++index) {
    const double gap = slices[index].projection - slices[index - 1].projection;
    if (std::abs(gap) < 1e-6)
      throw InputError(name + ": DICOM slices " + slices[index - 1].path.filename().string() + " and " +
                       slices[index].path.filename().string() + " share one position; the series cannot be stacked");
    if (gap > largest) largest = gap, widest = index;
    smallest = std::min(smallest, gap);
  }
  if (largest > 1.5 * smallest)
    throw InputError(name + ": DICOM slice positions are not evenly spaced (" + std::to_string(largest) + " mm between " +
                     slices[widest - 1].path.filename().string() + " and " + slices[widest].path.filename().string() +
                     ", " + std::to_string(smallest) + " mm elsewhere): a slice may be missing");
}

VoxelType dicomType(const gdcm::PixelFormat& format, const std::string& file) {
  switch (format.GetScalarType()) {
    case gdcm::PixelFormat::UINT8: return VoxelType::U8;
    case gdcm::PixelFormat::INT8: return VoxelType::I8;
    case gdcm::PixelFormat::UINT12:
    case gdcm::PixelFormat::UINT16: return VoxelType::U16;
    case gdcm::PixelFormat::INT12:
    case gdcm::PixelFormat::INT16: return VoxelType::I16;
    case gdcm::PixelFormat::UINT32: return VoxelType::U32;
    case gdcm::PixelFormat::INT32: return VoxelType::I32;
    case gdcm::PixelFormat::FLOAT32: return VoxelType::F32;
    case gdcm::PixelFormat::FLOAT64: return VoxelType::F64;
    default: throw UnsupportedError(file + ": DICOM pixel format " + std::string(format.GetScalarTypeAsString()) + " is not supported");
  }
}

std::array<double, 3> cross(const std::array<double, 6>& o) {
  return {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5], o[0] * o[4] - o[1] * o[3]};
}

}  // namespace

Volume readDicomSeriesWithGdcm(const std::vector<std::filesystem::path>& files, const std::string& name,
                               const std::string& series) {
  // GDCM reports through a process-wide trace that prints to stderr; fathom reports through its
  // exceptions instead.
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetError(false);
  gdcm::Trace::SetDebug(false);

  std::map<std::string, std::vector<SliceInfo>> bySeries;
  for (const auto& path : files) {
    SliceInfo info;
    bool magic = hasDicomMagic(path);
    // GDCM aborts the process on some damaged files; only files whose structure holds reach it.
    const DicomStructure structure = checkDicomStructure(path);
    if (structure.verdict == DicomStructure::Verdict::Damaged)
      throw InputError(path.string() + ": damaged DICOM file: " + structure.problem);
    bool ok = false;
    try {
      ok = structure.verdict == DicomStructure::Verdict::Sound && readSliceInfo(path, info);
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) {
      if (magic) throw InputError(path.string() + ": unreadable DICOM file (damaged or truncated header)");
      // A slice file that is empty or damaged must not vanish from the series: the spacing
      // would silently double across the gap.
      std::string extension = path.extension().string();
      for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
      if (extension == ".dcm" || extension == ".dicom")
        throw InputError(path.string() + ": not a readable DICOM file (empty or damaged" +
                         (structure.problem.empty() ? std::string() : ": " + structure.problem) + "), in a DICOM series");
      continue;  // not DICOM: licence files, CSVs and the like sit next to slices
    }
    bySeries[info.series].push_back(std::move(info));
  }
  if (bySeries.empty()) throw InputError(name + ": holds no readable DICOM files");
  std::vector<SliceInfo> slices;
  if (bySeries.size() == 1) {
    slices = bySeries.begin()->second;
  } else {
    std::vector<std::string> uids;
    for (const auto& [uid, list] : bySeries) uids.push_back(uid);
    if (!series.empty()) {
      auto found = bySeries.find(series);
      if (found == bySeries.end() && std::all_of(series.begin(), series.end(), ::isdigit) && series.size() < 6) {
        size_t index = std::stoul(series);
        if (index < uids.size()) found = bySeries.find(uids[index]);
      }
      if (found == bySeries.end()) throw ParameterError(name + ": no DICOM series '" + series + "' in the folder");
      slices = found->second;
    } else {
      std::string list;
      for (size_t index = 0; index < uids.size(); ++index) {
        const auto& first = bySeries[uids[index]].front();
        list += (index ? "; " : "") + std::to_string(index) + ": " + (uids[index].empty() ? "(no UID)" : uids[index]) +
                " (" + std::to_string(bySeries[uids[index]].size()) + " files" +
                (first.description.empty() ? "" : ", " + first.description) + ")";
      }
      throw InputError(name + ": holds " + std::to_string(uids.size()) + " DICOM series, choose one with --series: " + list);
    }
  }

  // Sort by position along the slice normal (instance number when positions are missing).
  std::array<double, 3> normal = cross(slices.front().orientation);
  bool positioned = std::all_of(slices.begin(), slices.end(), [](const SliceInfo& s) { return s.hasPosition; });
  for (auto& slice : slices)
    slice.projection = slice.position[0] * normal[0] + slice.position[1] * normal[1] + slice.position[2] * normal[2];
  std::stable_sort(slices.begin(), slices.end(), [&](const SliceInfo& a, const SliceInfo& b) {
    return positioned ? a.projection < b.projection : a.instance < b.instance;
  });
  if (positioned) checkSliceSpacing(slices, name);

  Grid grid;
  VoxelType type = VoxelType::U16;
  int samples = 1;
  std::optional<Volume> volume;
  int64_t framesPerFile = 1;
  std::vector<char> buffer;
  for (size_t index = 0; index < slices.size(); ++index) {
    const std::string file = slices[index].path.string();
    gdcm::ImageReader reader;
    reader.SetFileName(slices[index].path.c_str());
    bool read = false;
    try {
      read = reader.Read();
    } catch (const std::exception&) {
      read = false;
    }
    if (!read) throw InputError(file + ": cannot decode the DICOM pixel data");
    const gdcm::Image& image = reader.GetImage();
    const unsigned int* dims = image.GetDimensions();
    int64_t width = dims[0], height = dims[1], frames = image.GetNumberOfDimensions() > 2 ? std::max(1u, dims[2]) : 1;
    const gdcm::PixelFormat& format = image.GetPixelFormat();
    if (index == 0) {
      type = dicomType(format, file);
      samples = format.GetSamplesPerPixel();
      if (samples < 1 || samples > 4) throw UnsupportedError(file + ": DICOM with " + std::to_string(samples) + " samples per pixel");
      framesPerFile = frames;
      if (frames > 1 && slices.size() > 1)
        throw UnsupportedError(name + ": a series of multi-frame DICOM files is not supported");
      grid.dims = {width, height, frames > 1 ? frames : int64_t(slices.size())};
      const double* spacing = image.GetSpacing();
      grid.spacing = {spacing[0] > 0 ? spacing[0] : 1.0, spacing[1] > 0 ? spacing[1] : 1.0,
                      spacing[2] > 0 ? spacing[2] : 1.0};
      const auto& o = slices[0].orientation;
      grid.direction = {o[0], o[3], normal[0], o[1], o[4], normal[1], o[2], o[5], normal[2]};
      if (frames > 1) {
        const double* cosines = image.GetDirectionCosines();
        std::array<double, 6> fromImage{cosines[0], cosines[1], cosines[2], cosines[3], cosines[4], cosines[5]};
        auto n = cross(fromImage);
        grid.direction = {fromImage[0], fromImage[3], n[0], fromImage[1], fromImage[4], n[1], fromImage[2], fromImage[5], n[2]};
        const double* origin = image.GetOrigin();
        grid.origin = {origin[0], origin[1], origin[2]};
      } else {
        grid.origin = {slices[0].position[0], slices[0].position[1], slices[0].position[2]};
      }
      if (slices.size() > 1 && positioned) {
        double extent = slices.back().projection - slices.front().projection;
        double step = extent / double(slices.size() - 1);
        if (std::abs(step) > 1e-6) grid.spacing.z = std::abs(step);
        else throw InputError(name + ": DICOM slices share one position; the series cannot be stacked");
      }
      grid.unit = "mm";
    } else if (width != grid.dims.x || height != grid.dims.y || dicomType(format, file) != type ||
               format.GetSamplesPerPixel() != samples) {
      throw InputError(file + ": slice is " + std::to_string(width) + " x " + std::to_string(height) + " " +
                       std::string(toString(dicomType(format, file))) + ", the first slice is " +
                       std::to_string(grid.dims.x) + " x " + std::to_string(grid.dims.y) + " " +
                       std::string(toString(type)));
    }
    uint64_t expected = payloadBytes({width, height, frames}, samples, type, file);
    // Native (unencapsulated) pixel data must claim every byte the dimensions promise; that the
    // claimed bytes are in the file checkDicomStructure has made sure (GDCM zero-fills a cut-off
    // element). YBR_FULL_422 stores two bytes per pixel for three samples.
    if (!image.GetTransferSyntax().IsEncapsulated()) {
      const gdcm::DataSet& dataSet = reader.GetFile().GetDataSet();
      const gdcm::Tag pixelTag(0x7fe0, 0x0010);
      const gdcm::ByteValue* pixels = dataSet.FindDataElement(pixelTag) ? dataSet.GetDataElement(pixelTag).GetByteValue() : nullptr;
      const bool subsampled = image.GetPhotometricInterpretation() == gdcm::PhotometricInterpretation::YBR_FULL_422;
      requirePayload(pixels ? uint64_t(pixels->GetLength()) : 0, subsampled ? expected / 3 * 2 : expected, file);
    }
    uint64_t length = image.GetBufferLength();
    requirePayload(length, expected, file);
    checkAllocation(length, file);
    if (!volume) volume = allocateVolume(grid, samples, type, name);
    buffer.resize(size_t(length));
    if (!image.GetBuffer(buffer.data())) throw InputError(file + ": cannot decode the DICOM pixel data");
    std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(buffer.data()), size_t(expected));
    int64_t first = int64_t(index) * width * height;
    if (samples > 1 && image.GetPlanarConfiguration() == 1) {
      uint64_t planeBytes = expected / uint64_t(samples);
      for (int sample = 0; sample < samples; ++sample)
        decodeChannel(*volume, sample, bytes.subspan(size_t(planeBytes) * size_t(sample), size_t(planeBytes)), type,
                      hostIsBigEndian(), first);
    } else {
      decodeInterleaved(*volume, bytes, type, hostIsBigEndian(), first);
    }
    double slope = image.GetSlope(), intercept = image.GetIntercept();
    if ((slope != 1.0 || intercept != 0.0) && std::isfinite(slope) && std::isfinite(intercept)) {
      for (int channel = 0; channel < samples; ++channel) {
        auto values = volume->channel(channel).subspan(size_t(first), size_t(width * height * frames));
        for (float& value : values) value = float(double(value) * slope + intercept);
      }
      volume->metadata["dicom.rescale"] = "slope " + std::to_string(slope) + ", intercept " + std::to_string(intercept);
    }
  }
  (void)framesPerFile;
  volume->metadata["format"] = "DICOM";
  volume->metadata["space"] = "LPS";
  volume->metadata["dicom.series"] = slices.front().series;
  if (!slices.front().description.empty()) volume->metadata["dicom.description"] = slices.front().description;
  volume->metadata["dicom.files"] = std::to_string(slices.size());
  return std::move(*volume);
}

int serveDicomRequest(std::istream& request, int output) {
  std::string name, series, line;
  std::vector<std::filesystem::path> files;
  std::getline(request, name);
  std::getline(request, series);
  while (std::getline(request, line))
    if (!line.empty()) files.emplace_back(line);
  nlohmann::json header;
  Volume volume;
  try {
    volume = readDicomSeriesWithGdcm(files, name, series);
    header = dicomVolumeHeader(volume);
  } catch (const std::exception& error) {
    header = dicomFailure(error);
  }
  const std::string text = header.dump() + "\n";
  auto send = [&](const void* data, size_t size) {
    return writeAllTo(output, {static_cast<const uint8_t*>(data), size});
  };
  if (!send(text.data(), text.size())) return 1;
  if (!header.value("ok", false)) return 2;
  for (int channel = 0; channel < volume.channelCount(); ++channel)
    if (!send(volume.channel(channel).data(), volume.channel(channel).size_bytes())) return 1;
  return 0;
}

}  // namespace fathom
