#pragma once
// Every file fathom writes goes through here: an existing file is never replaced unless the user
// asked (--force), and a failed or interrupted write never leaves a half-written file in place of
// a good one (the data goes to a temporary file in the same folder, renamed over the target only
// once complete).
#include <filesystem>
#include <functional>

namespace fathom {

// Throws IoError if `path` exists and !overwrite, or its folder does not exist.
void checkWritable(const std::filesystem::path& path, bool overwrite);
// Refuses to write over the file being read (IoError), with or without --force.
void checkNotInput(const std::filesystem::path& output, const std::filesystem::path& input);

// Calls write(temporaryPath), then renames it to `path`. On any exception the temporary file is
// removed and the exception propagates.
void writeAtomically(const std::filesystem::path& path, bool overwrite,
                     const std::function<void(const std::filesystem::path& temporaryPath)>& write);

}  // namespace fathom
