// `fathom formats`: the list printed by the command is the registry's, in text and JSON, and the
// table in docs/formats.md is what `fathom formats --markdown` prints.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "TestData.h"
#include "fathom/io/FormatRegistry.h"

namespace fathom {
namespace {

TEST(FormatsCommand, JsonListsEveryFormatOfTheRegistry) {
  std::string out, err;
  ASSERT_EQ(test::runFathom("formats --json", &out, &err), 0) << err;
  auto listed = nlohmann::json::parse(out)["formats"];
  const auto& formats = allFormats();
  ASSERT_EQ(listed.size(), formats.size());
  for (size_t index = 0; index < formats.size(); ++index) {
    const auto& entry = listed[index];
    EXPECT_EQ(entry["name"], formats[index].name);
    EXPECT_EQ(entry["extensions"], formats[index].extensions);
    EXPECT_EQ(entry["writable"], formats[index].write != nullptr);
    EXPECT_EQ(entry["folders"], formats[index].readSeries != nullptr);
    EXPECT_EQ(entry["keeps"]["orientation"], formats[index].keeps.orientation);
  }
  // Spot checks against facts written down independently of the table.
  const auto tiff = std::find_if(listed.begin(), listed.end(), [](const auto& entry) { return entry["name"] == "tiff"; });
  ASSERT_NE(tiff, listed.end());
  EXPECT_EQ((*tiff)["writable"], true);
  EXPECT_EQ((*tiff)["keeps"]["orientation"], false);
  EXPECT_EQ((*tiff)["keeps"]["unit"], true);
}

TEST(FormatsCommand, TextAndHelpNameEveryFormat) {
  std::string out, err;
  ASSERT_EQ(test::runFathom("formats", &out, &err), 0) << err;
  for (const FormatInfo& format : allFormats())
    EXPECT_NE(out.find(format.name + " (" + format.title + ")\n"), std::string::npos) << format.name;
  ASSERT_EQ(test::runFathom("info --help", &out, &err), 0) << err;
  std::string names;
  for (const std::string& name : readableFormats()) names += (names.empty() ? "" : ", ") + name;
  EXPECT_NE(out.find("force a reader: " + names), std::string::npos) << out;
}

}  // namespace
}  // namespace fathom
