#include <gtest/gtest.h>

#include "OpsTestSupport.h"
#include "fathom/core/Error.h"

namespace fathom {
using namespace fathom::test;

namespace {
// The ParameterError message of creating `name` with `params`, or "" if it was accepted.
std::string rejection(const std::string& name, const ParamMap& params) {
  Volume volume = makeVolume({4, 4, 4}, [](int64_t x, int64_t, int64_t) { return double(x); });
  try {
    createOperation(name, params, sourceOf(volume), "step 2 (" + name + ")");
  } catch (const ParameterError& error) {
    return error.what();
  }
  return "";
}
}  // namespace

TEST(ParameterRejection, MessagesNameTheStepTheParameterAndTheRange) {
  std::string message = rejection("gaussian", {{"sigma", 0.0}});
  EXPECT_NE(message.find("step 2 (gaussian)"), std::string::npos) << message;
  EXPECT_NE(message.find("'sigma'"), std::string::npos) << message;
  EXPECT_NE(message.find("(0, 64]"), std::string::npos) << message;

  message = rejection("median", {{"size", 4.0}});
  EXPECT_NE(message.find("'size'"), std::string::npos) << message;
  EXPECT_NE(message.find("odd integer in [3, 7]"), std::string::npos) << message;

  message = rejection("mean", {{"size", 2.0}});
  EXPECT_NE(message.find("must be odd"), std::string::npos) << message;

  message = rejection("diffusion", {{"dt", 0.2}, {"conductance", 1.0}});
  EXPECT_NE(message.find("'dt'"), std::string::npos) << message;
  EXPECT_NE(message.find("0.142857"), std::string::npos) << message;

  message = rejection("diffusion", {{"function", std::string("cubic")}, {"conductance", 1.0}});
  EXPECT_NE(message.find("one of exp, quadratic"), std::string::npos) << message;

  message = rejection("diffusion", {});
  EXPECT_NE(message.find("'conductance' is required"), std::string::npos) << message;

  message = rejection("gaussian", {{"sigmaa", 1.0}});
  EXPECT_NE(message.find("unknown parameter 'sigmaa'"), std::string::npos) << message;
  EXPECT_NE(message.find("sigma_x"), std::string::npos) << message;

  message = rejection("gaussain", {});
  EXPECT_NE(message.find("unknown operation 'gaussain'"), std::string::npos) << message;
  EXPECT_NE(message.find("gaussian"), std::string::npos) << message;

  message = rejection("gradient_magnitude", {{"sigma", 1.0}});
  EXPECT_NE(message.find("takes none"), std::string::npos) << message;

  message = rejection("median", {{"size", std::string("big")}});
  EXPECT_NE(message.find("must be a number"), std::string::npos) << message;
}

TEST(ParameterRejection, CrossChecksInConstructors) {
  EXPECT_NE(rejection("gaussian", {{"sigma", 1.0}, {"sigma_x", 2.0}}).find("not both"), std::string::npos);
  EXPECT_NE(rejection("gaussian", {{"sigma_x", 2.0}}).find("together"), std::string::npos);
  EXPECT_NE(rejection("window", {{"low", 5.0}, {"high", 1.0}}).find("'high'"), std::string::npos);
  EXPECT_NE(rejection("threshold", {{"low", 5.0}, {"high", 1.0}}).find("'high'"), std::string::npos);
  EXPECT_NE(rejection("intensity_map", {{"points", ControlPoints{{2, 0}, {1, 1}}}}).find("non-decreasing"),
            std::string::npos);
  EXPECT_NE(rejection("intensity_map", {{"points", ControlPoints{}}}).find("at least one point"), std::string::npos);
}

TEST(ParameterRejection, ValidParametersAndDefaultsAreAccepted) {
  EXPECT_EQ(rejection("gaussian", {}), "");
  EXPECT_EQ(rejection("gaussian", {{"sigma_x", 1.0}, {"sigma_y", 2.0}, {"sigma_z", 3.0}}), "");
  EXPECT_EQ(rejection("diffusion", {{"dt", 1.0 / 7.0}, {"conductance", 2.0}}), "");
  EXPECT_EQ(rejection("median", {{"size", 7.0}}), "");
}

TEST(Catalog, ListsEveryOperationOnceWithItsSpecs) {
  std::vector<std::string> expected{"intensity_map", "window", "threshold", "equalize", "gaussian",
                                    "mean", "median", "laplacian_sharpen", "unsharp", "gradient_magnitude",
                                    "diffusion", "dilate", "erode", "depth_normalize"};
  std::vector<std::string> names;
  for (const auto* info : allOperations()) {
    names.push_back(info->name);
    EXPECT_FALSE(info->help.empty()) << info->name;
    for (const auto& spec : info->params) EXPECT_FALSE(spec.help.empty()) << info->name << "." << spec.name;
  }
  EXPECT_EQ(names, expected);
  EXPECT_EQ(findOperation("diffusion")->kind, OperationKind::Iterative);
  EXPECT_EQ(findOperation("window")->kind, OperationKind::IntensityTable);
  EXPECT_EQ(findOperation("nope"), nullptr);
}

}  // namespace fathom
