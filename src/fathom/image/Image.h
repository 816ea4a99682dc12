#pragma once
// An 8-bit RGBA picture (rendered frames, slices, plots) and its encoders.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace fathom {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // row-major, top row first, 4 bytes per pixel

  Image() = default;
  Image(int width, int height, uint32_t fillRgba = 0x000000ff);
  uint8_t* pixel(int x, int y) { return rgba.data() + (size_t(y) * size_t(width) + size_t(x)) * 4; }
  const uint8_t* pixel(int x, int y) const { return rgba.data() + (size_t(y) * size_t(width) + size_t(x)) * 4; }
};

// Both refuse to replace an existing file unless `overwrite` (IoError), and write atomically.
void writePng(const Image& image, const std::filesystem::path& path, bool overwrite);
void writeJpeg(const Image& image, const std::filesystem::path& path, bool overwrite, int quality = 90);
// PNG or JPEG by the extension (.png, .jpg, .jpeg, any case). checkImageExtension throws
// ParameterError naming the file for any other extension, so a command refuses `out.bmp` before
// it computes anything, instead of writing PNG bytes under that name.
void checkImageExtension(const std::filesystem::path& path);
void writeImage(const Image& image, const std::filesystem::path& path, bool overwrite, int jpegQuality = 90);
// Encodes to memory (for the later browser UI and for tests).
std::vector<uint8_t> encodePng(const Image& image);
std::vector<uint8_t> encodeJpeg(const Image& image, int quality = 90);
// Reads an 8-bit PNG back (tests, baselines).
Image readPng(const std::filesystem::path& path);

}  // namespace fathom
