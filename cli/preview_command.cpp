// reachdb preview: motions of a library as a keyframe filmstrip PNG (one row
// per motion: a contact sheet for several), selected by id or by the query
// filters, drawn by exporters/preview_png.hpp (docs/export.md, "Previews").
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/motion_filter_options.hpp"
#include "cli/result_output.hpp"
#include "core/text.hpp"
#include "db/imported_clip.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"
#include "exporters/preview_png.hpp"

namespace reachdb::cli {

namespace {

// Rows of one sheet: 24 rows of 318 px are a 7,600 px tall PNG, about as
// much as an image viewer shows legibly.
constexpr std::size_t kMaxSheetRows = 24;

struct PreviewOptions {
    std::string library;
    std::vector<std::string> ids;
    std::string out;
    std::string view = "three-quarter";
    bool plot = false, gaze = false;
    bool json = false;
};

double view_yaw_deg(const std::string& view) {
    if (view == "three-quarter") return kThreeQuarterViewYawDeg;
    if (view == "side") return kSideViewYawDeg;
    fail(Error{cat("--view '", view, "' is not a view: valid are three-quarter and side")});
}

void run_preview(const PreviewOptions& o, const MotionFilterOptions& filters) {
    StripOptions strip;
    strip.view_yaw_deg = view_yaw_deg(o.view);
    strip.draw_plot = o.plot;
    strip.draw_gaze = o.gaze;
    auto lib = unwrap(db::Library::open(o.library, {.access = db::Access::kReadOnly}));
    std::vector<db::MotionSummary> rows =
        unwrap(select_motions(lib, o.ids, filters, "draw", std::cin));
    if (rows.size() > kMaxSheetRows) {
        std::cerr << "reachdb: " << rows.size() << " motions selected: the sheet shows the first "
                  << kMaxSheetRows << " (choose others with --ids, --limit or the filters)\n";
        rows.resize(kMaxSheetRows);
    }
    std::vector<Motion> motions;
    for (const db::MotionSummary& m : rows) {
        if (m.source == MotionSource::kImported) {
            const auto file = db::read_imported_file(lib, m.id);
            fail(Error{cat("motion ", m.id, " is an imported clip",
                           file ? cat(" (", file->file_name, ")") : std::string(),
                           ": preview draws generated and network reaches; select them with "
                           "--source ground-truth or --source network")});
        }
        motions.push_back(unwrap(db::read_motion(lib, m.id)).record.motion);
        strip.row_titles.push_back(cat("motion ", m.id, " (", source_name(m.source), ")"));
    }
    check(write_keyframe_strip_png(o.out, motions, strip));
    ResultOutput out(o.json);
    out.line(cat("reachdb: drew ", motions.size(), motions.size() == 1 ? " motion" : " motions",
                 " to ", o.out));
    out.fields() = {{"png", o.out}, {"motions", motions.size()}};
    out.finish();
}

}  // namespace

void add_preview_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("preview",
                                   "Draw motions as keyframe filmstrips in a PNG\nOne row per "
                                   "motion (a contact sheet for several), the goal marked");
    auto o = std::make_shared<PreviewOptions>();
    cmd->add_option("library", o->library, "Library file")->required();
    cmd->add_option("-o,--out", o->out, "PNG file to write")->required();
    add_json_flag(cmd, o->json);
    cmd->add_option("--ids", o->ids, "Motion ids (commas or spaces; - reads them from stdin)");
    cmd->add_flag("--plot", o->plot,
                  "Add the palm path and its speed profile beside minimum jerk to each row");
    cmd->add_flag("--gaze", o->gaze,
                  "Draw where the head faces (green) beside the line from the eyes to the goal");
    cmd->add_option("--view", o->view, "Camera: three-quarter (front right) or side (right)")
        ->capture_default_str();
    auto filters = add_motion_filter_options(cmd);
    cmd->callback([o, filters] { run_preview(*o, *filters); });
}

}  // namespace reachdb::cli
