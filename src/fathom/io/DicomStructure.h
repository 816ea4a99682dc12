#pragma once
// A walk over a DICOM file's data elements that checks every length against the bytes really
// there, before GDCM reads the file. Debian's GDCM is built with assertions, and a truncated file
// makes it abort the whole process (exit 134) instead of failing the read; the walk finds the same
// damage and says where it is.
#include <filesystem>
#include <string>

namespace fathom {

struct DicomStructure {
  enum class Verdict {
    Sound,     // every element, sequence and item fits in the file: safe to hand to GDCM
    NotDicom,  // no "DICM" marker and not a bare data set either (a licence file beside slices)
    Damaged,   // a DICOM file whose structure is broken; `problem` says where
  };
  Verdict verdict = Verdict::NotDicom;
  std::string problem;  // "data element (0028,0010) at byte 812 claims 2 bytes, 1 remain"
};

// Reads only element headers (values are skipped), so a multi-frame file of gigabytes costs a
// few reads. Deflated transfer syntaxes are checked up to their compressed data set.
DicomStructure checkDicomStructure(const std::filesystem::path& path);

}  // namespace fathom
