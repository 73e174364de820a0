#pragma once
// String building for messages (GCC 12 has no std::format).
#include <sstream>
#include <string>

namespace reachdb {

template <class... Parts>
std::string cat(const Parts&... parts) {
    std::ostringstream out;
    (out << ... << parts);
    return out.str();
}

}  // namespace reachdb
