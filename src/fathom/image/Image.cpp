#include "fathom/image/Image.h"

#include <png.h>
#include <jpeglib.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"

namespace fathom {

Image::Image(int width, int height, uint32_t fillRgba) : width(width), height(height) {
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    throw ParameterError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " is out of range (1..65536 per side)");
  rgba.resize(size_t(width) * size_t(height) * 4);
  const uint8_t fill[4] = {uint8_t(fillRgba >> 24), uint8_t(fillRgba >> 16), uint8_t(fillRgba >> 8), uint8_t(fillRgba)};
  for (size_t index = 0; index < rgba.size(); index += 4) std::memcpy(&rgba[index], fill, 4);
}

std::vector<uint8_t> encodePng(const Image& image) {
  png_image header;
  std::memset(&header, 0, sizeof header);
  header.version = PNG_IMAGE_VERSION;
  header.width = png_uint_32(image.width);
  header.height = png_uint_32(image.height);
  header.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&header, nullptr, &size, 0, image.rgba.data(), 0, nullptr))
    throw Error(std::string("PNG encoding failed: ") + header.message);
  std::vector<uint8_t> bytes(size);
  if (!png_image_write_to_memory(&header, bytes.data(), &size, 0, image.rgba.data(), 0, nullptr))
    throw Error(std::string("PNG encoding failed: ") + header.message);
  bytes.resize(size);
  return bytes;
}

std::vector<uint8_t> encodeJpeg(const Image& image, int quality) {
  jpeg_compress_struct compressor;
  jpeg_error_mgr errors;
  compressor.err = jpeg_std_error(&errors);
  // libjpeg's default error handler exits the process; raise an exception instead.
  errors.error_exit = [](j_common_ptr info) {
    char message[JMSG_LENGTH_MAX];
    (*info->err->format_message)(info, message);
    throw Error(std::string("JPEG encoding failed: ") + message);
  };
  jpeg_create_compress(&compressor);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  std::vector<uint8_t> bytes;
  try {
    jpeg_mem_dest(&compressor, &buffer, &size);
    compressor.image_width = JDIMENSION(image.width);
    compressor.image_height = JDIMENSION(image.height);
    compressor.input_components = 4;
    compressor.in_color_space = JCS_EXT_RGBA;
    jpeg_set_defaults(&compressor);
    jpeg_set_quality(&compressor, quality, TRUE);
    jpeg_start_compress(&compressor, TRUE);
    while (compressor.next_scanline < compressor.image_height) {
      JSAMPROW row = const_cast<JSAMPROW>(image.pixel(0, int(compressor.next_scanline)));
      jpeg_write_scanlines(&compressor, &row, 1);
    }
    jpeg_finish_compress(&compressor);
    bytes.assign(buffer, buffer + size);
  } catch (...) {
    jpeg_destroy_compress(&compressor);
    std::free(buffer);
    throw;
  }
  jpeg_destroy_compress(&compressor);
  std::free(buffer);
  return bytes;
}

namespace {
void writeBytes(const std::vector<uint8_t>& bytes, const std::filesystem::path& path, bool overwrite) {
  writeAtomically(path, overwrite, [&](const std::filesystem::path& temporary) {
    writeFile(temporary, path, {bytes});
  });
}
}  // namespace

void writePng(const Image& image, const std::filesystem::path& path, bool overwrite) {
  writeBytes(encodePng(image), path, overwrite);
}

void writeJpeg(const Image& image, const std::filesystem::path& path, bool overwrite, int quality) {
  writeBytes(encodeJpeg(image, quality), path, overwrite);
}

namespace {
std::string lowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}
}  // namespace

void checkImageExtension(const std::filesystem::path& path) {
  const std::string extension = lowerExtension(path);
  if (extension != ".png" && extension != ".jpg" && extension != ".jpeg")
    throw ParameterError(path.string() + ": images are written as .png or .jpg (" +
                         (extension.empty() ? std::string("no extension") : "not " + extension) + ")");
}

void writeImage(const Image& image, const std::filesystem::path& path, bool overwrite, int jpegQuality) {
  checkImageExtension(path);
  if (lowerExtension(path) == ".png") writePng(image, path, overwrite);
  else writeJpeg(image, path, overwrite, jpegQuality);
}

Image readPng(const std::filesystem::path& path) {
  png_image header;
  std::memset(&header, 0, sizeof header);
  header.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&header, path.c_str()))
    throw InputError(path.string() + ": not a readable PNG: " + header.message);
  header.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = int(header.width);
  image.height = int(header.height);
  image.rgba.resize(PNG_IMAGE_SIZE(header));
  if (!png_image_finish_read(&header, nullptr, image.rgba.data(), 0, nullptr))
    throw InputError(path.string() + ": PNG decoding failed: " + header.message);
  return image;
}

}  // namespace fathom
