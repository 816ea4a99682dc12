#pragma once
// An open libtiff handle whose error and warning messages are collected, not printed: libtiff's
// default handlers write to stderr, and a failing read must become one exception naming the file.
// Internal to io/.
#include <tiffio.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace fathom {

class TiffHandle {
 public:
  // Opens `path` in `mode` ("r", "w", "w8" for BigTIFF); throws IoError/InputError naming it.
  TiffHandle(const std::filesystem::path& path, const char* mode);
  // Reads a TIFF held in memory (the bytes must outlive the handle).
  TiffHandle(std::span<const uint8_t> bytes, const std::string& name);
  ~TiffHandle();
  TiffHandle(const TiffHandle&) = delete;
  TiffHandle& operator=(const TiffHandle&) = delete;

  TIFF* get() const { return tiff_; }
  const std::string& name() const { return name_; }
  // Total size of the underlying file or buffer (0 when writing).
  uint64_t sourceBytes() const { return sourceBytes_; }
  // "<name>: <what>: <libtiff's first error>" — for exceptions after a failed call.
  std::string describeFailure(const std::string& what) const;
  const std::string& warnings() const { return warnings_; }
  bool hasErrors() const { return !errors_.empty(); }
  void clearErrors() { errors_.clear(); }

 private:
  static int onError(TIFF*, void* self, const char* module, const char* format, va_list arguments);
  static int onWarning(TIFF*, void* self, const char* module, const char* format, va_list arguments);
  void openWith(const char* mode, const std::filesystem::path* path);

  TIFF* tiff_ = nullptr;
  std::string name_;
  std::string errors_;
  std::string warnings_;
  uint64_t sourceBytes_ = 0;
  // In-memory source.
  std::span<const uint8_t> memory_;
  uint64_t memoryPosition_ = 0;
  friend struct TiffMemoryIo;
};

}  // namespace fathom
