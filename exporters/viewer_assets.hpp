#pragma once
// The files the viewer page is made of, built into the binary (so `reachdb
// view` needs no files at run time and the page fetches nothing): the page
// template exporters/viewer_page.html, and three.js with its OrbitControls
// from Debian's libjs-three (r111, UMD builds that define the global THREE;
// paths set in exporters/CMakeLists.txt).
#include <string_view>

namespace reachdb {

std::string_view viewer_template_html();
std::string_view three_js();
std::string_view orbit_controls_js();

}  // namespace reachdb
