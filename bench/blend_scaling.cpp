// blend_scaling LIBRARY MODEL OUT_PREFIX [REQUESTS] [SIZES]: the chain, the
// generator and the classic blending methods (core/blend) on held-out
// requests of a ground-truth library, over the size of the example library
// (SIZES, comma-separated, default 1000,10000,all; the examples are the
// first N training motions by id) and over the parameters that vary (goal
// only: height 1.70-1.80 m and velocity 1.0-1.4 m/s; goal + height: the
// velocity band only; all: goal + height + velocity). Held out: the
// library's own split (the model's validation split when it was trained on
// LIBRARY with it); the first REQUESTS (default 300) of them in each
// regime, ground truth made afresh by the generator. Per method: pose MSE,
// final hand error, mean joint error, time per motion, raw and after the IK;
// memory of the examples (keyframes + the method's index) or of the
// network's weights. Writes OUT_PREFIX.md, .json, -error.png, -time.png.
// Run it on one core (OMP_NUM_THREADS=1): the figures are per motion.
#include <cairo.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/blend/blend_method.hpp"
#include "core/blend/generator_maker.hpp"
#include "core/nn/chain_evaluation.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/measured_synthesis.hpp"
#include "core/nn/synthesis_evaluation.hpp"
#include "db/library.hpp"
#include "db/training_data.hpp"
#include "exporters/model_file.hpp"

using namespace reachdb;
using nlohmann::json;

