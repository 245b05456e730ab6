#pragma once
// The files of the live view's page (launch/view_page/), embedded into the executable at build
// time by launch/embed_view_page.cmake: the page needs nothing from the network or the install.

#include <string_view>
#include <vector>

namespace hpp {

struct ViewAsset {
  std::string_view name;          // "index.html", "app.js", "style.css"
  std::string_view content_type;
  std::string_view text;
};

const std::vector<ViewAsset>& ViewAssets();

}  // namespace hpp
