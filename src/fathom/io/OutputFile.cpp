#include "fathom/io/OutputFile.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <utility>

#include "fathom/core/Error.h"

namespace fathom {

void checkWritable(const std::filesystem::path& path, bool overwrite) {
  std::error_code error;
  // What is there decides the message: a folder or a device is never replaced, even with
  // --force (a device node would become a file); a file only with --force.
  const auto status = std::filesystem::symlink_status(path, error);
  if (std::filesystem::is_directory(std::filesystem::status(path, error)))
    throw IoError(path.string() + ": is a folder; give a file name to write");
  if (std::filesystem::exists(status)) {
    const auto target = std::filesystem::status(path, error);
    if (std::filesystem::exists(target) && !std::filesystem::is_regular_file(target))
      throw IoError(path.string() + ": is not a regular file (a device, FIFO or socket); fathom replaces only files");
    if (!overwrite) throw IoError(path.string() + ": file exists (use --force to replace it)");
  }
  auto parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, error))
    throw IoError(path.string() + ": folder " + parent.string() + " does not exist");
}

void checkNotInput(const std::filesystem::path& output, const std::filesystem::path& input) {
  std::error_code error;
  if (std::filesystem::exists(output, error) && std::filesystem::equivalent(output, input, error))
    throw IoError(output.string() + ": is the input file; write the result under another name");
}

std::string systemReason(int error) {
  if (error == ENOSPC) return "no space left on the device";
  if (error == EDQUOT) return "disk quota exceeded";
  return std::strerror(error);
}

namespace {

// The same exception type with every mention of the temporary replaced by the user's name.
[[noreturn]] void rethrowNaming(const std::filesystem::path& temporary, const std::filesystem::path& path) {
  auto renamed = [&](const std::exception& error) {
    std::string message = error.what();
    const std::string hidden = temporary.string();
    for (size_t at = message.find(hidden); at != std::string::npos; at = message.find(hidden, at + 1))
      message.replace(at, hidden.size(), path.string());
    return message;
  };
  try {
    throw;
  } catch (const IoError& error) {
    throw IoError(renamed(error));
  } catch (const InputError& error) {
    throw InputError(renamed(error));
  }
}

}  // namespace

FileSink::FileSink(const std::filesystem::path& file, const std::filesystem::path& shownAs) : shownAs_(shownAs) {
  descriptor_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (descriptor_ < 0) throw IoError(shownAs_.string() + ": cannot open for writing: " + systemReason(errno));
}

FileSink::~FileSink() {
  if (descriptor_ >= 0) ::close(descriptor_);
}

bool writeAllTo(int descriptor, std::span<const uint8_t> bytes) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(descriptor, bytes.data(), bytes.size());
    if (written < 0 && errno == EINTR) continue;
    if (written == 0) errno = ENOSPC;
    if (written <= 0) return false;
    bytes = bytes.subspan(size_t(written));
  }
  return true;
}

void FileSink::write(std::span<const uint8_t> bytes) {
  if (descriptor_ < 0) throw Error(shownAs_.string() + ": written after it was closed");
  if (!writeAllTo(descriptor_, bytes)) throw IoError(shownAs_.string() + ": write failed: " + systemReason(errno));
  written_ += bytes.size();
}

void FileSink::write(std::string_view text) {
  write(std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

void FileSink::close() {
  const int descriptor = std::exchange(descriptor_, -1);
  // Network and some local file systems report a full disk only when the file is closed.
  if (descriptor >= 0 && ::close(descriptor) != 0)
    throw IoError(shownAs_.string() + ": write failed: " + systemReason(errno));
}

void writeFile(const std::filesystem::path& file, const std::filesystem::path& shownAs,
               std::initializer_list<std::span<const uint8_t>> pieces) {
  FileSink sink(file, shownAs);
  for (std::span<const uint8_t> piece : pieces) sink.write(piece);
  sink.close();
}

void writeFile(const std::filesystem::path& file, const std::filesystem::path& shownAs, std::string_view text) {
  writeFile(file, shownAs, {std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size())});
}

void writeAtomically(const std::filesystem::path& path, bool overwrite,
                     const std::function<void(const std::filesystem::path&)>& write) {
  checkWritable(path, overwrite);
  // The temporary keeps the target's extension(s), since some writers choose codecs by name.
  std::string hiddenName = ".fathom-partial-" + std::to_string(getpid()) + "-" +
                           std::to_string(std::random_device{}() % 100000) + "-";
  hiddenName += path.filename().string();
  auto temporary = path;
  temporary.replace_filename(hiddenName);
  try {
    write(temporary);
    std::error_code error;
    // Re-check: the target may have appeared while we were writing.
    if (!overwrite && std::filesystem::exists(path, error))
      throw IoError(path.string() + ": file appeared while writing (use --force to replace it)");
    std::filesystem::rename(temporary, path, error);
    if (error) throw IoError(path.string() + ": cannot rename the finished file into place: " + error.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    rethrowNaming(temporary, path);
  }
}

void writeFolderAtomically(const std::filesystem::path& path, bool overwrite,
                           const std::function<bool(const std::filesystem::path&)>& replaceable,
                           const std::function<void(const std::filesystem::path&)>& write) {
  std::error_code error;
  const bool exists = std::filesystem::exists(std::filesystem::symlink_status(path, error));
  if (exists) {
    if (!overwrite) throw IoError(path.string() + ": exists (use --force to replace it)");
    if (!std::filesystem::is_directory(std::filesystem::symlink_status(path, error)) || !replaceable(path))
      throw IoError(path.string() + ": exists and is not a store of this format; fathom replaces only those");
  }
  auto parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, error))
    throw IoError(path.string() + ": folder " + parent.string() + " does not exist");
  const std::string stem = ".fathom-partial-" + std::to_string(getpid()) + "-" + std::to_string(std::random_device{}() % 100000) + "-";
  auto temporary = path;
  temporary.replace_filename(stem + path.filename().string());
  try {
    std::filesystem::create_directory(temporary);
    write(temporary);
    if (exists) {
      auto old = path;
      old.replace_filename(stem + "old-" + path.filename().string());
      std::filesystem::rename(path, old);
      std::filesystem::rename(temporary, path);
      std::filesystem::remove_all(old, error);
    } else {
      if (std::filesystem::exists(path, error))
        throw IoError(path.string() + ": appeared while writing (use --force to replace it)");
      std::filesystem::rename(temporary, path);
    }
  } catch (const std::filesystem::filesystem_error& failure) {
    std::filesystem::remove_all(temporary, error);
    throw IoError(path.string() + ": " + failure.code().message());
  } catch (...) {
    std::filesystem::remove_all(temporary, error);
    rethrowNaming(temporary, path);
  }
}

}  // namespace fathom
