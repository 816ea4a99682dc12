#include "fathom/io/TiffHandle.h"

#include <cstdarg>
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"

namespace fathom {

struct TiffMemoryIo {
  static TiffHandle& self(thandle_t handle) { return *static_cast<TiffHandle*>(handle); }
  static tmsize_t read(thandle_t handle, void* buffer, tmsize_t size) {
    TiffHandle& h = self(handle);
    if (size <= 0 || h.memoryPosition_ >= h.memory_.size()) return 0;
    uint64_t count = std::min<uint64_t>(uint64_t(size), h.memory_.size() - h.memoryPosition_);
    std::memcpy(buffer, h.memory_.data() + h.memoryPosition_, size_t(count));
    h.memoryPosition_ += count;
    return tmsize_t(count);
  }
  static tmsize_t write(thandle_t, void*, tmsize_t) { return 0; }
  static toff_t seek(thandle_t handle, toff_t offset, int whence) {
    TiffHandle& h = self(handle);
    uint64_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? h.memoryPosition_ : h.memory_.size();
    uint64_t target = base + offset;
    if (target < base) return toff_t(-1);
    h.memoryPosition_ = target;
    return target;
  }
  static int close(thandle_t) { return 0; }
  static toff_t size(thandle_t handle) { return self(handle).memory_.size(); }
  static int map(thandle_t handle, void** base, toff_t* size) {
    TiffHandle& h = self(handle);
    *base = const_cast<uint8_t*>(h.memory_.data());
    *size = h.memory_.size();
    return 1;
  }
  static void unmap(thandle_t, void*, toff_t) {}
};

int TiffHandle::onError(TIFF*, void* self, const char* module, const char* format, va_list arguments) {
  auto* handle = static_cast<TiffHandle*>(self);
  char message[512];
  std::vsnprintf(message, sizeof message, format, arguments);
  if (handle->errors_.size() < 2000) {
    if (!handle->errors_.empty()) handle->errors_ += "; ";
    handle->errors_ += message;
  }
  (void)module;
  return 1;  // handled: libtiff must not print it
}

int TiffHandle::onWarning(TIFF*, void* self, const char* module, const char* format, va_list arguments) {
  auto* handle = static_cast<TiffHandle*>(self);
  char message[512];
  std::vsnprintf(message, sizeof message, format, arguments);
  if (handle->warnings_.size() < 2000) {
    if (!handle->warnings_.empty()) handle->warnings_ += "; ";
    handle->warnings_ += message;
  }
  (void)module;
  return 1;
}

void TiffHandle::openWith(const char* mode, const std::filesystem::path* path) {
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(options, &TiffHandle::onError, this);
  TIFFOpenOptionsSetWarningHandlerExtR(options, &TiffHandle::onWarning, this);
  // Caps libtiff's own buffers (strips, tiles, tag arrays) so a lying header cannot make it
  // allocate more than the memory there is.
  uint64_t available = availableMemoryBytes();
  uint64_t cap = available ? std::min<uint64_t>(available / 2, uint64_t(1) << 32) : uint64_t(1) << 31;
  TIFFOpenOptionsSetMaxSingleMemAlloc(options, tmsize_t(cap));
  if (path) {
    tiff_ = TIFFOpenExt(path->c_str(), mode, options);
  } else {
    tiff_ = TIFFClientOpenExt(name_.c_str(), mode, this, &TiffMemoryIo::read, &TiffMemoryIo::write, &TiffMemoryIo::seek,
                              &TiffMemoryIo::close, &TiffMemoryIo::size, &TiffMemoryIo::map, &TiffMemoryIo::unmap,
                              options);
  }
  TIFFOpenOptionsFree(options);
}

TiffHandle::TiffHandle(const std::filesystem::path& path, const char* mode) : name_(path.string()) {
  if (mode[0] == 'r') {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) throw IoError(name_ + ": no such file");
    sourceBytes_ = std::filesystem::file_size(path, error);
  }
  openWith(mode, &path);
  if (!tiff_) {
    if (mode[0] == 'r') throw InputError(describeFailure("not a readable TIFF file"));
    throw IoError(describeFailure("cannot create the TIFF file"));
  }
}

TiffHandle::TiffHandle(std::span<const uint8_t> bytes, const std::string& name)
    : name_(name), sourceBytes_(bytes.size()), memory_(bytes) {
  openWith("r", nullptr);
  if (!tiff_) throw InputError(describeFailure("not a readable TIFF file"));
}

TiffHandle::~TiffHandle() {
  if (tiff_) TIFFClose(tiff_);
}

std::string TiffHandle::describeFailure(const std::string& what) const {
  std::string message = name_ + ": " + what;
  if (!errors_.empty()) message += " (" + errors_ + ")";
  return message;
}

}  // namespace fathom
