#pragma once
// JSON text of data read from a library: a name stored before names were
// checked at the door (core/utf8.hpp) may hold bytes that are not UTF-8,
// which nlohmann::json refuses to dump (type_error 316); they are written
// as U+FFFD instead, so info --json, query --json and manifests never abort.
#include <nlohmann/json.hpp>
#include <string>

namespace reachdb::cli {

// Indented by 2, without a trailing newline; for json and ordered_json alike
// (a conversion would sort an ordered_json's keys).
template <class Json>
std::string json_text(const Json& j) {
    return j.dump(2, ' ', false, Json::error_handler_t::replace);
}

}  // namespace reachdb::cli
