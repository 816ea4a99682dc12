// fathom-dicom: the process in which GDCM reads DICOM files for fathom (see
// fathom/io/DicomReader.h for why and for the exchange). Not meant to be run by hand.
#include <unistd.h>

#include <iostream>

#include "fathom/io/gdcm/GdcmSeriesReader.h"

int main() { return fathom::serveDicomRequest(std::cin, STDOUT_FILENO); }
