#pragma once
// Reading whole files or byte ranges, with the size checked against the file before anything is
// allocated, and errors that name the file.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fathom {

// Size of a regular file; throws IoError when it is missing or not a regular file.
uint64_t fileSizeOf(const std::filesystem::path& path);

// `count` bytes from `offset` (all the rest when count is empty). Throws InputError naming the file
// when the file is shorter than asked (truncated), IoError when it cannot be read.
std::vector<uint8_t> readFileBytes(const std::filesystem::path& path, uint64_t offset = 0,
                                   std::optional<uint64_t> count = std::nullopt);

// A data file a header names (NRRD's data file, MetaImage's ElementDataFile): as given when
// absolute, else beside the header. IoError naming the header when it does not exist.
std::filesystem::path dataFileOf(const std::filesystem::path& header, const std::string& name);

// At most the first `maxBytes` bytes (for magic numbers and text headers).
std::vector<uint8_t> readFilePrefix(const std::filesystem::path& path, size_t maxBytes);

}  // namespace fathom
