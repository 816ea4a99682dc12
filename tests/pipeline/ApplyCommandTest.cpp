// `fathom apply` end to end: every mode writes the same volume, which equals the engine's
// reconstruction; --stats is JSON; bad steps and existing outputs are refused with status 2.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "EngineTestSupport.h"
#include "TestData.h"
#include "fathom/document/TransferFunction.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/pipeline/Session.h"

namespace fathom {
namespace {

using test::bitDifferences;

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

TEST(ApplyCommand, EveryModeWritesTheReconstruction) {
  auto directory = test::temporaryDirectory("apply-modes");
  Volume input = test::makeNoiseVolume({45, 38, 70}, 12);
  input.grid().spacing = {0.5, 0.5, 2};
  writeVolume(input, directory / "in.nrrd");
  const std::string chain = "--step median --step gaussian:sigma=1.5 --step laplacian_sharpen:strength=0.5 "
                            "--step window:low=0.1,high=0.9";
  std::vector<TransferStep> steps{parseStepArgument("median"), parseStepArgument("gaussian:sigma=1.5"),
                                  parseStepArgument("laplacian_sharpen:strength=0.5"),
                                  parseStepArgument("window:low=0.1,high=0.9")};
  Session reference(std::make_shared<const Volume>(input), Chain{steps}, {.mode = EvaluationMode::Reconstruct});
  auto expected = reference.evaluation()->evaluateVolume();
  for (const char* mode : {"reconstruct", "integrated", "hybrid"}) {
    auto output = directory / (std::string(mode) + ".nrrd");
    std::string out, err;
    // A small budget forces evictions while streaming; the values must not change.
    int status = test::runFathom("apply " + quoted(directory / "in.nrrd") + " -o " + quoted(output) + " " + chain +
                                     " --eval " + mode + " --memory 2M --stats",
                                 &out, &err);
    ASSERT_EQ(status, 0) << mode << ": " << err;
    Volume written = readVolume(output);
    EXPECT_EQ(written.dims(), input.dims());
    EXPECT_EQ(written.grid().spacing, input.grid().spacing);
    EXPECT_EQ(written.storedType(), VoxelType::F32);
    EXPECT_EQ(bitDifferences(*expected, written.channel(0), mode), 0);
    auto stats = nlohmann::json::parse(out);
    EXPECT_EQ(stats["mode"], mode);
    ASSERT_EQ(stats["steps"].size(), 4u);
    EXPECT_EQ(stats["steps"][1]["op"], "gaussian");
    EXPECT_TRUE(err.empty()) << err;  // no progress bar when stderr is not a terminal
  }
}

TEST(ApplyCommand, ReadsTheTransferFunctionDocument) {
  auto directory = test::temporaryDirectory("apply-tf");
  Volume input = test::makeNoiseVolume({20, 21, 22}, 3);
  writeVolume(input, directory / "in.nrrd");
  TransferFunction tf;
  tf.steps = {parseStepArgument("mean:size=3"), parseStepArgument("threshold:low=0.4,high=0.6")};
  writeTransferFunction(tf, directory / "tf.json", false);
  ASSERT_EQ(test::runFathom("apply " + quoted(directory / "in.nrrd") + " -o " + quoted(directory / "out.nrrd") +
                            " --tf " + quoted(directory / "tf.json")),
            0);
  Session reference(std::make_shared<const Volume>(input), tf.chain(), {.mode = EvaluationMode::Reconstruct});
  EXPECT_EQ(bitDifferences(*reference.evaluation()->evaluateVolume(), readVolume(directory / "out.nrrd").channel(0),
                           "tf document"), 0);
}

TEST(ApplyCommand, RefusesBadInputWithStatusTwo) {
  auto directory = test::temporaryDirectory("apply-errors");
  writeVolume(test::makeNoiseVolume({8, 8, 8}, 1), directory / "in.nrrd");
  const std::string in = quoted(directory / "in.nrrd");
  std::string err;
  EXPECT_EQ(test::runFathom("apply " + in + " -o " + quoted(directory / "a.nrrd") + " --step median:size=4", nullptr, &err), 2);
  EXPECT_NE(err.find("size"), std::string::npos) << err;
  EXPECT_EQ(test::runFathom("apply " + in + " -o " + quoted(directory / "a.nrrd") + " --step nosuch", nullptr, &err), 2);
  EXPECT_NE(err.find("unknown operation 'nosuch'"), std::string::npos) << err;
  EXPECT_EQ(test::runFathom("apply " + in + " -o " + quoted(directory / "a.nrrd"), nullptr, &err), 2);
  EXPECT_NE(err.find("--step"), std::string::npos) << err;
  std::ofstream(directory / "tf.json") << R"({"fathom": 1, "steps": [{"op": "gaussian", "sigmaa": 2}]})";
  EXPECT_EQ(test::runFathom("apply " + in + " -o " + quoted(directory / "a.nrrd") + " --tf " + quoted(directory / "tf.json"),
                            nullptr, &err),
            2);
  EXPECT_NE(err.find("/steps/0/sigmaa"), std::string::npos) << err;
  // An existing output is kept unless --force.
  ASSERT_EQ(test::runFathom("apply " + in + " -o " + quoted(directory / "b.nrrd") + " --step median"), 0);
  EXPECT_EQ(test::runFathom("apply " + in + " -o " + quoted(directory / "b.nrrd") + " --step median", nullptr, &err), 2);
  EXPECT_EQ(test::runFathom("apply " + in + " -o " + quoted(directory / "b.nrrd") + " --step median --force"), 0);
  EXPECT_EQ(test::runFathom("apply " + in + " -o " + quoted(directory / "c.nrrd") + " --step median --memory lots",
                            nullptr, &err),
            2);
  EXPECT_NE(err.find("--memory"), std::string::npos) << err;
}

}  // namespace
}  // namespace fathom
