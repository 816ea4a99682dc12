#pragma once
// Every file fathom writes goes through here: an existing file is never replaced unless the user
// asked (--force), and a failed or interrupted write never leaves a half-written file in place of
// a good one (the data goes to a temporary file in the same folder, renamed over the target only
// once complete).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

namespace fathom {

// Throws IoError if `path` exists and !overwrite, or its folder does not exist.
void checkWritable(const std::filesystem::path& path, bool overwrite);
// Refuses to write over the file being read (IoError), with or without --force.
void checkNotInput(const std::filesystem::path& output, const std::filesystem::path& input);

// Writes all of `bytes` to an open descriptor (a file, a pipe), retrying interrupted writes;
// false, with errno set, when it refuses.
bool writeAllTo(int descriptor, std::span<const uint8_t> bytes);

// A file written piece by piece, so that a volume is written from its own memory or in pieces of
// a reused buffer instead of as one volume-sized copy. Errors throw IoError naming `shownAs` --
// the name the user gave, not the temporary's -- with the system's reason ("no space left on the
// device"). close() reports what the file system reports only then; the destructor closes
// without a word (an exception is already on its way).
class FileSink {
 public:
  FileSink(const std::filesystem::path& file, const std::filesystem::path& shownAs);
  ~FileSink();
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  void write(std::span<const uint8_t> bytes);
  void write(std::string_view text);
  void close();
  uint64_t bytesWritten() const { return written_; }

 private:
  std::filesystem::path shownAs_;
  int descriptor_ = -1;
  uint64_t written_ = 0;
};

// Writes the pieces one after another into `file` (created or truncated). A failure throws
// IoError naming `shownAs` -- the name the user gave, not the temporary's -- with the system's
// reason ("no space left on the device").
void writeFile(const std::filesystem::path& file, const std::filesystem::path& shownAs,
               std::initializer_list<std::span<const uint8_t>> pieces);
void writeFile(const std::filesystem::path& file, const std::filesystem::path& shownAs, std::string_view text);

// The reason for a system error code in the user's words ("no space left on the device").
std::string systemReason(int error);

// Calls write(temporaryPath), then renames it to `path`. On any exception the temporary file is
// removed and the exception propagates; a message that names the temporary names `path` instead,
// since the temporary no longer exists and the user never chose its name.
void writeAtomically(const std::filesystem::path& path, bool overwrite,
                     const std::function<void(const std::filesystem::path& temporaryPath)>& write);

// writeAtomically for outputs that are folders (a Zarr store): written into a hidden folder beside
// `path`, then renamed into place. An existing folder is replaced only with `overwrite` and only
// when `replaceable` says it is one of the kind being written (a Zarr store, never a folder of
// the user's other files); the old one is removed only once the new one is in place.
void writeFolderAtomically(const std::filesystem::path& path, bool overwrite,
                           const std::function<bool(const std::filesystem::path&)>& replaceable,
                           const std::function<void(const std::filesystem::path& temporaryFolder)>& write);

}  // namespace fathom
