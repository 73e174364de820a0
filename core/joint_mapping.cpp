#include "core/joint_mapping.hpp"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <vector>

#include "core/text.hpp"

namespace reachdb {

namespace {
struct Convention {
    std::string_view name;
    // Bone name of each joint in kJointNames order; "" where it has none.
    std::array<std::string_view, kJointCount> bones;
};

// clang-format off
constexpr std::array<Convention, 5> kNamedConventions = {{
    {"Mixamo", {"Hips", "Spine", "Spine1", "Spine2", "Neck", "Head",
                "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
                "RightShoulder", "RightArm", "RightForeArm", "RightHand",
                "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase",
                "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"}},
    // UE5's mannequin has five spine bones: every other one plays a joint.
    {"Unreal UE5 mannequin", {"pelvis", "spine_01", "spine_03", "spine_05", "neck_01", "head",
                "clavicle_l", "upperarm_l", "lowerarm_l", "hand_l",
                "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r",
                "thigh_l", "calf_l", "foot_l", "ball_l",
                "thigh_r", "calf_r", "foot_r", "ball_r"}},
    {"Rigify DEF", {"DEF-spine", "DEF-spine.001", "DEF-spine.002", "DEF-spine.003",
                "DEF-spine.004", "DEF-spine.006",
                "DEF-shoulder.L", "DEF-upper_arm.L", "DEF-forearm.L", "DEF-hand.L",
                "DEF-shoulder.R", "DEF-upper_arm.R", "DEF-forearm.R", "DEF-hand.R",
                "DEF-thigh.L", "DEF-shin.L", "DEF-foot.L", "DEF-toe.L",
                "DEF-thigh.R", "DEF-shin.R", "DEF-foot.R", "DEF-toe.R"}},
    {"CMU BVH", {"Hips", "LowerBack", "Spine", "Spine1", "Neck", "Head",
                "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
                "RightShoulder", "RightArm", "RightForeArm", "RightHand",
                "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase",
                "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"}},
    {"Unity Humanoid", {"Hips", "Spine", "Chest", "UpperChest", "Neck", "Head",
                "LeftShoulder", "LeftUpperArm", "LeftLowerArm", "LeftHand",
                "RightShoulder", "RightUpperArm", "RightLowerArm", "RightHand",
                "LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToes",
                "RightUpperLeg", "RightLowerLeg", "RightFoot", "RightToes"}},
}};
// clang-format on

// UE4's mannequin: UE5's names with three spine bones.
constexpr Convention ue4_mannequin() {
    Convention c = kNamedConventions[1];
    c.name = "Unreal UE4 mannequin";
    c.bones[kSpine1] = "spine_02";
    c.bones[kSpine2] = "spine_03";
    return c;
}

constexpr std::array<Convention, 6> kConventions = {kNamedConventions[0], kNamedConventions[1],
                                                    ue4_mannequin(),      kNamedConventions[2],
                                                    kNamedConventions[3], kNamedConventions[4]};

constexpr std::array<std::string_view, kConventions.size()> kConventionNames = [] {
    std::array<std::string_view, kConventions.size()> names{};
    for (std::size_t i = 0; i < kConventions.size(); ++i) names[i] = kConventions[i].name;
    return names;
}();

// A name as compared: after any namespace ("mixamorig:"), lower case, without
// separators; Blender writes Mixamo's namespace as "mixamorig_" in some exports.
std::string normalized(std::string_view name) {
    if (const auto colon = name.rfind(':'); colon != std::string_view::npos)
        name.remove_prefix(colon + 1);
    std::string out;
    for (char c : name)
        if (c != '_' && c != '-' && c != '.' && c != ' ')
            out += char(std::tolower(static_cast<unsigned char>(c)));
    constexpr std::string_view kMixamo = "mixamorig";
    if (out.starts_with(kMixamo) && out.size() > kMixamo.size()) out.erase(0, kMixamo.size());
    return out;
}

// The nearest ancestor joint (in reachdb's tree) that has a bone, -1 for none.
int mapped_ancestor(const JointMapping& m, int joint) {
    for (int a = kJointParents[joint]; a >= 0; a = kJointParents[a])
        if (m.bone[a] >= 0) return a;
    return -1;
}

bool is_below(const CharacterRig& rig, int bone, int ancestor) {
    for (int b = rig.parents[std::size_t(bone)]; b >= 0; b = rig.parents[std::size_t(b)])
        if (b == ancestor) return true;
    return false;
}
}  // namespace

bool is_optional_joint(int joint) {
    switch (joint) {
        case kSpine1:
        case kNeck:
        case kLeftShoulder:
        case kRightShoulder:
        case kLeftToeBase:
        case kRightToeBase:
            return true;
        default:
            return false;
    }
}

std::span<const std::string_view> naming_conventions() { return kConventionNames; }

Result<JointMapping> map_joints(const CharacterRig& rig,
                                std::span<const MappingOverride> overrides) {
    REACHDB_TRY(rig.validate());
    std::vector<std::string> names;
    for (const std::string& n : rig.names) names.push_back(normalized(n));
    auto find = [&](std::string_view bone) -> int {
        const std::string want = normalized(bone);
        for (std::size_t b = 0; b < names.size(); ++b)
            if (names[b] == want) return int(b);
        return -1;
    };
    JointMapping best;
    int best_count = -1;
    const Convention* chosen = nullptr;
    for (const Convention& c : kConventions) {
        JointMapping m;
        m.convention = c.name;
        int count = 0;
        for (int j = 0; j < kJointCount; ++j) {
            m.bone[j] = find(c.bones[j]);
            count += m.bone[j] >= 0;
        }
        if (count > best_count) best = m, best_count = count, chosen = &c;
    }
    for (const MappingOverride& o : overrides) {
        assert(o.joint >= 0 && o.joint < kJointCount);
        if (o.bone.empty()) {
            best.bone[o.joint] = -1;
            continue;
        }
        const int b = rig.find(o.bone);
        if (b < 0)
            return Error{cat("the mapping names bone ", quote(o.bone), " for ",
                             kJointNames[o.joint], ": the character has no bone of that name")};
        best.bone[o.joint] = b;
    }
    if (!overrides.empty()) best.convention += " and the mapping file";

    std::string missing, expected;
    for (int j = 0; j < kJointCount; ++j) {
        if (best.bone[j] >= 0 || is_optional_joint(j)) continue;
        missing += cat(missing.empty() ? "" : ", ", kJointNames[j]);
        expected += cat(expected.empty() ? "" : ", ", chosen->bones[j]);
    }
    if (!missing.empty())
        return Error{cat("the character has no bone for ", missing, " (the nearest convention, ",
                         chosen->name, ", names them ", expected,
                         "): name them in a mapping file, --mapping FILE (docs/retarget.md)")};
    for (int j = 0; j < kJointCount; ++j) {
        const int b = best.bone[j];
        if (b < 0) continue;
        for (int k = 0; k < j; ++k)
            if (best.bone[k] == b)
                return Error{cat("bone ", quote(rig.names[std::size_t(b)]), " plays both ",
                                 kJointNames[k], " and ", kJointNames[j],
                                 ": each joint needs a bone of its own")};
        const int a = mapped_ancestor(best, j);
        if (a >= 0 && !is_below(rig, b, best.bone[a]))
            return Error{cat("bone ", quote(rig.names[std::size_t(b)]), " (", kJointNames[j],
                             ") does not hang below bone ",
                             quote(rig.names[std::size_t(best.bone[a])]), " (", kJointNames[a],
                             "): fix the mapping, --mapping FILE (docs/retarget.md)")};
    }
    return best;
}

std::string mapping_table(const CharacterRig& rig, const JointMapping& mapping) {
    std::string out = cat("reachdb joint  ->  character bone (", mapping.convention, ")\n");
    for (int j = 0; j < kJointCount; ++j) {
        std::string name(kJointNames[j]);
        name.resize(std::max<std::size_t>(name.size(), 14), ' ');
        const int b = mapping.bone[j];
        out += cat(name, " ->  ", b >= 0 ? printable(rig.names[std::size_t(b)]) : "(none)", "\n");
    }
    return out;
}

}  // namespace reachdb
