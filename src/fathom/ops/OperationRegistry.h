#pragma once
// The catalog of operations by stable name. Each operation file registers its factory in
// OperationRegistry.cpp's table; nothing else lists operations.
#include <memory>
#include <string_view>
#include <vector>

#include "fathom/ops/Operation.h"

namespace fathom {

// Every operation's description, in catalog order.
std::vector<const OperationInfo*> allOperations();

// The description of `name`, or nullptr.
const OperationInfo* findOperation(std::string_view name);

// Validates `given` against the operation's specs (ParameterError naming `context` and the
// parameter) and builds the operation. Throws ParameterError for an unknown name.
std::unique_ptr<Operation> createOperation(std::string_view name, const ParamMap& given, const SourceInfo& source,
                                           const std::string& context);

}  // namespace fathom
