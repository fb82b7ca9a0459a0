#pragma once
// The browser view's files (components/station/web/), embedded at build time: the station
// serves them itself, nothing is fetched from the internet.
#include <string_view>

namespace peral::station {

struct WebAsset {
  std::string_view path;  ///< "/index.html"
  std::string_view content_type;
  std::string_view body;
};

const WebAsset* find_web_asset(std::string_view path);

}  // namespace peral::station
