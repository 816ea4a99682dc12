#include "fathom/pipeline/EvaluationMode.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"

namespace fathom {

std::string_view toString(EvaluationMode mode) {
  switch (mode) {
    case EvaluationMode::Reconstruct: return "reconstruct";
    case EvaluationMode::Integrated: return "integrated";
    case EvaluationMode::Hybrid: return "hybrid";
  }
  return "?";
}

EvaluationMode evaluationModeFromString(std::string_view name) {
  if (name == "reconstruct") return EvaluationMode::Reconstruct;
  if (name == "integrated") return EvaluationMode::Integrated;
  if (name == "hybrid") return EvaluationMode::Hybrid;
  throw ParameterError("--eval: unknown evaluation mode '" + std::string(name) +
                       "' (expected reconstruct, integrated or hybrid)");
}

uint64_t parseMemorySize(std::string_view text, std::string_view what) {
  std::string value(text);
  auto bad = [&]() {
    return ParameterError(std::string(what) + ": '" + value +
                          "' is not a memory size (bytes, or a number with K, M, G, T, or a percentage of RAM)");
  };
  if (value.empty()) throw bad();
  char* end = nullptr;
  double number = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || !std::isfinite(number) || number < 0) throw bad();
  std::string suffix(end);
  for (auto& c : suffix) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (suffix.size() > 1 && suffix.back() == 'B') suffix.pop_back();  // "GB", "GIB"
  if (suffix.size() > 1 && suffix.back() == 'I') suffix.pop_back();
  double scale = 1;
  if (suffix.empty() || suffix == "B") scale = 1;
  else if (suffix == "K") scale = 1024.0;
  else if (suffix == "M") scale = 1024.0 * 1024;
  else if (suffix == "G") scale = 1024.0 * 1024 * 1024;
  else if (suffix == "T") scale = 1024.0 * 1024 * 1024 * 1024;
  else if (suffix == "%") {
    uint64_t total = totalMemoryBytes();
    if (total == 0) throw ParameterError(std::string(what) + ": the physical memory size is unknown; give bytes");
    if (number > 100) throw bad();
    scale = double(total) / 100.0;
  } else {
    throw bad();
  }
  return uint64_t(number * scale);
}

uint64_t defaultMemoryBudget() {
  uint64_t total = totalMemoryBytes();
  return total ? total / 4 : uint64_t(1) << 30;
}

}  // namespace fathom
