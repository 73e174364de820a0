// reachdb view: motions of a library as one self-contained HTML page that
// plays them in 3D (exporters/viewer_html.hpp; docs/export.md, "Previews").
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/motion_filter_options.hpp"
#include "cli/result_output.hpp"
#include "core/text.hpp"
#include "db/imported_clip.hpp"
#include "db/library.hpp"
#include "db/motion_columns.hpp"
#include "db/motion_store.hpp"
#include "exporters/clip_names.hpp"
#include "exporters/viewer_html.hpp"

namespace reachdb::cli {

namespace {

struct ViewOptions {
    std::string library;
    std::vector<std::string> ids;
    std::string out;
    bool json = false;
};

ViewerClip viewer_clip(db::Library& lib, const db::MotionSummary& m) {
    ViewerClip c;
    c.id = m.id;
    // The stem `reachdb export` names this motion's clip files with.
    c.title = reach_clip_stem(m.id, m.height_m, m.velocity_mps, m.goal_ws);
    c.source = source_name(m.source);
    c.hand = hand_name(m.hand);
    for (const db::MetricColumn& col : db::kMetricColumns)
        c.figures.push_back({std::string(col.output_name), m.metrics.*col.field});
    c.motion = unwrap(db::read_motion(lib, m.id)).record.motion;
    return c;
}

void run_view(const ViewOptions& o, const MotionFilterOptions& filters) {
    auto lib = unwrap(db::Library::open(o.library, {.access = db::Access::kReadOnly}));
    std::vector<db::MotionSummary> rows =
        unwrap(select_motions(lib, o.ids, filters, "view", std::cin));
    ViewerPage page;
    page.title = std::filesystem::path(o.library).filename().string();
    for (const db::MotionSummary& m : rows) {
        if (m.source == MotionSource::kImported) {
            const auto file = db::read_imported_file(lib, m.id);
            page.notes.push_back(cat("motion ", m.id,
                                     file ? cat(" (", file->file_name, ")") : std::string(),
                                     ": an imported clip, not played (the viewer plays generated "
                                     "and network reaches)"));
            continue;
        }
        if (page.clips.size() == kMaxViewerClips) {
            const std::string note =
                cat(rows.size(), " motions selected: the page plays the first ", kMaxViewerClips,
                    " (choose others with --ids, --limit or the filters)");
            std::cerr << "reachdb: " << note << "\n";
            page.notes.push_back(note);
            break;
        }
        page.clips.push_back(viewer_clip(lib, m));
    }
    if (page.clips.empty())
        fail(Error{cat("no clip to play: every selected motion (", rows.size(),
                       ") is an imported clip; the viewer plays generated and network reaches: "
                       "select them with --source ground-truth or network")});
    check(write_viewer_html(o.out, page));
    ResultOutput out(o.json);
    out.line(cat("reachdb: wrote ", page.clips.size(), page.clips.size() == 1 ? " clip" : " clips",
                 " to ", o.out));
    out.fields() = {{"html", o.out}, {"clips", page.clips.size()}};
    out.finish();
}

}  // namespace

void add_view_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "view",
        "Write an HTML page that plays motions in 3D\nSelf-contained: three.js is inlined, "
        "nothing is fetched when it is opened");
    auto o = std::make_shared<ViewOptions>();
    cmd->add_option("library", o->library, "Library file")->required();
    cmd->add_option("-o,--out", o->out, "HTML file to write")->required();
    add_json_flag(cmd, o->json);
    cmd->add_option("--ids", o->ids, "Motion ids (commas or spaces; - reads them from stdin)");
    auto filters = add_motion_filter_options(cmd);
    cmd->callback([o, filters] { run_view(*o, *filters); });
}

}  // namespace reachdb::cli
