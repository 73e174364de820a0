#include "exporters/viewer_html.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/body_capsules.hpp"
#include "core/forward_kinematics.hpp"
#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/body_mesh.hpp"
#include "exporters/motion_poses.hpp"
#include "exporters/viewer_assets.hpp"

namespace reachdb {

namespace {

using nlohmann::ordered_json;

std::string base64(std::string_view bytes) {
    static constexpr char kDigits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        uint32_t v = 0;
        for (std::size_t k = 0; k < 3; ++k)
            v = v << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

// "#rrggbb" for the page's materials.
std::string css_colour(const Rgb& c) {
    std::string out = "#";
    for (double v : {c.r, c.g, c.b}) {
        const int byte = static_cast<int>(std::lround(255 * std::clamp(v, 0.0, 1.0)));
        out += "0123456789abcdef"[byte >> 4];
        out += "0123456789abcdef"[byte & 15];
    }
    return out;
}

std::string_view part_name(BodyPart part) {
    switch (part) {
        case BodyPart::kReachingArm:
            return "reach";
        case BodyPart::kLeftSide:
            return "left";
        case BodyPart::kBody:
            break;
    }
    return "body";
}

// x y z of p in mm as little-endian int16, appended to bytes.
Status append_mm(std::string& bytes, const Vec3& p_ws, int64_t motion_id) {
    for (int a = 0; a < 3; ++a) {
        const double mm = std::round(1000 * p_ws[a]);
        if (!(std::abs(mm) <= 32767))
            return Error{cat("motion ", motion_id, ": a body point ", p_ws[a],
                             " m from the origin: the viewer holds up to 32.767 m")};
        const auto q = static_cast<uint16_t>(static_cast<int16_t>(mm));
        bytes += static_cast<char>(q & 0xff);
        bytes += static_cast<char>(q >> 8);
    }
    return {};
}

Result<ordered_json> clip_json(const ViewerClip& clip) {
    const Motion& m = clip.motion;
    if (m.frames.empty()) return Error{cat("motion ", clip.id, " has no frames to play")};
    REACHDB_ASSIGN_OR_RETURN(const Skeleton skeleton, make_skeleton(m.params.height_m));
    const BodyCapsules body = make_body_capsules(skeleton);
    ordered_json capsules = ordered_json::array();
    for (const Capsule& c : body.capsules)
        capsules.push_back({{"radius_m", c.radius_m},
                            {"length_m", (c.b_ls - c.a_ls).norm()},
                            {"part", part_name(body_part(c.joint, m.hand))}});
    // Frame-major: frame f, capsule i, end point a then b, x y z in mm.
    std::string points;
    points.reserve(m.frames.size() * body.capsules.size() * 12);
    for (const PoseVector& v : m.frames) {
        REACHDB_ASSIGN_OR_RETURN(const Pose pose, unpack_pose(v));
        const WorldPose w = forward_kinematics(skeleton, pose);
        for (const Capsule& c : body.capsules)
            for (const Vec3& p : {to_world(w, c.joint, c.a_ls), to_world(w, c.joint, c.b_ls)})
                REACHDB_TRY(append_mm(points, p, clip.id));
    }
    REACHDB_ASSIGN_OR_RETURN(const std::vector<Vec3> palm_ws, palm_path_ws(skeleton, m));
    std::string palm;
    for (const Vec3& p : palm_ws) REACHDB_TRY(append_mm(palm, p, clip.id));
    ordered_json figures = ordered_json::object();
    for (const auto& [name, value] : clip.figures)
        if (std::isfinite(value)) figures[name] = value;
    return ordered_json{
        {"id", clip.id},
        {"title", clip.title},
        {"source", clip.source},
        {"hand", clip.hand},
        {"height_m", m.params.height_m},
        {"velocity_mps", m.params.velocity_mps},
        {"goal_ws", {m.params.goal_ws.x(), m.params.goal_ws.y(), m.params.goal_ws.z()}},
        {"duration_s", m.duration_s},
        {"fps", m.fps},
        {"frame_count", m.frames.size()},
        {"figures", figures},
        {"capsules", capsules},
        {"points_mm_int16_base64", base64(points)},
        {"palm_mm_int16_base64", base64(palm)}};
}

// JSON inside <script type="application/json">: no "</script" and no "<!--"
// can end or change the element, whatever the text says. <, > and & occur in
// JSON only inside strings, where \u escapes mean the same characters.
std::string script_safe_json(const ordered_json& j) {
    const std::string text = j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
    std::string out;
    out.reserve(text.size());
    for (char ch : text) {
        if (ch == '<')
            out += "\\u003c";
        else if (ch == '>')
            out += "\\u003e";
        else if (ch == '&')
            out += "\\u0026";
        else
            out += ch;
    }
    return out;
}

// The inlined scripts are trusted files of this build; a "</script" in one
// would end its element early, so it is written as "<\/script" (the same
// text inside a JavaScript string, the only place it can occur).
std::string inline_script(std::string_view js) {
    std::string out(js);
    for (std::size_t at = out.find("</script"); at != std::string::npos;
         at = out.find("</script", at + 2))
        out.replace(at, 2, "<\\/");
    return "<script>" + out + "</script>";
}

Status replace_once(std::string& page, std::string_view marker, const std::string& text) {
    const std::size_t at = page.find(marker);
    if (at == std::string::npos) return Error{cat("viewer page template lacks ", marker)};
    page.replace(at, marker.size(), text);
    return {};
}

}  // namespace

Result<std::string> viewer_html(const ViewerPage& page) {
    if (page.clips.empty()) return Error{"no clips for the viewer page"};
    if (page.clips.size() > kMaxViewerClips)
        return Error{cat(page.clips.size(), " clips for one viewer page: valid is at most ",
                         kMaxViewerClips)};
    ordered_json clips = ordered_json::array();
    for (const ViewerClip& c : page.clips) {
        REACHDB_ASSIGN_OR_RETURN(auto j, clip_json(c));
        clips.push_back(std::move(j));
    }
    ordered_json colours = ordered_json::object();
    for (BodyPart part : {BodyPart::kReachingArm, BodyPart::kLeftSide, BodyPart::kBody})
        colours[std::string(part_name(part))] = css_colour(body_part_rgb(part));
    const ordered_json data = {
        {"title", page.title}, {"notes", page.notes}, {"colours", colours}, {"clips", clips}};
    std::string html(viewer_template_html());
    // The data first: its text is escaped, so no marker can appear inside it.
    REACHDB_TRY(replace_once(html, "<!--REACHDB_DATA-->", script_safe_json(data)));
    REACHDB_TRY(replace_once(html, "<!--THREE_JS-->",
                             inline_script(three_js()) + inline_script(orbit_controls_js())));
    return html;
}

Status write_viewer_html(const std::filesystem::path& path, const ViewerPage& page) {
    REACHDB_ASSIGN_OR_RETURN(const std::string html, viewer_html(page));
    return write_file_atomic(path, html);
}

}  // namespace reachdb
