#include "fathom/server/UiAssets.h"

#include <algorithm>

namespace fathom {

const UiAsset* findUiAsset(std::string_view path) {
  auto assets = uiAssets();
  auto found = std::find_if(assets.begin(), assets.end(), [&](const UiAsset& asset) { return asset.path == path; });
  return found == assets.end() ? nullptr : &*found;
}

std::string_view uiContentType(std::string_view path) {
  auto endsWith = [&](std::string_view suffix) { return path.size() >= suffix.size() && path.substr(path.size() - suffix.size()) == suffix; };
  if (endsWith(".html")) return "text/html; charset=utf-8";
  if (endsWith(".js") || endsWith(".mjs")) return "text/javascript; charset=utf-8";
  if (endsWith(".css")) return "text/css; charset=utf-8";
  if (endsWith(".svg")) return "image/svg+xml";
  if (endsWith(".png")) return "image/png";
  if (endsWith(".json")) return "application/json";
  if (endsWith(".ico")) return "image/x-icon";
  return "application/octet-stream";
}

}  // namespace fathom
