#include "core/nn/character_resolve.hpp"

#include "core/forward_kinematics.hpp"
#include "core/generate/motion_metrics.hpp"
#include "core/generate/skeleton_body.hpp"
#include "core/limit_projection.hpp"
#include "core/mirror.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/synthesis.hpp"
#include "core/postures.hpp"
#include "core/retarget.hpp"

namespace reachdb::nn {

namespace {
double leg_length_m(const Skeleton& s) {
    return s.offset_ls[kRightLeg].norm() + s.offset_ls[kRightFoot].norm();
}

// The clip's phases for blend_end_correction: the timing rule for the palm
// path the frames have on this skeleton, scaled to the clip's duration.
Result<ReachTiming> timing_of(const Skeleton& skeleton, const Motion& m) {
    double length_m = 0;
    REACHDB_ASSIGN_OR_RETURN(auto palm, palm_trajectory_ws(skeleton, m));
    for (std::size_t f = 1; f < palm.size(); ++f) length_m += (palm[f] - palm[f - 1]).norm();
    ReachTiming t = clip_timing(length_m, m.params.velocity_mps);
    if (t.duration_s() > 0 && m.duration_s > 0) {
        const double scale = m.duration_s / t.duration_s();
        t.lead_s *= scale, t.hand_s *= scale, t.settle_s *= scale;
    }
    return t;
}

// A right-hand motion on a right-hand-solved character.
Result<Motion> resolve_right(Motion m, const Skeleton& character) {
    REACHDB_ASSIGN_OR_RETURN(const Skeleton source, make_skeleton(m.params.height_m));
    REACHDB_ASSIGN_OR_RETURN(const ReachBody body, make_reach_body(character));
    const Pose source_standing = standing_pose(source);
    const double leg_ratio = leg_length_m(character) / leg_length_m(source);
    // Root motion about the standing pelvis, scaled to the character's legs.
    for (std::size_t f = 0; f < m.frames.size(); ++f) {
        REACHDB_ASSIGN_OR_RETURN(auto pose, unpack_pose(m.frames[f]));
        pose.root_ws = body.standing.root_ws + leg_ratio * (pose.root_ws - source_standing.root_ws);
        if (f == 0) plant_legs(body, pose);  // plant_feet leaves the start frame as it is
        m.frames[f] = pack_pose(pose);
    }
    if (m.frames.size() >= 2) {
        REACHDB_ASSIGN_OR_RETURN(auto corrector, make_ik_corrector()(character, m.params));
        REACHDB_ASSIGN_OR_RETURN(const ReachTiming timing, timing_of(character, m));
        REACHDB_TRY(project_frames_to_limits(m.frames, 1));
        REACHDB_ASSIGN_OR_RETURN(auto end_pose, unpack_pose(m.frames.back()));
        REACHDB_ASSIGN_OR_RETURN(auto corrected, corrector->correct_end(end_pose));
        blend_end_correction(m.frames, pack_pose(corrected), m.fps, timing);
        REACHDB_TRY(project_frames_to_limits(m.frames, 1, long(m.frames.size()) - 1));
        REACHDB_TRY(corrector->plant_feet(m.frames, m.fps));
        REACHDB_TRY(corrector->set_body_language(m.frames, m.fps, timing));
        REACHDB_TRY(corrector->push_apart(m.frames, m.fps, timing));
    }
    const MotionMetrics before = m.metrics;
    REACHDB_ASSIGN_OR_RETURN(m.metrics, measure_motion(body, m));
    m.metrics.uncorrected_hand_position_error_m = before.uncorrected_hand_position_error_m;
    m.metrics.uncorrected_hand_rotation_error_rad = before.uncorrected_hand_rotation_error_rad;
    m.metrics.uncorrected_foot_slide_m = before.uncorrected_foot_slide_m;
    return m;
}
}  // namespace

Result<Motion> resolve_on_character(const Motion& motion, const Skeleton& character) {
    if (motion.hand == Hand::kRight) return resolve_right(motion, character);
    // Solvers make right-hand reaches: the mirror image on the mirrored character.
    REACHDB_ASSIGN_OR_RETURN(auto right,
                             resolve_right(mirror_motion(motion), mirror_skeleton(character)));
    return mirror_motion(right);
}

}  // namespace reachdb::nn
