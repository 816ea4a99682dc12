#pragma once
// DICOM series through GDCM: a folder of slices (or one file, possibly multi-frame), grouped by
// SeriesInstanceUID, sorted by ImagePositionPatient projected on the slice normal, with
// RescaleSlope/Intercept applied per slice. Spacing comes from PixelSpacing and the distance
// between slice positions, orientation from ImageOrientationPatient (patient LPS coordinates).
//
// GDCM runs in a process of its own, the helper fathom-dicom (io/gdcm/GdcmSeriesReader.h): it
// aborts on some damaged files, which would end the user's process (a server's included), and
// every process that links it spends about 30 ms loading its dictionaries at start-up, DICOM or
// not. The exchange: fathom writes the series' name, the --series choice and one file per line to
// the helper's standard input; the helper answers with one JSON line (dicomVolumeHeader or
// dicomFailure), then, on success, each channel's float32 voxels in the host's byte order.
#include <nlohmann/json_fwd.hpp>

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

// `files` may include non-DICOM files (they are skipped). `series` picks one SeriesInstanceUID (or
// its index) when there are several; otherwise several series are an InputError naming them.
// The helper is FATHOM_DICOM_HELPER when set, else fathom-dicom beside the running executable,
// else the one this library was built with.
Volume readDicomSeries(const std::vector<std::filesystem::path>& files, const std::string& name,
                       const std::string& series);

// The helper's answer line for a volume read (geometry, type, channels, metadata), and for an
// error (its kind and message, so that the error is rethrown as the same type).
nlohmann::json dicomVolumeHeader(const Volume& volume);
nlohmann::json dicomFailure(const std::exception& error);

}  // namespace fathom
