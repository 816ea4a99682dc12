#pragma once
// Each operation describes its parameters once, with these specs; validation, JSON, the command
// line (--step name:key=value) and later the UI are all generated from them.
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace fathom {

enum class ParamType { Number, Integer, Boolean, Choice, Points };
std::string_view toString(ParamType type);

using ControlPoints = std::vector<std::array<double, 2>>;  // [[in, out], ...]
// Integers are held as double and checked to be whole.
using ParamValue = std::variant<double, bool, std::string, ControlPoints>;
using ParamMap = std::map<std::string, ParamValue>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Number;
  ParamValue defaultValue = 0.0;
  bool required = false;  // no default: must be given
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
  bool minimumExclusive = false;  // (minimum, ...] instead of [minimum, ...]
  bool oddOnly = false;           // integer sizes of symmetric neighborhoods
  std::vector<std::string> choices;  // for Choice
  std::string unit;                  // "voxels", "intensity", "" for dimensionless
  // A length in voxels (a kernel's size or sigma): on a level `f` times coarser (the preview
  // of Session::previewField) it becomes length / f, unless the boolean parameter named by
  // `voxelLengthUnless` is true (gaussian's `physical`: spacing units need no change).
  bool voxelLength = false;
  std::string voxelLengthUnless;
  std::string help;                  // one line
  // No default: absent unless given (ParamSet::has tells), for mutually exclusive alternatives
  // such as gaussian's sigma vs sigma_x/y/z. `defaultValue` then documents what absence means.
  bool optional = false;
};

// Validated parameters of one step: every spec'd name present, each of its declared type.
class ParamSet {
 public:
  ParamSet() = default;
  explicit ParamSet(ParamMap values) : values_(std::move(values)) {}
  double number(const std::string& name) const;
  int integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& choice(const std::string& name) const;
  const ControlPoints& points(const std::string& name) const;
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const ParamMap& values() const { return values_; }

 private:
  const ParamValue& get(const std::string& name) const;
  ParamMap values_;
};

// Checks `given` against `specs`: rejects unknown names, wrong types, values out of range, even
// sizes; fills defaults. Errors (ParameterError) name `context` (e.g. "step 2 (gaussian)"), the
// parameter and the allowed range.
ParamSet validateParameters(const std::vector<ParamSpec>& specs, const ParamMap& given, const std::string& context);

// "[0, inf) voxels", "odd integer in [3, 7]", "one of exp, quadratic" — for errors and help.
std::string describeRange(const ParamSpec& spec);

}  // namespace fathom
