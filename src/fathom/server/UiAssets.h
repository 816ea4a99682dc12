#pragma once
// The explorer page's files (ui/), embedded in the binary at build time
// (cmake/EmbedFiles.cmake), so the server needs no files, network or CDN at run time.
#include <span>
#include <string_view>

namespace fathom {

struct UiAsset {
  std::string_view path;  // relative to ui/, e.g. "index.html", "app.js"
  std::string_view bytes;
};

std::span<const UiAsset> uiAssets();
// The asset at `path`, or null.
const UiAsset* findUiAsset(std::string_view path);
// By extension: text/html, text/javascript, text/css, image/svg+xml, ...
std::string_view uiContentType(std::string_view path);

}  // namespace fathom
