#include "fathom/ops/Parameter.h"

#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/core/NumberText.h"

namespace fathom {

std::string_view toString(ParamType type) {
  switch (type) {
    case ParamType::Number: return "number";
    case ParamType::Integer: return "integer";
    case ParamType::Boolean: return "boolean";
    case ParamType::Choice: return "choice";
    case ParamType::Points: return "points";
  }
  return "?";
}

const ParamValue& ParamSet::get(const std::string& name) const {
  auto found = values_.find(name);
  if (found == values_.end()) throw ParameterError("parameter '" + name + "' is not set");
  return found->second;
}

double ParamSet::number(const std::string& name) const { return std::get<double>(get(name)); }
int ParamSet::integer(const std::string& name) const { return int(std::get<double>(get(name))); }
bool ParamSet::boolean(const std::string& name) const { return std::get<bool>(get(name)); }
const std::string& ParamSet::choice(const std::string& name) const { return std::get<std::string>(get(name)); }
const ControlPoints& ParamSet::points(const std::string& name) const {
  return std::get<ControlPoints>(get(name));
}


std::string describeRange(const ParamSpec& spec) {
  std::string unit = spec.unit.empty() ? "" : " " + spec.unit;
  switch (spec.type) {
    case ParamType::Boolean: return "true or false";
    case ParamType::Choice: {
      std::string text = "one of ";
      for (size_t index = 0; index < spec.choices.size(); ++index)
        text += (index ? ", " : "") + spec.choices[index];
      return text;
    }
    case ParamType::Points: return "list of [in, out] pairs with non-decreasing 'in'";
    case ParamType::Integer:
    case ParamType::Number: {
      std::string prefix = spec.type == ParamType::Integer ? (spec.oddOnly ? "odd integer in " : "integer in ") : "";
      bool openBelow = spec.minimumExclusive || std::isinf(spec.minimum);
      return prefix + (openBelow ? "(" : "[") + formatNumber(spec.minimum) + ", " +
             formatNumber(spec.maximum) + (std::isinf(spec.maximum) ? ")" : "]") + unit;
    }
  }
  return "";
}

ParamSet validateParameters(const std::vector<ParamSpec>& specs, const ParamMap& given, const std::string& context) {
  for (const auto& [name, value] : given) {
    bool known = false;
    for (const auto& spec : specs) known = known || spec.name == name;
    if (!known) {
      std::string names;
      for (const auto& spec : specs) names += (names.empty() ? "" : ", ") + spec.name;
      throw ParameterError::at(context, "unknown parameter '" + name + "'" +
                                            (names.empty() ? " (this operation takes none)" : " (expected " + names + ")"));
    }
  }
  ParamMap values;
  for (const auto& spec : specs) {
    auto found = given.find(spec.name);
    if (found == given.end()) {
      if (spec.required)
        throw ParameterError::at(context, "parameter '" + spec.name + "' is required; allowed: " + describeRange(spec));
      if (!spec.optional) values[spec.name] = spec.defaultValue;
      continue;
    }
    const ParamValue& value = found->second;
    auto fail = [&](const std::string& why) {
      throw ParameterError::at(context, "parameter '" + spec.name + "' " + why + "; allowed: " + describeRange(spec));
    };
    switch (spec.type) {
      case ParamType::Number:
      case ParamType::Integer: {
        if (!std::holds_alternative<double>(value)) fail("must be a number");
        double number = std::get<double>(value);
        if (!std::isfinite(number)) fail("must be finite");
        if (spec.type == ParamType::Integer && number != std::floor(number)) fail("= " + formatNumber(number) + " is not an integer");
        bool belowMinimum = spec.minimumExclusive ? number <= spec.minimum : number < spec.minimum;
        if (belowMinimum || number > spec.maximum) fail("= " + formatNumber(number) + " is out of range");
        if (spec.oddOnly && (int64_t(number) % 2) == 0) fail("= " + formatNumber(number) + " must be odd");
        break;
      }
      case ParamType::Boolean:
        if (!std::holds_alternative<bool>(value)) fail("must be true or false");
        break;
      case ParamType::Choice: {
        if (!std::holds_alternative<std::string>(value)) fail("must be a name");
        const auto& name = std::get<std::string>(value);
        bool allowed = false;
        for (const auto& choice : spec.choices) allowed = allowed || choice == name;
        if (!allowed) fail("= '" + name + "' is not allowed");
        break;
      }
      case ParamType::Points: {
        if (!std::holds_alternative<ControlPoints>(value)) fail("must be a list of [in, out] pairs");
        const auto& points = std::get<ControlPoints>(value);
        if (points.empty()) fail("needs at least one point");
        for (size_t index = 0; index < points.size(); ++index) {
          if (!std::isfinite(points[index][0]) || !std::isfinite(points[index][1])) fail("has a non-finite value");
          if (index > 0 && points[index][0] < points[index - 1][0]) fail("must have non-decreasing 'in' values");
        }
        break;
      }
    }
    values[spec.name] = value;
  }
  return ParamSet(std::move(values));
}

}  // namespace fathom
