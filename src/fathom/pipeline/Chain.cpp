// The chain's steps: their checks, their JSON values, and the command line's compact step syntax
// NAME[:key=value,...].
#include "fathom/pipeline/Chain.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

#include "fathom/core/Error.h"
#include "fathom/ops/OperationRegistry.h"

namespace fathom {

const std::vector<TransferStep>& Chain::stepsFor(int channel) const {
  for (const auto& own : channels)
    if (own.channel == channel) return own.steps;
  return steps;
}

std::vector<TransferStep>& Chain::mutableStepsFor(int channel) {
  for (auto& own : channels)
    if (own.channel == channel) return own.steps;
  return steps;
}

void validateStep(const TransferStep& step, const std::string& jsonPath) {
  const OperationInfo& info = operationOrThrow(step.op, jsonPath + "/op");
  // One parameter at a time first, so the message carries that parameter's own path.
  for (const auto& [name, value] : step.params) {
    const ParamSpec* spec = findParameter(info, name);
    if (!spec)
      throw ParameterError::at(jsonPath + "/" + name, "unknown parameter of '" + step.op + "' (" + knownParameters(info) + ")");
    validateParameters({*spec}, {{name, value}}, jsonPath + "/" + name);
  }
  // Then together: required parameters that are missing.
  validateParameters(info.params, step.params, jsonPath + " (" + step.op + ")");
}

nlohmann::json toJson(const ParamValue& value) {
  if (const auto* number = std::get_if<double>(&value)) {
    if (std::floor(*number) == *number && std::abs(*number) < 9.0e15) return int64_t(*number);
    return *number;
  }
  if (const auto* flag = std::get_if<bool>(&value)) return *flag;
  if (const auto* name = std::get_if<std::string>(&value)) return *name;
  nlohmann::json points = nlohmann::json::array();
  for (const auto& point : std::get<ControlPoints>(value)) points.push_back({point[0], point[1]});
  return points;
}

namespace {

std::string trim(std::string_view text) {
  size_t begin = text.find_first_not_of(" \t");
  size_t end = text.find_last_not_of(" \t");
  return begin == std::string_view::npos ? std::string() : std::string(text.substr(begin, end - begin + 1));
}

// Splits on commas that are not inside brackets, so points=[[0,0],[100,1]] stays one value.
std::vector<std::string> splitAssignments(std::string_view text, const std::string& context) {
  std::vector<std::string> parts;
  int depth = 0;
  size_t start = 0;
  for (size_t index = 0; index <= text.size(); ++index) {
    char c = index < text.size() ? text[index] : ',';
    if (c == '[') ++depth;
    if (c == ']' && --depth < 0) throw ParameterError(context + ": unbalanced ']'");
    if (c == ',' && depth == 0) {
      parts.push_back(trim(text.substr(start, index - start)));
      start = index + 1;
    }
  }
  if (depth != 0) throw ParameterError(context + ": unbalanced '['");
  return parts;
}

bool parseDouble(const std::string& text, double& value) {
  if (text.empty()) return false;
  std::istringstream stream(text);
  stream.imbue(std::locale::classic());
  stream >> value;
  return stream && stream.peek() == std::char_traits<char>::eof();
}

ControlPoints parsePoints(const std::string& text, const std::string& context) {
  ControlPoints points;
  if (!text.empty() && text.front() == '[') {
    nlohmann::json parsed;
    try {
      parsed = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {  // syntax, and numbers beyond double (1e400)
      throw ParameterError(context + ": '" + text + "' is not a list like [[0,0],[100,1]]");
    }
    if (!parsed.is_array()) throw ParameterError(context + ": expected a list like [[0,0],[100,1]]");
    for (const auto& point : parsed) {
      if (!point.is_array() || point.size() != 2 || !point[0].is_number() || !point[1].is_number())
        throw ParameterError(context + ": each point must be a pair [in, out] of numbers");
      points.push_back({point[0].get<double>(), point[1].get<double>()});
    }
    return points;
  }
  // in:out;in:out
  std::stringstream stream(text);
  std::string pair;
  while (std::getline(stream, pair, ';')) {
    auto colon = pair.find(':');
    double in = 0, out = 0;
    if (colon == std::string::npos || !parseDouble(trim(pair.substr(0, colon)), in) ||
        !parseDouble(trim(pair.substr(colon + 1)), out))
      throw ParameterError(context + ": '" + pair + "' is not a point IN:OUT (points are written 0:0;100:1)");
    points.push_back({in, out});
  }
  return points;
}

ParamValue parseValue(const ParamSpec& spec, const std::string& text, const std::string& context) {
  switch (spec.type) {
    case ParamType::Number:
    case ParamType::Integer: {
      double value = 0;
      if (!parseDouble(text, value)) throw ParameterError(context + ": '" + text + "' is not a number");
      return value;
    }
    case ParamType::Boolean:
      if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
      if (text == "false" || text == "0" || text == "no" || text == "off") return false;
      throw ParameterError(context + ": '" + text + "' is not true or false");
    case ParamType::Choice: return text;
    case ParamType::Points: return parsePoints(text, context);
  }
  return text;
}

}  // namespace

TransferStep parseStepArgument(std::string_view argument) {
  const std::string whole = "--step '" + std::string(argument) + "'";
  auto colon = argument.find(':');
  TransferStep step;
  step.op = trim(argument.substr(0, colon));
  if (step.op.empty()) throw ParameterError(whole + ": missing the operation name (e.g. gaussian:sigma=1.5)");
  const OperationInfo* info = &operationOrThrow(step.op, whole);
  if (colon != std::string_view::npos) {
    for (const std::string& assignment : splitAssignments(argument.substr(colon + 1), whole)) {
      if (assignment.empty()) continue;
      auto equals = assignment.find('=');
      if (equals == std::string::npos)
        throw ParameterError(whole + ": '" + assignment + "' is not key=value");
      std::string name = trim(assignment.substr(0, equals));
      std::string text = trim(assignment.substr(equals + 1));
      const ParamSpec* spec = nullptr;
      for (const auto& candidate : info->params)
        if (candidate.name == name) spec = &candidate;
      std::string context = whole + ": " + name;
      if (name == "enabled") {
        step.enabled = std::get<bool>(parseValue(ParamSpec{.name = "enabled", .type = ParamType::Boolean}, text, context));
        continue;
      }
      if (!spec) {
        std::string names;
        for (const auto& candidate : info->params) names += (names.empty() ? "" : ", ") + candidate.name;
        throw ParameterError(whole + ": unknown parameter '" + name + "' of " + step.op +
                             (names.empty() ? " (it takes none)" : " (expected " + names + ")"));
      }
      if (step.params.count(name)) throw ParameterError(context + ": given twice");
      step.params[name] = parseValue(*spec, text, context);
    }
  }
  try {
    validateStep(step, "");
  } catch (const ParameterError& error) {
    // "--step 'median:size=9': size: ..." -- the argument, then the parameter, as above.
    std::string message = error.what();
    if (message.rfind('/', 0) == 0) message.erase(0, 1);
    // A whole-step error (a required parameter missing) is placed at " (op)", which the
    // argument already names.
    const std::string stepPlace = " (" + step.op + "): ";
    if (message.rfind(stepPlace, 0) == 0) message.erase(0, stepPlace.size());
    throw ParameterError(whole + ": " + message);
  }
  return step;
}

std::string formatStep(const TransferStep& step) {
  std::string text = step.op;
  char separator = ':';
  for (const auto& [name, value] : step.params) {
    text += separator;
    separator = ',';
    const auto* choiceName = std::get_if<std::string>(&value);
    text += name + "=" + (choiceName ? *choiceName : toJson(value).dump());
  }
  if (!step.enabled) text += std::string(1, separator) + "enabled=false";
  return text;
}

}  // namespace fathom
