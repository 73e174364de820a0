#pragma once
// The model file of the commands that synthesize (synth, sweep, eval): the
// one given, else $REACHDB_MODEL, else the chain shipped in the source
// tree's models/ (models/README.md says how it was trained).
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli/command_failed.hpp"
#include "core/nn/network_chain.hpp"
#include "core/text.hpp"

namespace reachdb::cli {

inline std::string model_or_default(const std::string& given) {
    if (!given.empty()) return given;
    const char* env = std::getenv("REACHDB_MODEL");
    const std::string path = env && *env ? env : REACHDB_DEFAULT_MODEL;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        fail(io_error(cat("no model given and the default '", path, "' is missing",
                          env && *env ? " ($REACHDB_MODEL)" : "",
                          ": pass --model FILE (reachdb train makes one)")));
    return path;
}

// --weights of train and eval: float32 or float16.
inline nn::WeightPrecision weights_option(const std::string& text) {
    auto precision = nn::parse_weight_precision(text);
    if (!precision)
        fail(Error{cat("--weights '", text, "' is invalid: valid is float32 or float16")});
    return *precision;
}

}  // namespace reachdb::cli
