// `fathom ops`: the catalog printed by the command is the registry's, in text and JSON.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "TestData.h"
#include "fathom/ops/OperationRegistry.h"

namespace fathom {

TEST(OpsCommand, JsonListsEveryOperationWithItsSpecs) {
  std::string out, err;
  ASSERT_EQ(test::runFathom("ops --json", &out, &err), 0) << err;
  auto catalog = nlohmann::json::parse(out);
  auto operations = allOperations();
  ASSERT_EQ(catalog["operations"].size(), operations.size());
  for (size_t index = 0; index < operations.size(); ++index) {
    const auto& entry = catalog["operations"][index];
    EXPECT_EQ(entry["name"], operations[index]->name);
    EXPECT_EQ(entry["kind"], std::string(toString(operations[index]->kind)));
    ASSERT_EQ(entry["params"].size(), operations[index]->params.size()) << operations[index]->name;
    for (size_t param = 0; param < operations[index]->params.size(); ++param) {
      const ParamSpec& spec = operations[index]->params[param];
      EXPECT_EQ(entry["params"][param]["name"], spec.name);
      EXPECT_EQ(entry["params"][param]["range"], describeRange(spec));
      EXPECT_EQ(entry["params"][param]["help"], spec.help);
    }
  }
  // Spot checks against values written down independently of the specs.
  const auto& median = catalog["operations"][6];
  EXPECT_EQ(median["name"], "median");
  EXPECT_EQ(median["params"][0]["default"], 3);
  EXPECT_EQ(median["params"][0]["odd"], true);
  EXPECT_EQ(median["params"][0]["maximum"], 7);
}

TEST(OpsCommand, TextNamesEveryOperationAndParameter) {
  std::string out, err;
  ASSERT_EQ(test::runFathom("ops", &out, &err), 0) << err;
  for (const OperationInfo* info : allOperations()) {
    EXPECT_NE(out.find(info->name + " (" + std::string(toString(info->kind)) + ")"), std::string::npos) << info->name;
    for (const ParamSpec& spec : info->params) EXPECT_NE(out.find("    " + spec.name + ": "), std::string::npos) << spec.name;
  }
  EXPECT_NE(out.find("odd integer in [3, 7] voxels, default 3"), std::string::npos) << out;
  ASSERT_EQ(test::runFathom("ops --markdown", &out, &err), 0) << err;
  EXPECT_NE(out.find("### `diffusion` (iterative)"), std::string::npos);
}

}  // namespace fathom
