#pragma once
// OME-Zarr (NGFF v0.4 on Zarr v2, v0.5 on Zarr v3): a folder holding a multiscale image, the format napari,
// Neuroglancer and Fiji's MoBIE read. No C++ Zarr library is packaged in Debian, so this is a small
// reader over nlohmann-json, zlib, c-blosc and zstd. One pyramid level is read whole into memory
// (ReadOptions::level; 0 is full resolution); time beyond the first frame is left out.
#include <filesystem>

#include "fathom/io/VolumeIO.h"

namespace fathom {

// True when `folder` is a Zarr group or array (.zgroup, .zattrs, .zarray, zarr.json).
bool isZarrStore(const std::filesystem::path& folder);

// The image of the store: its multiscales group, or the first image of a bioformats2raw layout.
Volume readOmeZarr(const std::filesystem::path& store, const ReadOptions& options);

}  // namespace fathom
