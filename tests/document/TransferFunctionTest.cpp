// The transfer-function document: round trip, rejection with JSON paths, old versions, --step.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/ops/OperationRegistry.h"
#include "fathom/document/TransferFunction.h"

namespace fathom {
namespace {

using nlohmann::json;

std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(FATHOM_SOURCE_DIR) / "tests/pipeline/fixtures" / name;
}

// The message of the ParameterError that parsing `text` throws ("" if none).
std::string rejection(const std::string& text) {
  try {
    parseTransferFunction(json::parse(text));
  } catch (const ParameterError& error) {
    return error.what();
  }
  return "";
}

TEST(TransferFunction, RoundTripKeepsEverything) {
  TransferFunction tf;
  tf.steps.push_back({"median", {{"size", 5.0}}, true});
  tf.steps.push_back({"gaussian", {{"sigma", 1.5}, {"physical", true}}, false});
  tf.steps.push_back({"intensity_map", {{"points", ControlPoints{{0, 0}, {0.25, 1}, {1, 0.5}}}}, true});
  tf.steps.push_back({"diffusion", {{"conductance", 0.2}, {"function", std::string("quadratic")}}, true});
  tf.groups = {{0, 1}, {3}};
  tf.coloring = json{{"colormap", "viridis"}, {"shading", false}};
  tf.render = json{{"mode", "mip"}};
  ChannelSettings second;
  second.channel = 1;
  second.enabled = false;
  second.steps = std::vector<TransferStep>{{"mean", {{"size", 3.0}}, true}};
  second.coloring = json{{"colormap", "magma"}};
  tf.channels.push_back(second);

  json document = toJson(tf);
  EXPECT_EQ(document["fathom"], TransferFunction::currentVersion);
  EXPECT_EQ(document["steps"][0]["size"], 5);  // whole numbers stay integers
  TransferFunction back = parseTransferFunction(json::parse(document.dump()));
  EXPECT_EQ(back, tf);
  EXPECT_EQ(back.stepsFor(1).size(), 1u);
  EXPECT_EQ(back.stepsFor(0).size(), 4u);
}

TEST(TransferFunction, WritesAndReadsFiles) {
  auto directory = test::temporaryDirectory("tf-files");
  TransferFunction tf;
  tf.steps.push_back({"laplacian_sharpen", {{"strength", 0.25}}, true});
  writeTransferFunction(tf, directory / "tf.json", false);
  EXPECT_EQ(readTransferFunction(directory / "tf.json"), tf);
  EXPECT_THROW(writeTransferFunction(tf, directory / "tf.json", false), IoError);  // no clobbering
  std::ofstream(directory / "broken.json") << "{\"fathom\": 1, ";
  EXPECT_THROW(readTransferFunction(directory / "broken.json"), InputError);
}

TEST(TransferFunction, RejectsWithTheJsonPath) {
  struct Case {
    const char* document;
    const char* expectedStart;  // the message must start with the path
    const char* mentions;       // and say why
  };
  const Case cases[] = {
      {R"({"fathom": 1, "colour": {}})", "/colour: unknown key", "expected"},
      {R"({"fathom": 1, "steps": [{"op": "median", "size": 3}, {"op": "gaussian", "sigmaa": 1}]})",
       "/steps/1/sigmaa: unknown parameter", "sigma"},
      {R"({"fathom": 1, "steps": [{"op": "median", "size": 4}]})", "/steps/0/size", "odd"},
      {R"({"fathom": 1, "steps": [{"op": "median", "size": "3"}]})", "/steps/0/size: must be a number", "string"},
      {R"({"fathom": 1, "steps": [{"op": "gaussian", "sigma": -1}]})", "/steps/0/sigma", "out of range"},
      {R"({"fathom": 1, "steps": [{"op": "median"}, {"op": "nosuch"}]})", "/steps/1/op: unknown operation", "median"},
      {R"({"fathom": 1, "steps": [{"size": 3}]})", "/steps/0: missing \"op\"", ""},
      {R"({"fathom": 1, "steps": [{"op": "median", "enabled": "yes"}]})", "/steps/0/enabled", "true or false"},
      {R"({"fathom": 1, "steps": [{"op": "window", "low": 0}]})", "/steps/0 (window)", "'high' is required"},
      {R"({"fathom": 1, "steps": [{"op": "intensity_map", "points": [[0, 0], [1]]}]})", "/steps/0/points/1",
       "pair"},
      {R"({"fathom": 1, "steps": [{"op": "median"}, {"op": "median"}, {"op": "median"}], "groups": [[0, 2]]})",
       "/groups/0/1", "consecutive"},
      {R"({"fathom": 1, "steps": [{"op": "median"}], "groups": [[0, 1]]})", "/groups/0/1", "does not exist"},
      {R"({"fathom": 1, "steps": [{"op": "median"}, {"op": "median"}], "groups": [[1], [0]]})", "/groups/1/0",
       "overlap"},
      {R"({"fathom": 1, "coloring": [1, 2]})", "/coloring: must be an object", ""},
      // The render module's readers check these sections, with the path.
      {R"({"fathom": 1, "coloring": {"colormapp": "grey"}})", "/coloring/colormapp", "unknown"},
      {R"({"fathom": 1, "render": {"mode": "dvr", "sample_distance": "far"}})", "/render/sample_distance", ""},
      {R"({"fathom": 1, "channels": [{"channel": 1, "coloring": {"shading": 3}}]})", "/channels/0/coloring/shading",
       ""},
      {R"({"fathom": 1, "channels": [{"channel": 0}, {"channel": 0}]})", "/channels/1/channel", "twice"},
      {R"({"fathom": 1, "channels": [{"channel": 0, "steps": [{"op": "mean", "size": 2}]}]})",
       "/channels/0/steps/0/size", "odd"},
      {R"({"fathom": 1, "channels": [{"channel": 0, "color": {}}]})", "/channels/0/color: unknown key", ""},
      {R"({"fathom": 7, "steps": []})", "/fathom: version 7 is newer", ""},
      {R"({"fathom": "1"})", "/fathom: must be the document version", ""},
      {R"({"steps": []})", "/fathom: missing", ""},
      {R"([1, 2])", "/: a transfer-function document must be a JSON object", ""},
      {R"({"version": 0, "pipeline": [{"name": "median", "params": {}}]})", "/pipeline/0/params: unknown key", ""},
  };
  for (const auto& testCase : cases) {
    std::string message = rejection(testCase.document);
    EXPECT_EQ(message.rfind(testCase.expectedStart, 0), 0u)
        << "document " << testCase.document << "\n  message: " << message;
    EXPECT_NE(message.find(testCase.mentions), std::string::npos)
        << "document " << testCase.document << "\n  message: " << message;
  }
}

TEST(TransferFunction, FileNameLeadsTheMessage) {
  auto directory = test::temporaryDirectory("tf-message");
  std::ofstream(directory / "bad.json") << R"({"fathom": 1, "steps": [{"op": "median", "size": 9}]})";
  try {
    readTransferFunction(directory / "bad.json");
    FAIL() << "accepted median size 9";
  } catch (const ParameterError& error) {
    std::string message = error.what();
    EXPECT_NE(message.find("bad.json: /steps/0/size"), std::string::npos) << message;
  }
}

TEST(TransferFunction, LoadsTheCurrentVersionFixture) {
  TransferFunction tf = readTransferFunction(fixture("v1-current.json"));
  ASSERT_EQ(tf.steps.size(), 4u);
  EXPECT_EQ(tf.steps[1].op, "gaussian");
  EXPECT_EQ(std::get<double>(tf.steps[1].params.at("sigma")), 1.5);
  EXPECT_EQ(std::get<ControlPoints>(tf.steps[3].params.at("points")).size(), 3u);
  EXPECT_EQ(tf.groups, (std::vector<std::vector<int>>{{0, 1}, {2}}));
  EXPECT_EQ(tf.coloring["colormap"], "grey");
  ASSERT_EQ(tf.channels.size(), 2u);
  EXPECT_FALSE(tf.channels[1].enabled);
  EXPECT_EQ(tf.stepsFor(1).front().op, "mean");
  EXPECT_EQ(&tf.stepsFor(0), &tf.steps);
}

TEST(TransferFunction, MigratesVersionZero) {
  TransferFunction tf = readTransferFunction(fixture("v0-pipeline.json"));
  ASSERT_EQ(tf.steps.size(), 3u);
  // median radius 1 became size 3; smooth/sd became gaussian/sigma; sharpen/c became laplacian_sharpen/strength.
  EXPECT_EQ(tf.steps[0].op, "median");
  EXPECT_EQ(std::get<double>(tf.steps[0].params.at("size")), 3.0);
  EXPECT_EQ(tf.steps[1].op, "gaussian");
  EXPECT_EQ(std::get<double>(tf.steps[1].params.at("sigma")), 1.5);
  EXPECT_EQ(tf.steps[2].op, "laplacian_sharpen");
  EXPECT_EQ(std::get<double>(tf.steps[2].params.at("strength")), 0.75);
  EXPECT_FALSE(tf.steps[2].enabled);
  EXPECT_EQ(tf.coloring["colormap"], "viridis");
  EXPECT_EQ(tf.render["mode"], "mip");
  // Saving writes the current version, which loads to the same document.
  EXPECT_EQ(toJson(tf)["fathom"], 1);
  EXPECT_EQ(parseTransferFunction(toJson(tf)), tf);
}

TEST(TransferFunction, MigratesUnversionedPipelines) {
  TransferFunction tf = readTransferFunction(fixture("v0-unversioned.json"));
  ASSERT_EQ(tf.steps.size(), 2u);
  EXPECT_EQ(tf.steps[0].op, "mean");
  EXPECT_EQ(std::get<double>(tf.steps[0].params.at("size")), 5.0);
  EXPECT_EQ(tf.steps[1].op, "intensity_map");
  EXPECT_EQ(std::get<ControlPoints>(tf.steps[1].params.at("points")), (ControlPoints{{0, 0}, {100, 1}}));
}

TEST(StepArgument, ParsesNumbersBooleansNamesAndPoints) {
  TransferStep gaussian = parseStepArgument("gaussian:sigma=1.5,physical=true");
  EXPECT_EQ(gaussian.op, "gaussian");
  EXPECT_EQ(std::get<double>(gaussian.params.at("sigma")), 1.5);
  EXPECT_TRUE(std::get<bool>(gaussian.params.at("physical")));
  EXPECT_TRUE(gaussian.enabled);

  TransferStep median = parseStepArgument("median");
  EXPECT_EQ(median.op, "median");
  EXPECT_TRUE(median.params.empty());

  TransferStep diffusion = parseStepArgument("diffusion:conductance=0.5,function=quadratic,enabled=false");
  EXPECT_EQ(std::get<std::string>(diffusion.params.at("function")), "quadratic");
  EXPECT_FALSE(diffusion.enabled);

  ControlPoints expected{{0, 0}, {100, 1}};
  EXPECT_EQ(std::get<ControlPoints>(parseStepArgument("intensity_map:points=[[0,0],[100,1]]").params.at("points")),
            expected);
  EXPECT_EQ(std::get<ControlPoints>(parseStepArgument("intensity_map:points=0:0;100:1").params.at("points")), expected);
  // formatStep is the inverse.
  for (const char* text : {"gaussian:physical=true,sigma=1.5", "intensity_map:points=[[0.0,0.0],[100.0,1.0]]",
                           "diffusion:conductance=0.5,function=quadratic"})
    EXPECT_EQ(parseStepArgument(formatStep(parseStepArgument(text))), parseStepArgument(text)) << text;
}

TEST(StepArgument, RejectsWithTheParameter) {
  struct Case {
    const char* argument;
    const char* mentions;
  };
  const Case cases[] = {
      {"gaussian:sigmaa=1", "unknown parameter 'sigmaa'"},
      {"median:size=4", "size"},
      {"median:size=three", "'three' is not a number"},
      {"gaussian:physical=maybe", "not true or false"},
      {"nosuch:x=1", "unknown operation 'nosuch'"},
      {"median:size", "not key=value"},
      {"intensity_map:points=[[0,0],[1]]", "pair"},
      {"intensity_map:points=0:0;1", "not a point"},
      {"median:size=3,size=5", "given twice"},
      {":size=3", "missing the operation name"},
      // Found by fuzzing: a number beyond double escaped as an internal error.
      {"intensity_map:points=[[-111111111111.1111e1111,0],[1,1]]", "is not a list like"},
      {"median:size=1e300", "size: parameter 'size'"},
      // A required parameter missing: said once, after the argument, without a JSON place.
      {"window", "--step 'window': parameter 'low' is required"},
  };
  for (const auto& testCase : cases) {
    try {
      parseStepArgument(testCase.argument);
      ADD_FAILURE() << "accepted " << testCase.argument;
    } catch (const ParameterError& error) {
      std::string message = error.what();
      EXPECT_NE(message.find(testCase.argument), std::string::npos) << message;
      EXPECT_NE(message.find(testCase.mentions), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace fathom
