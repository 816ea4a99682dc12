#pragma once
// Option groups shared by several subcommands, declared once.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "fathom/io/VolumeIO.h"

namespace fathom::app {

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

  void add(CLI::App& command);
  ReadOptions readOptions() const;  // throws ParameterError on inconsistent raw options
};

}  // namespace fathom::app
