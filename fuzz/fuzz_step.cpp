// libFuzzer entry for the command line's --step strings. An accepted step must print as a string
// that reads back as the same step (formatStep is what messages and --stats show).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fathom/core/Error.h"
#include "fathom/pipeline/Chain.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fathom::TransferStep step;
  try {
    step = fathom::parseStepArgument(std::string_view(reinterpret_cast<const char*>(data), size));
    fathom::validateStep(step, "/steps/0");
  } catch (const fathom::Error&) {
    return 0;
  }
  if (!(fathom::parseStepArgument(fathom::formatStep(step)) == step)) std::abort();
  return 0;
}
