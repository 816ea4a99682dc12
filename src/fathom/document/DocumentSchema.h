#pragma once
// What a front end needs to know about the document without reading code, all generated from the
// operations' ParamSpecs and the setting tables: the JSON Schema of a transfer-function document
// (schema/transfer-function.schema.json is this, written by `fathom schema`), and the catalog of
// operations, coloring and render settings and render modes that `fathom ops --json`,
// `fathom settings --json` and the explorer's /api/schema serve.
#include <nlohmann/json.hpp>

namespace fathom {

nlohmann::json transferFunctionSchema();

// {"fathom": 1, "operations": [{name, kind, help, params: [...]}, ...]}
nlohmann::json operationsCatalog();
// {"fathom": 1, "modes": [{name, help}], "coloring": [setting...], "render": [setting...]}
nlohmann::json settingsCatalog();

}  // namespace fathom
