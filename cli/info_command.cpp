// reachdb info: what a library holds: counts by source, parameter ranges,
// metric distributions (min / median / p95 / max), models, sweeps, tags, jobs.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/json_text.hpp"
#include "db/library.hpp"
#include "db/library_info.hpp"
#include "db/query.hpp"

namespace reachdb::cli {

namespace {

struct InfoOptions {
    std::string library = std::string(db::kDefaultLibraryPath);
    bool json = false;
};

std::string number(double v) {
    if (std::isnan(v)) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

std::string unit_of(const std::string& field) {
    for (const auto& f : db::query_fields())
        if (f.name == field) return std::string(f.unit);
    return "";
}

void print_distributions(std::ostream& out, const char* title,
                         const std::vector<std::pair<std::string, db::Distribution>>& rows) {
    char line[160];
    std::snprintf(line, sizeof line, "%-26s %9s %10s %10s %10s %10s\n", title, "count", "min",
                  "median", "p95", "max");
    out << line;
    for (const auto& [name, d] : rows) {
        const std::string u = unit_of(name);
        const std::string label = u.empty() ? name : name + " (" + u + ")";
        std::snprintf(line, sizeof line, "  %-24s %9lld %10s %10s %10s %10s\n", label.c_str(),
                      static_cast<long long>(d.count), number(d.min).c_str(),
                      number(d.median).c_str(), number(d.p95).c_str(), number(d.max).c_str());
        out << line;
    }
}

nlohmann::ordered_json to_json(const std::vector<std::pair<std::string, db::Distribution>>& rows) {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    auto num = [](double v) {
        return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
    };
    for (const auto& [name, d] : rows)
        o[name] = {{"count", d.count},
                   {"min", num(d.min)},
                   {"median", num(d.median)},
                   {"p95", num(d.p95)},
                   {"max", num(d.max)}};
    return o;
}

nlohmann::ordered_json to_json(const std::vector<db::LibraryInfo::Named>& rows,
                               const char* detail) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& r : rows)
        a.push_back(
            {{"id", r.id}, {"name", r.name}, {detail, r.detail}, {"motions", r.motion_count}});
    return a;
}

void run_info(const InfoOptions& o) {
    auto lib = unwrap(db::Library::open(o.library, {.access = db::Access::kReadOnly}));
    auto info = unwrap(db::library_info(lib));
    auto& out = std::cout;
    if (o.json) {
        nlohmann::ordered_json j;
        j["library"] = info.path;
        j["schema_version"] = info.schema_version;
        j["motions"] = info.motion_count;
        j["by_source"] = info.count_by_source;
        j["by_hand"] = info.count_by_hand;
        j["parameters"] = to_json(info.parameters);
        j["metrics"] = to_json(info.metrics);
        j["models"] = to_json(info.models, "sha256");
        j["sweeps"] = to_json(info.sweeps, "config");
        j["tags"] = to_json(info.tags, "detail");
        j["jobs"] = to_json(info.jobs, "progress");
        out << json_text(j) << '\n';
        return;
    }
    out << info.path << ": schema version " << info.schema_version << ", " << info.motion_count
        << " motion" << (info.motion_count == 1 ? "" : "s") << '\n';
    // The first three always; a blending method's when the library holds its motions.
    for (MotionSource s : kMotionSources) {
        const std::string source(source_name(s));
        auto it = info.count_by_source.find(source);
        const int64_t count = it == info.count_by_source.end() ? 0 : it->second;
        const bool blended =
            s == MotionSource::kKnn || s == MotionSource::kRbf || s == MotionSource::kBarycentric;
        if (blended && count == 0) continue;
        out << "  " << source << ": " << count << '\n';
    }
    for (const char* hand : {"right", "left"}) {
        auto it = info.count_by_hand.find(hand);
        out << "  " << hand << " hand: " << (it == info.count_by_hand.end() ? 0 : it->second)
            << '\n';
    }
    print_distributions(out, "parameters", info.parameters);
    print_distributions(out, "metrics", info.metrics);
    auto list = [&](const char* title, const std::vector<db::LibraryInfo::Named>& rows,
                    const char* unit) {
        out << title << ": " << (rows.empty() ? "none" : "") << '\n';
        for (const auto& r : rows)
            out << "  " << r.id << "  " << r.name << "  " << r.motion_count << ' ' << unit
                << (r.detail.empty() ? "" : "  " + r.detail.substr(0, 72)) << '\n';
    };
    list("models", info.models, "motions");
    list("sweeps", info.sweeps, "motions");
    list("tags", info.tags, "motions");
    out << "jobs: " << (info.jobs.empty() ? "none" : "") << '\n';
    for (const auto& j : info.jobs)
        out << "  " << j.id << "  " << j.name << "  " << j.detail << '\n';
}

}  // namespace

void add_info_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "info", "Summarise a library: counts, parameter ranges, metrics, models, sweeps");
    auto o = std::make_shared<InfoOptions>();
    cmd->add_option("library", o->library, "Library file")->capture_default_str();
    cmd->add_flag("--json", o->json, "Print JSON");
    cmd->callback([o] { run_info(*o); });
}

}  // namespace reachdb::cli
