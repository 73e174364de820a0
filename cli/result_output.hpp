#pragma once
// What a command prints as its results, on stdout: lines for people, or with
// --json one JSON object with the same facts (for scripts), printed when the
// command finishes. Progress and warnings stay on stderr either way.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/json_text.hpp"

namespace reachdb::cli {

class ResultOutput {
  public:
    explicit ResultOutput(bool json) : json_(json) {}
    ResultOutput(const ResultOutput&) = delete;
    ResultOutput& operator=(const ResultOutput&) = delete;

    bool json_mode() const { return json_; }
    // The JSON object's fields (filled in either mode; printed only with --json).
    nlohmann::ordered_json& fields() { return fields_; }
    // A line for people, printed at once unless --json.
    void line(const std::string& text) {
        if (!json_) std::cout << text << "\n";
    }
    // With --json, the object; call once, last.
    void finish() {
        if (json_) std::cout << json_text(fields_) << "\n";
        std::cout.flush();
    }

  private:
    bool json_;
    nlohmann::ordered_json fields_ = nlohmann::ordered_json::object();
};

inline void add_json_flag(CLI::App* cmd, bool& json) {
    cmd->add_flag("--json", json, "Print the results as one JSON object");
}

}  // namespace reachdb::cli