namespace {

template <typename T>
T must(Result<T> r, const char* what) {
    if (!r) {
        std::cerr << "blend_scaling: " << what << ": " << r.error().message << "\n";
        std::exit(2);
    }
    return std::move(r).value();
}

struct Regime {
    std::string name;
    bool band_height, band_velocity;
    bool in(const ReachParams& p) const {
        return (!band_height || (p.height_m >= 1.70 && p.height_m <= 1.80)) &&
               (!band_velocity || (p.velocity_mps >= 1.0 && p.velocity_mps <= 1.4));
    }
};

struct Row {
    std::string regime, method;
    long examples = 0;
    double memory_mb = NAN;
    nn::SynthesisEvaluation e;
};

json spread(const nn::Spread& s) { return {{"mean", s.mean}, {"p95", s.p95}, {"max", s.max}}; }
json summary(const nn::MotionErrorSummary& s) {
    return {{"motions", s.motions},
            {"failed", s.failed},
            {"pose_mse", spread(s.pose_mse)},
            {"hand_position_m", spread(s.hand_position_m)},
            {"hand_rotation_rad", spread(s.hand_rotation_rad)},
            {"joint_position_m", spread(s.joint_position_m)},
            {"foot_slide_m", spread(s.foot_slide_m)},
            {"collision_rate", s.collision_rate},
            {"limit_violation_rate", s.limit_violation_rate},
            {"jerk_mps3", spread(s.jerk_mps3)},
            {"seconds_per_motion", s.seconds_per_motion}};
}

std::string f(double v, int digits) {
    if (!std::isfinite(v)) return "-";
    std::ostringstream o;
    o << std::fixed << std::setprecision(digits) << v;
    return o.str();
}
std::string e3(double v) {
    if (!std::isfinite(v)) return "-";
    std::ostringstream o;
    o << std::scientific << std::setprecision(2) << v;
    return o.str();
}

// A log-log plot of one figure against the example count, one line per
// blending method, the network and the generator as horizontal references.
void plot(const std::vector<Row>& rows, const std::string& regime, const std::string& title,
          const std::string& unit, double (*figure)(const Row&), const std::string& path) {
    const int w = 720, h = 460, left = 80, right = 170, top = 40, bottom = 60;
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t* c = cairo_create(s);
    cairo_set_source_rgb(c, 1, 1, 1);
    cairo_paint(c);
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (const Row& r : rows) {
        if (r.regime != regime) continue;
        const double y = figure(r);
        if (!(y > 0)) continue;
        ymin = std::min(ymin, y), ymax = std::max(ymax, y);
        if (r.examples > 0)
            xmin = std::min(xmin, double(r.examples)), xmax = std::max(xmax, double(r.examples));
    }
    if (!(xmax > xmin)) xmax = xmin * 10;
    ymin = std::pow(10, std::floor(std::log10(ymin)));
    ymax = std::pow(10, std::ceil(std::log10(ymax)));
    if (!(ymax > ymin)) ymax = ymin * 10;
    const auto X = [&](double x) {
        return left + (w - left - right) * (std::log10(x) - std::log10(xmin)) /
                          (std::log10(xmax) - std::log10(xmin));
    };
    const auto Y = [&](double y) {
        return h - bottom -
               (h - top - bottom) * (std::log10(y) - std::log10(ymin)) /
                   (std::log10(ymax) - std::log10(ymin));
    };
    cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, 12);
    cairo_set_source_rgb(c, 0.1, 0.1, 0.1);
    cairo_move_to(c, left, 22);
    cairo_show_text(c, (title + " (" + regime + ")").c_str());
    cairo_set_line_width(c, 1);
    for (double y = ymin; y <= ymax * 1.001; y *= 10) {
        cairo_set_source_rgb(c, 0.85, 0.85, 0.85);
        cairo_move_to(c, left, Y(y));
        cairo_line_to(c, w - right, Y(y));
        cairo_stroke(c);
        cairo_set_source_rgb(c, 0.2, 0.2, 0.2);
        cairo_move_to(c, 8, Y(y) + 4);
        cairo_show_text(c, e3(y).c_str());
    }
    for (const Row& r : rows)
        if (r.regime == regime && r.examples > 0) {
            cairo_move_to(c, X(double(r.examples)) - 14, h - bottom + 18);
            cairo_show_text(c, std::to_string(r.examples).c_str());
        }
    cairo_move_to(c, left, h - 16);
    cairo_show_text(c, ("example motions (log); y: " + unit + " (log)").c_str());
    const std::map<std::string, std::array<double, 3>> colour = {{"network", {0.85, 0.1, 0.1}},
                                                                 {"generator", {0.1, 0.1, 0.1}},
                                                                 {"knn", {0.1, 0.4, 0.85}},
                                                                 {"rbf", {0.1, 0.65, 0.2}},
                                                                 {"barycentric", {0.7, 0.4, 0.0}}};
    int legend = 0;
    for (const auto& [method, rgb] : colour) {
        std::vector<std::pair<double, double>> pts;
        for (const Row& r : rows)
            if (r.regime == regime && r.method == method && figure(r) > 0)
                pts.emplace_back(r.examples > 0 ? double(r.examples) : NAN, figure(r));
        if (pts.empty()) continue;
        cairo_set_source_rgb(c, rgb[0], rgb[1], rgb[2]);
        cairo_set_line_width(c, 2);
        if (std::isnan(pts[0].first)) {  // no examples: a reference line
            const double dash[] = {6, 4};
            cairo_set_dash(c, dash, 2, 0);
            cairo_move_to(c, left, Y(pts[0].second));
            cairo_line_to(c, w - right, Y(pts[0].second));
            cairo_stroke(c);
            cairo_set_dash(c, nullptr, 0, 0);
        } else {
            for (std::size_t i = 0; i < pts.size(); ++i)
                (i ? cairo_line_to : cairo_move_to)(c, X(pts[i].first), Y(pts[i].second));
            cairo_stroke(c);
            for (const auto& p : pts) {
                cairo_arc(c, X(p.first), Y(p.second), 3, 0, 6.3);
                cairo_fill(c);
            }
        }
        cairo_move_to(c, w - right + 12, top + 18 + 18 * legend++);
        cairo_show_text(c, method.c_str());
    }
    cairo_destroy(c);
    cairo_surface_write_to_png(s, path.c_str());
    cairo_surface_destroy(s);
}

