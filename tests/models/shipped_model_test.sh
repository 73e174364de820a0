#!/bin/sh
# shipped_model_test.sh REACHDB PYTHON3 MODELS_DIR WORKDIR [--record]
set -eu
exe=$1 python3=$2 models=$3 work=$4 mode=${5:-check}
mkdir -p "$work"
rm -f "$work"/*
model="$models/reach-chain.rdbn"
[ -f "$model" ] || { echo "no shipped model at $model"; exit 1; }
size=$(stat -c %s "$model")
[ "$size" -lt 25000000 ] || { echo "shipped model is $size bytes: valid is under 25 MB"; exit 1; }
# No --model: the shipped one. 2 heights x 2 speeds x 3 x 2 x 2 goals in front of the body.
env -u REACHDB_MODEL "$exe" sweep "$work/s.db" --heights 1.6:1.8:0.2 --velocities 0.8:1.6:0.8 \
  --goal-x=-0.45:-0.15:0.15 --goal-y 1.0:1.3:0.3 --goal-z 0.3:0.5:0.2 --threads 1 --quiet
"$exe" query "$work/s.db" --csv > "$work/s.csv"
"$python3" - "$work/s.csv" "$models/shipped-figures.json" "$mode" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
import math
def spread(position, rotation):
    mm = [float(r[position]) * 1e3 for r in rows]
    deg = [math.degrees(float(r[rotation])) for r in rows]
    return {"mean_mm": sum(mm) / len(mm), "max_mm": max(mm),
            "mean_deg": sum(deg) / len(deg), "max_deg": max(deg)}
got = {"motions": len(rows),
       "before_ik": spread("uncorrected_goal_error_m", "uncorrected_rotation_error_rad"),
       "after_ik": spread("goal_error_m", "rotation_error_rad")}
if sys.argv[3] == "--record":
    json.dump(got, open(sys.argv[2], "w"), indent=2)
    print(json.dumps(got, indent=2))
    sys.exit(0)
want = json.load(open(sys.argv[2]))
assert got["motions"] == want["motions"], (got["motions"], want["motions"])
# Builds with other instructions (REACHDB_NATIVE) round differently: 1 % and
# 0.05 mm (0.01 deg) of slack, far below what a changed chain or IK pass moves.
for stage in ("before_ik", "after_ik"):
    for k, floor in (("mean_mm", 0.05), ("max_mm", 0.05), ("mean_deg", 0.01), ("max_deg", 0.01)):
        g, w = got[stage][k], want[stage][k]
        assert abs(g - w) <= 0.01 * w + floor, f"{stage} {k}: {g:.4f}, recorded {w:.4f}"
print("shipped model:", json.dumps(got))
PY
