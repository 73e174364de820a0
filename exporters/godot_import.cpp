#include "exporters/godot_import.hpp"

#include "core/text.hpp"

namespace reachdb {

std::string godot_import_settings(double fps) {
    // Godot fills the remaining [remap], [deps] and [params] keys with its
    // defaults when it imports and rewrites the file (Godot 3.2.3 checked:
    // tests/godot).
    return cat("[remap]\n\nimporter=\"scene\"\ntype=\"PackedScene\"\n\n[params]\n\n",
               "animation/import=true\nanimation/fps=", fps,
               "\nanimation/optimizer/enabled=false\n");
}

}  // namespace reachdb
