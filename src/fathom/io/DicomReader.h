#pragma once
// DICOM series through GDCM: a folder of slices (or one file, possibly multi-frame), grouped by
// SeriesInstanceUID, sorted by ImagePositionPatient projected on the slice normal, with
// RescaleSlope/Intercept applied per slice. Spacing comes from PixelSpacing and the distance
// between slice positions, orientation from ImageOrientationPatient (patient LPS coordinates).
#include <filesystem>
#include <string>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

// `files` may include non-DICOM files (they are skipped). `series` picks one SeriesInstanceUID (or
// its index) when there are several; otherwise several series are an InputError naming them.
Volume readDicomSeries(const std::vector<std::filesystem::path>& files, const std::string& name,
                       const std::string& series);

}  // namespace fathom
