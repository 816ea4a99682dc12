#include "fathom/io/FileBytes.h"

#include <cstdio>
#include <fstream>
#include <memory>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"

namespace fathom {

uint64_t fileSizeOf(const std::filesystem::path& path) {
  std::error_code error;
  auto status = std::filesystem::status(path, error);
  // The system's own words where it has them: a symlink loop is "too many levels of symbolic
  // links", not a missing file.
  if (error && error != std::errc::no_such_file_or_directory) throw IoError(path.string() + ": " + error.message());
  if (error || !std::filesystem::exists(status)) throw IoError(path.string() + ": no such file");
  if (std::filesystem::is_directory(status)) throw IoError(path.string() + ": is a folder, expected a file");
  uint64_t size = std::filesystem::file_size(path, error);
  if (error) throw IoError(path.string() + ": cannot read its size: " + error.message());
  return size;
}

std::vector<uint8_t> readFileBytes(const std::filesystem::path& path, uint64_t offset,
                                   std::optional<uint64_t> count) {
  uint64_t size = fileSizeOf(path);
  if (offset > size)
    throw InputError(path.string() + ": truncated: data should start at byte " + std::to_string(offset) +
                     " but the file has " + std::to_string(size) + " bytes");
  uint64_t wanted = count ? *count : size - offset;
  if (wanted > size - offset)
    throw InputError(path.string() + ": truncated: expected " + std::to_string(wanted) + " bytes of data from byte " +
                     std::to_string(offset) + " but the file has only " + std::to_string(size - offset));
  checkAllocation(wanted, path.string());
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw IoError(path.string() + ": cannot open for reading");
  std::vector<uint8_t> bytes(static_cast<size_t>(wanted));
  if (offset && fseeko(file.get(), off_t(offset), SEEK_SET) != 0) throw IoError(path.string() + ": cannot seek");
  if (wanted && std::fread(bytes.data(), 1, bytes.size(), file.get()) != bytes.size())
    throw IoError(path.string() + ": read failed");
  return bytes;
}

std::filesystem::path dataFileOf(const std::filesystem::path& header, const std::string& name) {
  const std::filesystem::path named(name);
  std::filesystem::path path = named.is_absolute() ? named : header.parent_path() / named;
  if (!std::filesystem::exists(path)) throw IoError(header.string() + ": data file " + path.string() + " does not exist");
  return path;
}

std::vector<uint8_t> readFilePrefix(const std::filesystem::path& path, size_t maxBytes) {
  uint64_t size = fileSizeOf(path);
  return readFileBytes(path, 0, std::min<uint64_t>(size, maxBytes));
}

}  // namespace fathom
