// TIFF stack with ImageJ hyperstack metadata (so Fiji opens it with its spacing and channels):
// float32 pages, channel fastest (ImageJ's czt order), XResolution/YResolution = pixels per unit,
// spacing= for z, deflate-compressed unless asked not to; BigTIFF beyond 4 GiB.
#include <cerrno>
#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/TiffHandle.h"
#include "fathom/io/VolumeWriters.h"
#include "fathom/volume/Statistics.h"

namespace fathom {

void writeTiffStack(const Volume& volume, const std::filesystem::path& target, int level) {
  const bool compress = level > 0;
  const Grid& grid = volume.grid();
  const int channels = volume.channelCount();
  const uint64_t plane = uint64_t(grid.dims.x) * uint64_t(grid.dims.y);
  const bool big = plane * uint64_t(grid.dims.z) * uint64_t(channels) * 4 > (uint64_t(1) << 32) - (uint64_t(1) << 26);
  TiffHandle handle(target, big ? "w8" : "w");
  TIFF* tiff = handle.get();

  double minimum = INFINITY, maximum = -INFINITY;
  for (int channel = 0; channel < channels; ++channel) {
    Statistics stats = computeStatistics(volume.channel(channel), {});
    minimum = std::min(minimum, stats.min);
    maximum = std::max(maximum, stats.max);
  }
  std::string unit = grid.unit == "µm" ? "micron" : grid.unit;
  std::string description = "ImageJ=1.11a\nimages=" + std::to_string(grid.dims.z * channels) + "\n";
  if (channels > 1) description += "channels=" + std::to_string(channels) + "\n";
  description += "slices=" + std::to_string(grid.dims.z) + "\n";
  if (channels > 1) description += "hyperstack=true\nmode=grayscale\n";
  if (!unit.empty()) description += "unit=" + unit + "\n";
  description += "spacing=";
  description += exactNumber(grid.spacing.z);
  description += "\nloop=false\n";
  if (std::isfinite(minimum) && std::isfinite(maximum))
    description += "min=" + joinNumbers({minimum}, "") + "\nmax=" + joinNumbers({maximum}, "") + "\n";

  for (int64_t z = 0; z < grid.dims.z; ++z)
    for (int channel = 0; channel < channels; ++channel) {
      TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, uint32_t(grid.dims.x));
      TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, uint32_t(grid.dims.y));
      TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, 32);
      TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP);
      TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, 1);
      TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
      TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
      TIFFSetField(tiff, TIFFTAG_COMPRESSION, compress ? COMPRESSION_ADOBE_DEFLATE : COMPRESSION_NONE);
      if (compress) TIFFSetField(tiff, TIFFTAG_ZIPQUALITY, level);
      TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(tiff, 0));
      TIFFSetField(tiff, TIFFTAG_XRESOLUTION, float(1.0 / grid.spacing.x));
      TIFFSetField(tiff, TIFFTAG_YRESOLUTION, float(1.0 / grid.spacing.y));
      TIFFSetField(tiff, TIFFTAG_RESOLUTIONUNIT, RESUNIT_NONE);
      if (z == 0 && channel == 0) TIFFSetField(tiff, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
      if (grid.dims.z * channels > 1) {
        TIFFSetField(tiff, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
        TIFFSetField(tiff, TIFFTAG_PAGENUMBER, uint16_t(std::min<int64_t>(z * channels + channel, 65535)),
                     uint16_t(std::min<int64_t>(grid.dims.z * channels, 65535)));
      }
      const float* source = volume.channel(channel).data() + z * int64_t(plane);
      // libtiff's own message says only "Write error"; errno says why (a full disk).
      auto failure = [&](const char* what) {
        const int error = errno;
        return IoError(handle.describeFailure(what) + (error ? ": " + systemReason(error) : std::string()));
      };
      errno = 0;
      for (int64_t y = 0; y < grid.dims.y; ++y)
        if (TIFFWriteScanline(tiff, const_cast<float*>(source + y * grid.dims.x), uint32_t(y), 0) < 0)
          throw failure("cannot write TIFF row");
      if (!TIFFWriteDirectory(tiff)) throw failure("cannot write TIFF page");
    }
}

}  // namespace fathom
