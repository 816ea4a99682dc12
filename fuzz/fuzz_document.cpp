// libFuzzer entry for transfer-function documents as a server receives them: text, parsed as
// JSON, then read as a document. Beyond not crashing, a document that is accepted must survive
// its own round trip (parseTransferFunction(toJson(tf)) == tf); a difference is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "fathom/core/Error.h"
#include "fathom/document/TransferFunction.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  nlohmann::json document = nlohmann::json::parse(data, data + size, nullptr, false);
  if (document.is_discarded()) return 0;
  fathom::TransferFunction tf;
  try {
    tf = fathom::parseTransferFunction(document, "fuzz.json");
  } catch (const fathom::Error&) {
    return 0;
  }
  if (!(fathom::parseTransferFunction(fathom::toJson(tf), "round trip") == tf)) std::abort();
  return 0;
}
