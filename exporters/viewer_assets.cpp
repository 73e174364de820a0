#include "exporters/viewer_assets.hpp"

// Each file's bytes between two symbols, by the assembler's .incbin (the
// paths are compile definitions; CMake's OBJECT_DEPENDS rebuilds this file
// when one changes).
#define REACHDB_INCBIN(name, path)                                                   \
    asm(".section .rodata\n.balign 16\n.global " #name "_begin\n" #name              \
        "_begin:\n"                                                                  \
        ".incbin \"" path "\"\n.global " #name "_end\n" #name "_end:\n.previous\n"); \
    extern "C" const char name##_begin[];                                            \
    extern "C" const char name##_end[];

REACHDB_INCBIN(reachdb_viewer_page, REACHDB_VIEWER_PAGE_HTML)
REACHDB_INCBIN(reachdb_three_js, REACHDB_THREE_JS)
REACHDB_INCBIN(reachdb_orbit_controls_js, REACHDB_ORBIT_CONTROLS_JS)

namespace reachdb {

std::string_view viewer_template_html() {
    return {reachdb_viewer_page_begin,
            static_cast<std::size_t>(reachdb_viewer_page_end - reachdb_viewer_page_begin)};
}

std::string_view three_js() {
    return {reachdb_three_js_begin,
            static_cast<std::size_t>(reachdb_three_js_end - reachdb_three_js_begin)};
}

std::string_view orbit_controls_js() {
    return {
        reachdb_orbit_controls_js_begin,
        static_cast<std::size_t>(reachdb_orbit_controls_js_end - reachdb_orbit_controls_js_begin)};
}

}  // namespace reachdb
