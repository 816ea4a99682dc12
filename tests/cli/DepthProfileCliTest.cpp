// `fathom info --depth-profile`: per-slice statistics of a stack whose intensity falls with depth,
// as photobleaching does, checked against the values written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <vector>

#include "TestData.h"

namespace fathom {
namespace {

TEST(DepthProfileCli, ReportsEachSliceAndFlagsTheDrift) {
  // 4x3x8 u16 raw volume: slice z holds 800 - 100 z everywhere except one voxel of 2x that.
  auto directory = test::temporaryDirectory("depth-profile");
  auto path = directory / "bleached.raw";
  std::vector<uint16_t> voxels;
  for (int z = 0; z < 8; ++z)
    for (int index = 0; index < 12; ++index) voxels.push_back(uint16_t((800 - 100 * z) * (index == 5 ? 2 : 1)));
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(voxels.data()), std::streamsize(voxels.size() * 2));

  std::string out, err;
  ASSERT_EQ(test::runFathom("info --json --depth-profile --dims 4,3,8 --type u16 '" + path.string() + "'", &out, &err),
            0)
      << err;
  auto profile = nlohmann::json::parse(out)["depth_profile"];
  ASSERT_EQ(profile.size(), 8u);
  for (int z = 0; z < 8; ++z) {
    double base = 800 - 100 * z;
    EXPECT_EQ(profile[size_t(z)]["z"], z);
    EXPECT_NEAR(profile[size_t(z)]["mean"].get<double>(), base * 13 / 12, 1e-6 * base);
    EXPECT_NEAR(profile[size_t(z)]["p50"].get<double>(), base, 1e-6 * base);
  }

  ASSERT_EQ(test::runFathom("info --depth-profile --dims 4,3,8 --type u16 '" + path.string() + "'", &out, &err), 0);
  // Quantiles take the lower nearest rank (numpy method='lower'): with 12 voxels p99 is rank 10 of
  // 0..11, the base value. So p99 falls from 800 to 100, and the last quarter (z 6, 7) holds
  // (200+100)/(800+700) = 0.20 of the first quarter's.
  EXPECT_NE(out.find("0.20"), std::string::npos) << out;
  EXPECT_NE(out.find("strong drift"), std::string::npos) << out;
}

}  // namespace
}  // namespace fathom