double after_hand_mm(const Row& r) { return r.e.after.hand_position_m.mean * 1e3; }
double raw_joint_mm(const Row& r) { return r.e.before.joint_position_m.mean * 1e3; }
double after_ms(const Row& r) { return r.e.after.seconds_per_motion * 1e3; }
double raw_pose_mse(const Row& r) { return r.e.before.pose_mse.mean; }

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::cerr << "usage: blend_scaling LIBRARY MODEL OUT_PREFIX [REQUESTS] [SIZES]\n";
        return 2;
    }
    const std::string library = argv[1], model = argv[2], prefix = argv[3];
    const long request_count = argc > 4 ? std::stol(argv[4]) : 300;
    std::vector<long> sizes = {1000, 10000, 0};  // 0: all training motions
    if (argc > 5) {
        sizes.clear();
        std::stringstream in(argv[5]);
        for (std::string t; std::getline(in, t, ',');)
            sizes.push_back(t == "all" ? 0 : std::stol(t));
    }
    auto lib = must(db::Library::open(library, {.access = db::Access::kReadOnly}), library.c_str());
    const db::TrainingData data = must(db::load_training_data(lib), "load");
    const nn::NetworkChain chain = must(load_model(model), model.c_str());
    const nn::ChainDataset dataset = must(nn::make_chain_dataset(data.motions), "dataset");
    // Held out: the library's own split (is_validation), which is the
    // model's validation split for a model trained on the library with its
    // split (reachdb train's default); motions added after training keep
    // their own flags, so a grown library gives the blending methods more
    // examples while the chain stays the one trained on the original.
    nn::HeldOut held;
    held.rows = must(db::library_split(data), "split").validation;
    const nn::HeldOut model_held = nn::held_out_rows(chain, dataset);
    std::vector<bool> is_held(data.motions.size(), false);
    for (long r : held.rows) is_held[std::size_t(r)] = true;
    long model_rows_in_split = 0;
    for (long r : model_held.rows) model_rows_in_split += is_held[std::size_t(r)];
    std::cerr << "blend_scaling: " << data.motions.size() << " motions, " << held.rows.size()
              << " held out by the library's split; of the model's " << model_held.rows.size()
              << " held-out rows ("
              << (model_held.trained_here ? "trained here" : "a foreign library") << ") "
              << model_rows_in_split << " are in it\n";

    const std::vector<Regime> regimes = {{"goal only", true, true},
                                         {"goal + height", false, true},
                                         {"goal + height + velocity", false, false}};
    const nn::CorrectorFactory corrector = nn::make_ik_corrector();
    nn::SynthesisEvaluationParams sp;
    std::vector<Row> rows;
    for (const Regime& regime : regimes) {
        std::vector<ReachParams> requests;
        for (long r : held.rows)
            if (regime.in(data.motions[std::size_t(r)].params) &&
                long(requests.size()) < request_count)
                requests.push_back(data.motions[std::size_t(r)].params);
        const auto generated =
            must(nn::synthesize_measured(blend::generator_maker(), requests, {}), "truth");
        std::vector<Motion> truth;
        for (const auto& m : generated)
            if (m.motion) truth.push_back(*m.motion);
        std::vector<Motion> pool;
        for (std::size_t r = 0; r < data.motions.size(); ++r)
            if (!is_held[r] && regime.in(data.motions[r].params)) pool.push_back(data.motions[r]);
        std::cerr << regime.name << ": " << truth.size() << " requests, " << pool.size()
                  << " training motions\n";
        const auto reference = [&](const std::string& method, const nn::MotionMaker& maker,
                                   double memory_mb) {
            Row row{regime.name, method, 0, memory_mb, {}};
            row.e = must(nn::evaluate_synthesis(maker, truth, corrector, sp), method.c_str());
            rows.push_back(row);
        };
        long weights = 0;
        for (const auto& n : chain.networks) weights += n.mlp.parameter_count();
        reference("network", nn::chain_maker(chain), double(weights) * sizeof(float) / 1e6);
        reference("generator", blend::generator_maker(), NAN);
        std::vector<long> counts;
        for (long s : sizes) {
            const long n = s == 0 ? long(pool.size()) : std::min(s, long(pool.size()));
            if (counts.empty() || counts.back() != n) counts.push_back(n);
        }
        for (long n : counts) {
            const std::span<const Motion> examples(pool.data(), std::size_t(n));
            const auto set = must(blend::ExampleSet::make(examples), "examples");
            for (auto kind : {blend::MethodKind::kKnn, blend::MethodKind::kRbf,
                              blend::MethodKind::kBarycentric}) {
                const auto method = must(blend::make_method(kind, set), "method");
                Row row{regime.name, std::string(blend::method_name(kind)), n, 0, {}};
                const double keyframe_bytes =
                    double(n) * kKeyframeCount * kPoseDims * sizeof(float);
                row.memory_mb = (keyframe_bytes + double(method->memory_bytes())) / 1e6;
                row.e = must(
                    nn::evaluate_synthesis(blend::blend_maker(*method, set), truth, corrector, sp),
                    "blend");
                std::cerr << "  " << row.method << " " << n << ": hand after "
                          << f(after_hand_mm(row), 2) << " mm, joint raw "
                          << f(raw_joint_mm(row), 1) << " mm, " << f(after_ms(row), 3) << " ms\n";
                rows.push_back(row);
            }
        }
    }

    json j = json::array();
    std::ofstream md(prefix + ".md");
    md << "| parameters | method | examples | memory MB | pose MSE raw | pose MSE after | "
          "hand mm raw (mean / p95) | hand mm after (mean / p95) | hand deg after | joint mm raw | "
          "joint mm after | foot slide mm after | collision % after | limit % after | "
          "ms / motion raw | ms / motion after |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    const double deg = 180 / kPi;
    for (const Row& r : rows) {
        const auto& a = r.e.before;
        const auto& b = r.e.after;
        md << "| " << r.regime << " | " << r.method << " | "
           << (r.examples ? std::to_string(r.examples) : "-") << " | " << f(r.memory_mb, 1) << " | "
           << e3(a.pose_mse.mean) << " | " << e3(b.pose_mse.mean) << " | "
           << f(a.hand_position_m.mean * 1e3, 1) << " / " << f(a.hand_position_m.p95 * 1e3, 1)
           << " | " << f(b.hand_position_m.mean * 1e3, 2) << " / "
           << f(b.hand_position_m.p95 * 1e3, 2) << " | " << f(b.hand_rotation_rad.mean * deg, 2)
           << " | " << f(a.joint_position_m.mean * 1e3, 1) << " | "
           << f(b.joint_position_m.mean * 1e3, 1) << " | " << f(b.foot_slide_m.mean * 1e3, 2)
           << " | " << f(100 * b.collision_rate, 1) << " | " << f(100 * b.limit_violation_rate, 1)
           << " | " << f(a.seconds_per_motion * 1e3, 3) << " | " << f(b.seconds_per_motion * 1e3, 3)
           << " |\n";
        j.push_back({{"parameters", r.regime},
                     {"method", r.method},
                     {"examples", r.examples},
                     {"memory_mb", std::isfinite(r.memory_mb) ? json(r.memory_mb) : json(nullptr)},
                     {"raw", summary(a)},
                     {"after_ik", summary(b)}});
    }
    std::ofstream(prefix + ".json") << j.dump(1) << "\n";
    const std::string all = regimes.back().name;
    plot(rows, all, "final hand error after IK", "mm", after_hand_mm, prefix + "-hand.png");
    plot(rows, all, "mean joint position error, raw", "mm", raw_joint_mm, prefix + "-joint.png");
    plot(rows, all, "time per motion with IK, one core", "ms", after_ms, prefix + "-time.png");
    plot(rows, all, "pose MSE, raw", "pose units^2", raw_pose_mse, prefix + "-mse.png");
    std::cerr << "blend_scaling: wrote " << prefix << ".md, .json, -hand/-joint/-time/-mse.png\n";
    return 0;
}
