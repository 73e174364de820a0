#include "cli/training_source.hpp"

#include <chrono>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "core/text.hpp"

namespace reachdb::cli {

void add_training_filter_options(CLI::App* cmd, TrainingFilter& f) {
    const std::string g = "Training data";
    cmd->add_option("--height", f.height,
                    "Only body heights in MIN:MAX metres (either end may be empty)")
        ->group(g);
    cmd->add_option("--velocity", f.velocity, "Only reach velocities in MIN:MAX m/s")->group(g);
    cmd->add_option("--tag", f.tags, "Only motions with this tag (repeat for all of several)")
        ->group(g)
        ->allow_extra_args(false);
    cmd->add_option("--limit", f.limit, "Only the first N ground-truth motions (by id)")->group(g);
}

std::vector<std::string> training_filter_arguments(const TrainingFilter& f) {
    std::vector<std::string> args;
    if (!f.height.empty()) args.insert(args.end(), {"--height", f.height});
    if (!f.velocity.empty()) args.insert(args.end(), {"--velocity", f.velocity});
    for (const std::string& tag : f.tags) args.insert(args.end(), {"--tag", tag});
    if (!f.limit.empty()) args.insert(args.end(), {"--limit", f.limit});
    return args;
}

std::string training_label(const std::string& library_path, const TrainingFilter& f) {
    nlohmann::json j = {
        {"library", library_path}, {"source", "ground-truth"}, {"split", "library"}};
    if (!f.height.empty()) j["height"] = f.height;
    if (!f.velocity.empty()) j["velocity"] = f.velocity;
    if (!f.tags.empty()) j["tags"] = f.tags;
    if (!f.limit.empty()) j["limit"] = f.limit;
    return j.dump();
}

TrainingFilter filter_from_label(const std::string& label) {
    TrainingFilter f;
    if (!nlohmann::json::accept(label)) return f;
    const auto j = nlohmann::json::parse(label);
    if (!j.is_object()) return f;
    auto text = [&](const char* key) {
        return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
    };
    f.height = text("height");
    f.velocity = text("velocity");
    f.limit = text("limit");
    if (j.contains("tags") && j["tags"].is_array())
        for (const auto& t : j["tags"])
            if (t.is_string()) f.tags.push_back(t.get<std::string>());
    return f;
}

TrainingSet load_training_set(const std::string& library_path, const TrainingFilter& f) {
    const auto start = std::chrono::steady_clock::now();
    std::optional<db::Query> query;
    if (!f.empty()) {
        MotionFilterOptions o;
        o.height = f.height;
        o.velocity = f.velocity;
        o.tags = f.tags;
        o.limit = f.limit;
        query = unwrap(to_query(o));
    }
    auto lib = unwrap(db::Library::open(library_path, {.access = db::Access::kReadOnly}));
    auto data = db::load_training_data(lib, query);
    if (!data) fail(Error{cat(library_path, ": ", data.error().message), data.error().kind});
    if (data->motions.empty())
        fail(Error{cat(library_path, " has no ground-truth motions",
                       f.empty() ? "" : " matching the filters",
                       ": generate some with `reachdb generate`")});
    auto split = db::library_split(*data);
    if (!split)
        fail(Error{cat(library_path, ": ", data->motions.size(),
                       " ground-truth motions: ", split.error().message),
                   split.error().kind});
    auto dataset = nn::make_chain_dataset(data->motions);
    if (!dataset)
        fail(Error{cat(library_path, ": ", dataset.error().message), dataset.error().kind});
    TrainingSet set{std::move(*data), std::move(*dataset), std::move(*split), 0};
    set.load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return set;
}

}  // namespace reachdb::cli
