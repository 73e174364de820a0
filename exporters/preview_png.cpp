#include "exporters/preview_png.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "core/body_capsules.hpp"
#include "core/forward_kinematics.hpp"
#include "core/generate/min_jerk.hpp"
#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/body_mesh.hpp"
#include "exporters/motion_poses.hpp"

namespace reachdb {

namespace {
struct Projection {
    Vec3 right, toward_camera;
    double px_per_m, origin_x, origin_y;
    double x(const Vec3& p) const { return origin_x + px_per_m * p.dot(right); }
    double y(const Vec3& p) const { return origin_y - px_per_m * p.y(); }
    double depth(const Vec3& p) const { return -p.dot(toward_camera); }  // larger is farther
};

cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

// Length of the drawn head direction, metres: clearly longer than the head.
constexpr double kGazeLineM = 0.35;

struct CairoDeleter {
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
    void operator()(cairo_t* c) const { cairo_destroy(c); }
};

void set_colour(cairo_t* c, const Rgb& colour) {
    cairo_set_source_rgb(c, colour.r, colour.g, colour.b);
}

// The palm path and the measured speed curve take the reaching arm's colour.
Rgb path_colour() { return body_part_rgb(BodyPart::kReachingArm); }

// The pose shown at keyframe k: the dense frame nearest its time, t = k/10 of
// the motion, or the keyframe itself when the motion has no frames.
const PoseVector& pose_at_keyframe(const Motion& m, int k) {
    if (m.frames.empty()) return m.keyframes[static_cast<std::size_t>(k)];
    const std::size_t last = m.frames.size() - 1;
    return m.frames[static_cast<std::size_t>(
        std::lround(double(k) * double(last) / (kKeyframeCount - 1)))];
}

void stroke_polyline(cairo_t* c, const std::vector<std::pair<double, double>>& xy) {
    for (std::size_t i = 0; i < xy.size(); ++i)
        (i == 0 ? cairo_move_to : cairo_line_to)(c, xy[i].first, xy[i].second);
    cairo_stroke(c);
}

// Palm speed (m/s) over time (s) in the box (x0, y0, w, h) px, beside the
// minimum-jerk profile of the same path length and peak speed, centred on
// the measured peak: a palm on the minimum-jerk profile draws one curve.
void draw_speed_panel(cairo_t* c, const std::vector<Vec3>& palm_ws, double fps, double x0,
                      double y0, double w, double h) {
    std::vector<double> speed_mps(palm_ws.size(), 0.0);
    double length_m = 0;
    for (std::size_t i = 1; i < palm_ws.size(); ++i) {
        const double step_m = (palm_ws[i] - palm_ws[i - 1]).norm();
        length_m += step_m;
        speed_mps[i] = step_m * fps;
    }
    const auto peak = std::max_element(speed_mps.begin(), speed_mps.end());
    const double peak_mps = *peak;
    const double peak_t_s = double(peak - speed_mps.begin()) / fps;
    const double duration_s = double(std::max<std::size_t>(palm_ws.size(), 2) - 1) / fps;
    const double top_mps = std::max(0.1, 1.15 * peak_mps);
    auto px = [&](double t_s, double v_mps) {
        return std::pair{x0 + w * t_s / duration_s, y0 + h - h * v_mps / top_mps};
    };
    cairo_set_source_rgb(c, 0.6, 0.6, 0.6);
    cairo_set_line_width(c, 1);
    cairo_move_to(c, x0, y0);
    cairo_line_to(c, x0, y0 + h);
    cairo_line_to(c, x0 + w, y0 + h);
    cairo_stroke(c);
    if (peak_mps > 0) {
        const double mj_duration_s = min_jerk_duration_s(length_m, peak_mps);
        const double mj_start_s = peak_t_s - 0.5 * mj_duration_s;
        std::vector<std::pair<double, double>> mj;
        for (int i = 0; i <= 100; ++i) {
            const double t_s = duration_s * i / 100.0;
            const double tau = (t_s - mj_start_s) / mj_duration_s;
            mj.push_back(px(
                t_s, tau <= 0 || tau >= 1 ? 0.0 : length_m / mj_duration_s * min_jerk_rate(tau)));
        }
        cairo_set_source_rgb(c, 0.3, 0.3, 0.3);
        const double dash_px[] = {4, 3};
        cairo_set_dash(c, dash_px, 2, 0);
        stroke_polyline(c, mj);
        cairo_set_dash(c, nullptr, 0, 0);
    }
    std::vector<std::pair<double, double>> measured;
    for (std::size_t i = 0; i < speed_mps.size(); ++i)
        measured.push_back(px(double(i) / fps, speed_mps[i]));
    set_colour(c, path_colour());
    cairo_set_line_width(c, 2);
    stroke_polyline(c, measured);
    cairo_set_source_rgb(c, 0.2, 0.2, 0.2);
    cairo_move_to(c, x0 + 4, y0 + 12);
    cairo_show_text(c, cat("palm speed, peak ", std::round(peak_mps * 100) / 100, " m/s").c_str());
    cairo_move_to(c, x0 + 4, y0 + 26);
    cairo_show_text(c, "dashed: minimum jerk");
    cairo_move_to(c, x0 + w - 40, y0 + h + 13);
    cairo_show_text(c, cat(std::round(duration_s * 100) / 100, " s").c_str());
}
}  // namespace

Status StripOptions::validate() const {
    if (keyframes.empty())
        return Error{"strip keyframes list is empty: give at least one of 0 to 10"};
    for (int k : keyframes)
        if (k < 0 || k >= kKeyframeCount)
            return Error{
                cat("strip keyframe ", k, " is out of range: valid is 0 to ", kKeyframeCount - 1)};
    if (cell_width_px < 40 || cell_width_px > 2000 || cell_height_px < 60 || cell_height_px > 4000)
        return Error{cat("strip cell ", cell_width_px, " x ", cell_height_px,
                         " px is out of range: valid is 40..2000 x 60..4000")};
    if (!std::isfinite(view_yaw_deg)) return Error{"strip view yaw is not finite"};
    return {};
}

Status write_keyframe_strip_png(const std::filesystem::path& path, std::span<const Motion> motions,
                                const StripOptions& o) {
    REACHDB_TRY(o.validate());
    if (motions.empty()) return Error{"no motions to draw"};
    if (!o.row_titles.empty() && o.row_titles.size() != motions.size())
        return Error{cat(o.row_titles.size(), " row titles for ", motions.size(),
                         " motions: give none or one per motion")};
    const int cols = static_cast<int>(o.keyframes.size());
    const int rows = static_cast<int>(motions.size());
    const int label_px = 18;
    const int plot_width_px = o.draw_plot ? 2 * o.cell_width_px : 0;
    std::unique_ptr<cairo_surface_t, CairoDeleter> surface(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, cols * o.cell_width_px + plot_width_px,
                                   rows * (o.cell_height_px + label_px)));
    std::unique_ptr<cairo_t, CairoDeleter> cr(cairo_create(surface.get()));
    cairo_t* c = cr.get();
    cairo_set_source_rgb(c, 1, 1, 1);
    cairo_paint(c);
    cairo_set_line_cap(c, CAIRO_LINE_CAP_ROUND);
    cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, 11);

    const double yaw = deg_to_rad(o.view_yaw_deg);
    const Vec3 screen_right(std::cos(yaw), 0, -std::sin(yaw));
    const Vec3 toward_camera(std::sin(yaw), 0, std::cos(yaw));
    const double px_per_m = o.cell_height_px / 2.3;  // 2.3 m of height fits the cell
    for (int row = 0; row < rows; ++row) {
        const Motion& m = motions[static_cast<std::size_t>(row)];
        if (m.keyframes.size() != static_cast<std::size_t>(kKeyframeCount))
            return Error{cat("motion ", row, " has ", m.keyframes.size(),
                             " keyframes: ", kKeyframeCount, " are needed")};
        REACHDB_ASSIGN_OR_RETURN(const Skeleton skeleton, make_skeleton(m.params.height_m));
        const BodyCapsules body = make_body_capsules(skeleton);
        std::vector<WorldPose> worlds;
        for (int k : o.keyframes) {
            REACHDB_ASSIGN_OR_RETURN(const Pose pose, unpack_pose(pose_at_keyframe(m, k)));
            worlds.push_back(forward_kinematics(skeleton, pose));
        }
        std::vector<Vec3> palm_ws;
        if (o.draw_plot) {
            REACHDB_ASSIGN_OR_RETURN(palm_ws, palm_path_ws(skeleton, m));
        }
        // The row's figure and goal centred in the cells where they fit,
        // else the figure's start a little left of centre.
        double lo = m.params.goal_ws.dot(screen_right), hi = lo;
        for (const WorldPose& w : worlds)
            for (const Vec3& q : w.position_ws)
                lo = std::min(lo, q.dot(screen_right)), hi = std::max(hi, q.dot(screen_right));
        const double margin_m = 0.15;  // capsule radii and a little air
        const double cell_m = o.cell_width_px / px_per_m;
        const double centre_m =
            hi - lo + 2 * margin_m <= cell_m
                ? 0.5 * (lo + hi)
                : worlds.front().position_ws[kHips].dot(screen_right) + 0.05 * cell_m;
        const double top = row * (o.cell_height_px + label_px);
        cairo_set_source_rgb(c, 0.1, 0.1, 0.1);
        cairo_move_to(c, 4, top + 13);
        cairo_show_text(
            c, cat(o.row_titles.empty() ? "" : o.row_titles[static_cast<std::size_t>(row)] + ": ",
                   "height ", m.params.height_m, " m, peak speed ",
                   std::round(m.params.velocity_mps * 100) / 100, " m/s, ",
                   std::round(m.duration_s * 100) / 100, " s")
                   .c_str());
        for (int col = 0; col < cols; ++col) {
            const int k = o.keyframes[static_cast<std::size_t>(col)];
            const WorldPose& w = worlds[static_cast<std::size_t>(col)];
            Projection p{screen_right, toward_camera, px_per_m,
                         (col + 0.5) * o.cell_width_px - px_per_m * centre_m,
                         top + label_px + o.cell_height_px * 0.96};
            cairo_set_source_rgb(c, 0.8, 0.8, 0.8);
            cairo_set_line_width(c, 1);
            cairo_move_to(c, col * o.cell_width_px + 6, p.origin_y);
            cairo_line_to(c, (col + 1) * o.cell_width_px - 6, p.origin_y);
            cairo_stroke(c);
            struct Stroke {
                double depth;
                int capsule;
                Vec3 a, b;
            };
            std::vector<Stroke> strokes;
            for (int i = 0; i < static_cast<int>(body.capsules.size()); ++i) {
                const Capsule& cap = body.capsules[static_cast<std::size_t>(i)];
                const Vec3 a = to_world(w, cap.joint, cap.a_ls),
                           b = to_world(w, cap.joint, cap.b_ls);
                strokes.push_back({p.depth(0.5 * (a + b)), i, a, b});
            }
            std::sort(strokes.begin(), strokes.end(),
                      [](const Stroke& x, const Stroke& y) { return x.depth > y.depth; });
            for (const Stroke& s : strokes) {
                const Capsule& cap = body.capsules[static_cast<std::size_t>(s.capsule)];
                // Dark outline first, then the fill: reads as a solid limb.
                cairo_set_source_rgb(c, 0.15, 0.15, 0.2);
                cairo_set_line_width(c, 2 * cap.radius_m * p.px_per_m + 2);
                cairo_move_to(c, p.x(s.a), p.y(s.a));
                cairo_line_to(c, p.x(s.b), p.y(s.b));
                cairo_stroke(c);
                set_colour(c, body_part_rgb(body_part(cap.joint, m.hand)));
                cairo_set_line_width(c, 2 * cap.radius_m * p.px_per_m);
                cairo_move_to(c, p.x(s.a), p.y(s.a));
                cairo_line_to(c, p.x(s.b), p.y(s.b));
                cairo_stroke(c);
            }
            if (o.draw_gaze) {
                const Vec3 eye = mid_eye_ws(skeleton, w);
                const Vec3 ahead = eye + kGazeLineM * head_forward_ws(w);
                cairo_set_source_rgb(c, 0.55, 0.55, 0.55);
                cairo_set_line_width(c, 1);
                const double dash_px[] = {3, 3};
                cairo_set_dash(c, dash_px, 2, 0);
                cairo_move_to(c, p.x(eye), p.y(eye));
                cairo_line_to(c, p.x(m.params.goal_ws), p.y(m.params.goal_ws));
                cairo_stroke(c);
                cairo_set_dash(c, nullptr, 0, 0);
                cairo_set_source_rgb(c, 0.05, 0.6, 0.2);
                cairo_set_line_width(c, 2.5);
                cairo_move_to(c, p.x(eye), p.y(eye));
                cairo_line_to(c, p.x(ahead), p.y(ahead));
                cairo_stroke(c);
            }
            if (o.draw_plot) {  // thin, over the body: where the palm goes and went
                std::vector<std::pair<double, double>> xy;
                for (const Vec3& q : palm_ws) xy.push_back({p.x(q), p.y(q)});
                set_colour(c, path_colour());
                cairo_set_line_width(c, 1.2);
                stroke_polyline(c, xy);
            }
            if (o.draw_goal) {
                const double gx = p.x(m.params.goal_ws), gy = p.y(m.params.goal_ws);
                cairo_set_source_rgb(c, 0.85, 0.1, 0.1);
                cairo_set_line_width(c, 2);
                cairo_move_to(c, gx - 5, gy - 5);
                cairo_line_to(c, gx + 5, gy + 5);
                cairo_move_to(c, gx - 5, gy + 5);
                cairo_line_to(c, gx + 5, gy - 5);
                cairo_stroke(c);
            }
            cairo_set_source_rgb(c, 0.3, 0.3, 0.3);
            cairo_move_to(c, col * o.cell_width_px + 6, top + label_px + 14);
            cairo_show_text(c, cat("t = ", k, "/10").c_str());
        }
        if (o.draw_plot) {
            const double pad_px = 24;
            draw_speed_panel(c, palm_ws,
                             m.frames.empty() ? (kKeyframeCount - 1) / m.duration_s : m.fps,
                             cols * o.cell_width_px + pad_px, top + label_px + pad_px,
                             plot_width_px - 2 * pad_px, o.cell_height_px - 3 * pad_px);
        }
    }
    std::string png;
    if (cairo_surface_write_to_png_stream(surface.get(), append_png, &png) != CAIRO_STATUS_SUCCESS)
        return io_error(cat("cairo could not encode the PNG for ", path.string()));
    return write_file_atomic(path, png);
}

}  // namespace reachdb
