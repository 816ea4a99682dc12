#pragma once
// The DICOM reader inside its own process (fathom-dicom): GDCM reads the slices there, so that
// an abort on a damaged file ends that process, not the user's, and so that GDCM's dictionaries
// (about 30 ms of start-up in every process that links GDCM) load only when a DICOM file is read.
// Built into the fathom_gdcm library, which only fathom-dicom and the DICOM fuzz target link.
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

// readDicomSeries (fathom/io/DicomReader.h) in this process.
Volume readDicomSeriesWithGdcm(const std::vector<std::filesystem::path>& files, const std::string& name,
                               const std::string& series);

// The helper's side of the exchange DicomReader.h describes: reads the request from `request`,
// writes the answer to the file descriptor `output`; returns the process's exit status.
int serveDicomRequest(std::istream& request, int output);

}  // namespace fathom
