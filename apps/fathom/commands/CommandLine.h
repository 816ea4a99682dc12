#pragma once
// Option groups shared by several subcommands, declared once.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "fathom/io/VolumeIO.h"

namespace fathom::app {

// A listing subcommand (`fathom ops`, `formats`, `settings`): text by default, --json or
// --markdown (the docs' generated reference). Each printer writes to std::cout.
struct CatalogPrinters {
  std::function<void()> text, json, markdown;
};
void addCatalogCommand(CLI::App& app, std::function<int()>& action, const std::string& name, const std::string& help,
                       CatalogPrinters printers);

// --format, and for raw files --dims X,Y,Z --type T --spacing a,b,c --endian little|big
// --header-bytes N --channels C. Call finish() after parsing to fill ReadOptions.
struct InputOptions {
  std::string path;
  std::string format;
  std::vector<int64_t> dims;
  std::string type;
  std::vector<double> spacing;
  std::string endian = "little";
  uint64_t headerBytes = 0;
  int channels = 1;
  std::string series;  // DICOM folders with several series
  int level = 0;       // OME-Zarr pyramid level

  void add(CLI::App& command);
  ReadOptions readOptions() const;  // throws ParameterError on inconsistent raw options
  // readVolume with these options; what the reader repaired in the file (its "repaired"
  // metadata) is printed as one warning line on stderr.
  Volume read() const;
};

// --compress none|fast|best (the commands check the choice) as the writers' compression.
WriteOptions::Compression compressionFromFlag(const std::string& flag);


}  // namespace fathom::app
