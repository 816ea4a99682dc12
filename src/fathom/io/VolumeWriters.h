#pragma once
// The format writers behind writeVolume. Each writes float32 values (the processing type) with
// the volume's geometry, into the temporary file writeAtomically hands it. Internal to io/.
#include <filesystem>

#include "fathom/io/VolumeIO.h"
#include "fathom/io/VoxelEncoding.h"

namespace fathom {

// `progress` (may be empty) is called with the fraction written so far.
void writeNrrd(const Volume& volume, const std::filesystem::path& target, const std::filesystem::path& finalPath,
               int level, const ProgressReport& progress);
void writeMetaImage(const Volume& volume, const std::filesystem::path& target, const std::filesystem::path& finalPath,
                    int level, bool overwrite, const ProgressReport& progress);
void writeNifti(const Volume& volume, const std::filesystem::path& target, int level, const ProgressReport& progress);
void writeTiffStack(const Volume& volume, const std::filesystem::path& target, int level);

// The deflate level of WriteOptions::compression (0: none).
int deflateLevel(WriteOptions::Compression compression);

// "%.17g" for doubles: enough digits to read back the same value.
std::string exactNumber(double value);
// exactNumber of each value, separated by `separator`.
std::string joinNumbers(std::initializer_list<double> values, const char* separator);

}  // namespace fathom
