// `fathom apply` writes uncompressed volumes unless asked (--compress fast|best), as ITK does:
// compressing float voxels saves little and cost 7 of 8 seconds for a 256^3 volume.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "TestData.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

std::string headerOf(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(stream)), {});
  return text.substr(0, text.find("\n\n"));
}

TEST(ApplyCompress, UncompressedUnlessAsked) {
  auto folder = test::temporaryDirectory("apply-compress");
  Volume input = test::makeVolume({24, 20, 16}, [](int64_t x, int64_t y, int64_t z) { return double((x * 3 + y * 5 + z) % 17); });
  writeVolume(input, folder / "in.nrrd");
  const std::string in = (folder / "in.nrrd").string();
  ASSERT_EQ(test::runFathom("apply " + in + " --step gaussian:sigma=1 -o " + (folder / "plain.nrrd").string()), 0);
  ASSERT_EQ(test::runFathom("apply " + in + " --step gaussian:sigma=1 --compress fast -o " + (folder / "fast.nrrd").string()), 0);
  ASSERT_EQ(test::runFathom("apply " + in + " --step gaussian:sigma=1 --compress best -o " + (folder / "best.nrrd").string()), 0);
  EXPECT_NE(headerOf(folder / "plain.nrrd").find("encoding: raw"), std::string::npos);
  EXPECT_NE(headerOf(folder / "fast.nrrd").find("encoding: gzip"), std::string::npos);
  EXPECT_NE(headerOf(folder / "best.nrrd").find("encoding: gzip"), std::string::npos);
  // The same values whichever way they were stored; the raw file holds every float.
  Volume plain = readVolume(folder / "plain.nrrd"), fast = readVolume(folder / "fast.nrrd"), best = readVolume(folder / "best.nrrd");
  ASSERT_EQ(plain.voxelCount(), input.voxelCount());
  for (int64_t index = 0; index < plain.voxelCount(); ++index) {
    ASSERT_EQ(plain.channel(0)[size_t(index)], fast.channel(0)[size_t(index)]);
    ASSERT_EQ(plain.channel(0)[size_t(index)], best.channel(0)[size_t(index)]);
  }
  EXPECT_GE(std::filesystem::file_size(folder / "plain.nrrd"), uint64_t(input.voxelCount()) * 4);
  EXPECT_LT(std::filesystem::file_size(folder / "best.nrrd"), std::filesystem::file_size(folder / "plain.nrrd"));
  std::string err;
  EXPECT_EQ(test::runFathom("apply " + in + " --compress max -o " + (folder / "x.nrrd").string(), nullptr, &err), 2);
}

}  // namespace
}  // namespace fathom
