#include "exporters/mapping_file.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/text.hpp"

namespace reachdb {

Result<std::vector<MappingOverride>> parse_mapping(std::string_view json_text,
                                                   std::string_view file_name) {
    const std::string shown = printable(file_name);
    const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
    if (j.is_discarded() || !j.is_object())
        return corrupt_error(cat(shown,
                                 ": is not a JSON object of reachdb joint names to bone "
                                 "names (docs/retarget.md)"));
    std::vector<MappingOverride> out;
    for (const auto& [key, value] : j.items()) {
        const int joint = joint_index(key);
        if (joint < 0) {
            std::string valid;
            for (std::string_view n : kJointNames) valid += cat(valid.empty() ? "" : ", ", n);
            return Error{
                cat(shown, ": ", quote(key), " is not a reachdb joint: valid are ", valid)};
        }
        if (value.is_null() && !is_optional_joint(joint))
            return Error{cat(shown, ": ", key,
                             " needs a bone: only Spine1, Neck, the shoulders and the toes may "
                             "be null")};
        if (!value.is_null() && (!value.is_string() || value.get<std::string>().empty()))
            return Error{cat(shown, ": the value of ", key,
                             " is not a bone name: valid are a non-empty string or null")};
        out.push_back({joint, value.is_null() ? std::string() : value.get<std::string>()});
    }
    return out;
}

Result<std::vector<MappingOverride>> read_mapping_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return io_error(cat(printable(path.string()), ": cannot be opened"));
    std::ostringstream text;
    text << in.rdbuf();
    if (!in.good() && !in.eof()) return io_error(cat(printable(path.string()), ": cannot be read"));
    return parse_mapping(text.str(), path.string());
}

}  // namespace reachdb
