// Inputs a user gives by mistake, beside the volume: a transfer-function document that is not
// one (a folder, a FIFO, a number beyond double, JSON followed by garbage) and an image name fathom
// cannot write. Each is refused with exit 2 and one line naming the file, before any work, and
// nothing is written.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <fstream>

#include "TestData.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

struct Workspace {
  std::filesystem::path directory = test::temporaryDirectory("bad-document");
  std::filesystem::path volume = directory / "in.nrrd";
  Workspace() {
    writeVolume(test::makeVolume({8, 8, 8}, [](int64_t x, int64_t, int64_t) { return double(x); }), volume);
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(directory / name) << text;
    return directory / name;
  }
};

void expectRefused(const std::string& arguments, const std::string& named, const std::string& words) {
  std::string err;
  EXPECT_EQ(test::runFathom(arguments, nullptr, &err), 2) << arguments;
  EXPECT_NE(err.find(named), std::string::npos) << err;
  EXPECT_NE(err.find(words), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST(BadDocumentCli, DocumentsThatAreNotDocumentsAreRefused) {
  Workspace space;
  const std::string render = "render " + quoted(space.volume) + " --size 8x8 -o " + quoted(space.directory / "out.png");
  expectRefused(render + " --tf " + quoted(space.write("huge.json", R"({"fathom": 1, "steps": [{"op": "gaussian", "sigma": 1e400}]})")),
                "huge.json", "not valid JSON");
  expectRefused(render + " --tf " + quoted(space.write("trailing.json", R"({"fathom": 1} trailing)")), "trailing.json",
                "not valid JSON");
  std::filesystem::create_directory(space.directory / "folder.json");
  expectRefused(render + " --tf " + quoted(space.directory / "folder.json"), "folder.json", "is a folder");
  ASSERT_EQ(mkfifo((space.directory / "pipe.json").c_str(), 0600), 0);
  expectRefused(render + " --tf " + quoted(space.directory / "pipe.json"), "pipe.json", "not a regular file");
  expectRefused("apply " + quoted(space.volume) + " -o " + quoted(space.directory / "out.nrrd") + " --tf " +
                    quoted(space.directory / "pipe.json"),
                "pipe.json", "not a regular file");
  EXPECT_FALSE(std::filesystem::exists(space.directory / "out.png"));
  EXPECT_FALSE(std::filesystem::exists(space.directory / "out.nrrd"));
}

TEST(BadDocumentCli, ImageNamesFathomCannotWriteAreRefusedBeforeRendering) {
  Workspace space;
  for (const char* name : {"out.bmp", "out.xyz", "out"}) {
    expectRefused("render " + quoted(space.volume) + " --size 8x8 -o " + quoted(space.directory / name), name,
                  "written as .png or .jpg");
    expectRefused("slice " + quoted(space.volume) + " -o " + quoted(space.directory / name), name, "written as .png or .jpg");
    EXPECT_FALSE(std::filesystem::exists(space.directory / name)) << name;
  }
  std::string err;
  EXPECT_EQ(test::runFathom("render " + quoted(space.volume) + " --size 8x8 -o " + quoted(space.directory / "fine.JPG"), nullptr, &err),
            0)
      << err;
}

}  // namespace
}  // namespace fathom

namespace fathom {
namespace {

// Outputs that must never be written: the input itself (even with --force), a folder, a device
// (--force replaced /dev nodes with files); and messages that stay one line whatever the name.
TEST(BadOutputCli, NothingTheUserHasIsReplaced) {
  Workspace space;
  const std::string apply = "apply " + quoted(space.volume) + " --step median -o ";
  const auto before = std::filesystem::file_size(space.volume);
  expectRefused(apply + quoted(space.volume) + " --force", "in.nrrd", "is the input file");
  EXPECT_EQ(std::filesystem::file_size(space.volume), before);
  std::filesystem::create_directory(space.directory / "folder.nrrd");
  expectRefused(apply + quoted(space.directory / "folder.nrrd") + " --force", "folder.nrrd", "is a folder");
  expectRefused(apply + "/dev/null --force", "/dev/null", "not a regular file");
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

TEST(BadOutputCli, MessagesStayOneLine) {
  Workspace space;
  const auto odd = space.write("two\nlines.nrrd", "not a volume");
  std::string err;
  EXPECT_EQ(test::runFathom("info " + quoted(odd), nullptr, &err), 2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("two\\nlines.nrrd"), std::string::npos) << err;
  std::filesystem::create_symlink("loop-b", space.directory / "loop-a");
  std::filesystem::create_symlink("loop-a", space.directory / "loop-b");
  expectRefused("info " + quoted(space.directory / "loop-a"), "loop-a", "symbolic links");
}

}  // namespace
}  // namespace fathom
