#pragma once
// The three ways to evaluate a chain (docs/evaluation.md). They differ only in when and how much
// is computed; all give bit-identical values.
#include <string>
#include <string_view>

namespace fathom {

enum class EvaluationMode {
  Reconstruct,  // whole intermediate volumes, step by step
  Integrated,   // only the requested region, each step asked for exactly what it needs, brick-cached
  Hybrid,       // groups of steps materialized once, the rest integrated
};

std::string_view toString(EvaluationMode mode);
// "reconstruct", "integrated", "hybrid"; throws ParameterError otherwise.
EvaluationMode evaluationModeFromString(std::string_view name);

// Parses a memory size: "1073741824", "512M", "2G", "1.5GiB", "25%" (of physical memory).
// Throws ParameterError naming `what` on anything else.
uint64_t parseMemorySize(std::string_view text, std::string_view what = "--memory");
// The default cache budget: a quarter of physical memory (1 GiB when unknown).
uint64_t defaultMemoryBudget();

}  // namespace fathom
