// The DICOM reader's helper process: whatever becomes of it, the user's process gets one clear
// error naming the file -- a helper that aborts (as GDCM does on some damaged files), one that
// answers nonsense, one that cannot be started.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "IoTestSupport.h"
#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/io/DicomReader.h"

namespace fathom {
namespace {

// Runs readDicomSeries with FATHOM_DICOM_HELPER set to a shell script of `body`, and returns the
// InputError's message (or fails).
std::string errorWithHelper(const std::string& body) {
  auto folder = test::temporaryDirectory("dicom-helper");
  auto script = folder / "helper.sh";
  test::writeText(script, "#!/bin/sh\n" + body + "\n");
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  test::writeText(folder / "a.dcm", "not read by the fake helper");
  ::setenv("FATHOM_DICOM_HELPER", script.c_str(), 1);
  std::string message;
  try {
    readDicomSeries({folder / "a.dcm"}, "series-name", "");
    ADD_FAILURE() << "the helper's failure was not reported";
  } catch (const InputError& error) {
    message = error.what();
  }
  ::unsetenv("FATHOM_DICOM_HELPER");
  return message;
}

TEST(DicomHelper, AnAbortIsAnErrorNamingTheSeries) {
  std::string message = errorWithHelper("cat > /dev/null; kill -ABRT $$");
  EXPECT_NE(message.find("series-name: the DICOM library (GDCM) stopped while reading it (Aborted)"), std::string::npos)
      << message;
}

TEST(DicomHelper, AnAnswerThatIsNotOneIsAnError) {
  EXPECT_NE(errorWithHelper("cat > /dev/null; echo garbage; exit 0").find("series-name: the DICOM reader ended"),
            std::string::npos);
  // Dying before reading the request: the request's write meets a closed pipe (no SIGPIPE).
  EXPECT_NE(errorWithHelper("exit 3").find("exit status 3"), std::string::npos);
  // A header promising more voxels than follow.
  EXPECT_NE(errorWithHelper("cat > /dev/null; echo '{\"ok\":true,\"dims\":[4,4,4],\"spacing\":[1,1,1],\"origin\":[0,0,0],"
                            "\"direction\":[1,0,0,0,1,0,0,0,1],\"unit\":\"mm\",\"channels\":1,\"type\":\"u16\","
                            "\"metadata\":{}}'; printf 'short'")
                .find("series-name: the DICOM reader ended"),
            std::string::npos);
}

TEST(DicomHelper, ItsRefusalKeepsItsType) {
  std::string message = errorWithHelper("cat > /dev/null; echo '{\"ok\":false,\"kind\":\"input\",\"message\":\"a.dcm: damaged\"}'; exit 2");
  EXPECT_EQ(message, "a.dcm: damaged");
}

TEST(DicomHelper, AHelperThatCannotBeStartedIsAnIoError) {
  ::setenv("FATHOM_DICOM_HELPER", "/nonexistent/fathom-dicom", 1);
  EXPECT_THROW(readDicomSeries({"/nonexistent/a.dcm"}, "x", ""), IoError);
  ::unsetenv("FATHOM_DICOM_HELPER");
}

}  // namespace
}  // namespace fathom
