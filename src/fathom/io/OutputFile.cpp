#include "fathom/io/OutputFile.h"

#include <unistd.h>

#include <random>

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
    throw;
  }
}

}  // namespace fathom
