#include "core/nn/ik_correction.hpp"

#include "core/joint_limits.hpp"

namespace reachdb::nn {

namespace {
// Joints the IK's pose_body decides: the pelvis, spine and right arm (the
// active groups) and both legs. The left arm, neck and head keep the network's pose.
constexpr int kFirstLegJoint = kLeftUpLeg;  // legs are kLeftUpLeg .. kRightToeBase

void copy_legs(const Pose& from, Pose& to) {
    to.root_ws = from.root_ws;
    to.local[kHips] = from.local[kHips];
    for (int j = kFirstLegJoint; j < kJointCount; ++j) to.local[j] = from.local[j];
}

class IkCorrector final : public MotionCorrector {
  public:
    IkCorrector(ReachBody body, const ReachParams& params, const IkOptions& options)
        : body_(std::move(body)), options_(options) {
        target_.palm_ws = params.goal_ws;
        target_.hand_ws = params.goal_rot;
        target_.trunk_use = 1.0;  // the end correction may use the whole body
    }

    Result<Pose> correct_end(const Pose& end_pose) override {
        const ActiveConfig seed = config_from_pose(body_, end_pose, true);
        // The network's own end pose is the null-space rest posture: the IK
        // moves only as far from it as the goal requires.
        const IkResult r = solve_whole_body_ik(body_, target_, seed, seed, options_);
        const BodyState st = pose_body(body_, r.config);
        Pose out = end_pose;
        copy_legs(st.pose, out);
        for (const DofGroup& g : kRotationGroups)
            for (int k = 0; k < g.joint_count; ++k)
                out.local[g.joints[k]] = st.pose.local[g.joints[k]];
        return out;
    }

    Pose plant_feet(const Pose& frame) override {
        const BodyState st = pose_body(body_, config_from_pose(body_, frame, false));
        Pose out = frame;
        copy_legs(st.pose, out);
        return out;
    }

  private:
    ReachBody body_;
    IkOptions options_;
    IkTarget target_;
};
}  // namespace

ActiveConfig config_from_pose(const ReachBody& body, const Pose& pose, bool clamp) {
    ActiveConfig q = body.standing_config;
    q.segment<3>(kDofRoot) = pose.root_ws - body.standing.root_ws;
    for (const DofGroup& g : kRotationGroups) {
        const JointLimits& l = joint_limits(g.joints[0]);
        EulerAngles reference = EulerAngles::Zero();
        for (int i = 0; i < g.count; ++i) reference[i] = body.standing_config[g.first_dof + i];
        EulerAngles sum = EulerAngles::Zero();
        for (int k = 0; k < g.joint_count; ++k)
            sum += euler_from_quat_near(pose.local[g.joints[k]], l.order, reference);
        const EulerAngles mean = sum / g.joint_count;
        for (int i = 0; i < g.count; ++i) q[g.first_dof + i] = mean[i];
    }
    return clamp ? clamp_to_bounds(body, q) : q;
}

CorrectorFactory make_ik_corrector(const IkOptions& options) {
    return [options](const Skeleton& skeleton,
                     const ReachParams& params) -> Result<std::unique_ptr<MotionCorrector>> {
        REACHDB_TRY(options.validate());
        auto body = make_reach_body(skeleton.height_m);
        if (!body.ok()) return body.error();
        return std::unique_ptr<MotionCorrector>(new IkCorrector(std::move(*body), params, options));
    };
}

}  // namespace reachdb::nn
