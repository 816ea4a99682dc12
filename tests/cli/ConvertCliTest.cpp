// `fathom convert`: a TIFF stack (what microscopes write) to OME-Zarr and back, as a process.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "TestData.h"
#include "fathom/io/VolumeIO.h"

namespace fathom {
namespace {

TEST(ConvertCli, TiffToOmeZarrAndBack) {
  auto folder = test::temporaryDirectory("convert-cli");
  Volume input = test::makeVolume({40, 30, 12}, [](int64_t x, int64_t y, int64_t z) { return double((x * 7 + y * 3 + z * 11) % 200); });
  input.setStoredType(VoxelType::U16);
  writeVolume(input, folder / "stack.tif");
  const std::string tif = (folder / "stack.tif").string(), store = (folder / "stack.ome.zarr").string();
  std::string err;
  ASSERT_EQ(test::runFathom("convert " + tif + " " + store + " --chunks 16 --codec zstd", nullptr, &err), 0) << err;
  Volume zarr = readVolume(folder / "stack.ome.zarr");
  ASSERT_EQ(zarr.dims(), input.dims());
  EXPECT_TRUE(std::equal(zarr.channel(0).begin(), zarr.channel(0).end(), input.channel(0).begin()));
  ASSERT_EQ(test::runFathom("convert " + store + " " + (folder / "back.nrrd").string(), nullptr, &err), 0) << err;
  Volume back = readVolume(folder / "back.nrrd");
  EXPECT_TRUE(std::equal(back.channel(0).begin(), back.channel(0).end(), input.channel(0).begin()));
  // An existing output is refused before anything is read, unless --force; a bad level count too.
  EXPECT_EQ(test::runFathom("convert " + tif + " " + store, nullptr, &err), 2);
  EXPECT_NE(err.find("exists (use --force"), std::string::npos) << err;
  EXPECT_EQ(test::runFathom("convert " + tif + " " + store + " --force --levels 2", nullptr, &err), 0) << err;
  EXPECT_EQ(readVolume(folder / "stack.ome.zarr").metadata.at("zarr.levels"), "2");
  EXPECT_EQ(test::runFathom("convert " + tif + " " + store + " --force --levels many", nullptr, &err), 2);
}

// `apply` writes a store as convert does: an existing store is replaced only with --force, a
// folder of other files never.
TEST(ConvertCli, ApplyReplacesAStoreOnlyWithForce) {
  auto folder = test::temporaryDirectory("apply-store");
  Volume input = test::makeVolume({24, 20, 10}, [](int64_t x, int64_t y, int64_t z) { return double(x + y + z); });
  writeVolume(input, folder / "in.nrrd");
  const std::string in = (folder / "in.nrrd").string(), store = (folder / "out.ome.zarr").string();
  std::string err;
  ASSERT_EQ(test::runFathom("apply " + in + " --step window:low=0,high=50 -o " + store, nullptr, &err), 0) << err;
  EXPECT_EQ(test::runFathom("apply " + in + " --step window:low=0,high=50 -o " + store, nullptr, &err), 2);
  EXPECT_NE(err.find("exists (use --force"), std::string::npos) << err;
  ASSERT_EQ(test::runFathom("apply " + in + " --step window:low=0,high=40 -o " + store + " --force", nullptr, &err), 0) << err;
  Volume replaced = readVolume(folder / "out.ome.zarr");
  // 10 + 5 + 5 = 20 of the source range 0..51: 20 / 40 * 51 with the new window (20.4 with the old).
  EXPECT_FLOAT_EQ(replaced.at(10, 5, 5), 25.5f);
  std::filesystem::create_directories(folder / "mine.ome.zarr");
  std::ofstream(folder / "mine.ome.zarr" / "notes.txt") << "the user's";
  EXPECT_EQ(test::runFathom("apply " + in + " --step window:low=0,high=50 -o " + (folder / "mine.ome.zarr").string() +
                                " --force",
                            nullptr, &err),
            2);
  EXPECT_NE(err.find("not an OME-Zarr store"), std::string::npos) << err;
  EXPECT_TRUE(std::filesystem::exists(folder / "mine.ome.zarr" / "notes.txt"));
}

}  // namespace
}  // namespace fathom
