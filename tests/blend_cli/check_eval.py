"""check_eval.py EVAL_JSON: `reachdb eval --methods` JSON is finite and
sensibly ordered: the generator scores zero against its own ground truth,
every blending method a positive pose error, the IK brings the hand nearer."""
import json
import math
import sys

with open(sys.argv[1]) as f:
    j = json.load(f)
methods = j["methods"]
assert j["requests"] > 0, j
assert j["examples"] > j["requests"], j
for name in ("generator", "knn", "rbf", "barycentric"):
    for way in ("raw", "after_ik"):
        s = methods[name][way]
        assert s["motions"] == j["requests"], (name, way, s["motions"])
        for figure in ("pose_mse", "hand_position_m", "hand_rotation_rad", "joint_position_m",
                       "foot_slide_m", "jerk_mps3"):
            v = s[figure]["mean"]
            assert v is not None and math.isfinite(v), (name, way, figure, v)
        assert math.isfinite(s["seconds_per_motion"]) and s["seconds_per_motion"] > 0, (name, way)
gen = methods["generator"]["raw"]
assert gen["pose_mse"]["max"] == 0, gen["pose_mse"]
assert gen["joint_position_m"]["max"] == 0, gen["joint_position_m"]
for name in ("knn", "rbf", "barycentric"):
    raw, after = methods[name]["raw"], methods[name]["after_ik"]
    assert raw["pose_mse"]["mean"] > 0, name
    assert raw["joint_position_m"]["mean"] > gen["joint_position_m"]["mean"], name
    # The IK post-processing puts the palm on the goal.
    assert after["hand_position_m"]["mean"] < raw["hand_position_m"]["mean"], name
    assert after["hand_position_m"]["p95"] < 0.01, (name, after["hand_position_m"])
print("check_eval: ok")
