#!/bin/sh
# sweep_cli_test.sh MODE REACHDB TOOL SQLITE3 WORKDIR: `reachdb synth` and
# `reachdb sweep`, the real binary on real library files, with a tiny chain
# trained (sweep_test_tool train) on motions from the real `reachdb generate`.
set -eu
mode=$1 exe=$2 tool=$3 sqlite3=$4 work=$5
here=$(dirname "$0")
model=$work/../model/model.rdbn
mkdir -p "$work"
rm -f "$work"/*.db "$work"/*.db-wal "$work"/*.db-shm "$work"/*.dump
q() { "$sqlite3" "$1" "$2"; }
fail() { echo "FAIL: $*"; exit 1; }
# A grid of goals in front of the right shoulder (right is -X), inside the workspace of both bodies.
grid="--heights 1.6,1.8 --velocities 1.0:1.4:0.4 --goal-x=-0.3,-0.2 --goal-y 1.1 --goal-z 0.35,0.45"
# 120 items: long enough to be killed part-way.
big="--heights 1.5:1.9:0.1 --velocities 0.8,1.2,1.6,2.0 --goal-x=-0.35:-0.15:0.1 --goal-y 1.0,1.2 --goal-z 0.4"
# killed_run LIBRARY TOTAL ARGS...: `reachdb sweep LIBRARY ARGS...` killed with
# kill -9 after its first committed batch; fails unless fewer than TOTAL items were done.
killed_run() {
  lib=$1 total=$2
  shift 2
  "$exe" sweep "$lib" "$@" &
  pid=$!
  n=0
  while [ "$n" -eq 0 ]; do
    sleep 0.01
    n=$(q "$lib" "SELECT count(*) FROM job_items" 2>/dev/null || echo 0)
    kill -0 $pid 2>/dev/null || break
  done
  kill -9 $pid 2>/dev/null || fail "$lib: the run finished before it could be killed"
  wait $pid || true
  done_items=$(q "$lib" "SELECT count(*) FROM job_items")
  echo "$lib: killed after $done_items of $total items"
  [ "$done_items" -lt "$total" ] || fail "$lib: not interrupted"
}
case $mode in
  model)
    # Ground truth from the real generator, then a tiny chain trained on it.
    "$exe" generate "$work/gt.db" --count 60 --seed 3 --quiet --threads 2
    "$tool" train "$work/gt.db" "$model"
    ;;
  synth)
    "$exe" synth "$model" --height 1.8 --velocity 1.2 --goal=-0.35,1.1,0.45 -o "$work/clip.bvh" \
      --library "$work/synth.db" > "$work/synth.txt"
    cat "$work/synth.txt"
    frames=$(sed -n 's/^.*clip.bvh: \([0-9]*\) frames at 30 fps, \([0-9.]*\) s$/\1/p' "$work/synth.txt")
    duration=$(sed -n 's/^.*clip.bvh: \([0-9]*\) frames at 30 fps, \([0-9.]*\) s$/\2/p' "$work/synth.txt")
    [ -n "$frames" ] || fail "no frame count printed"
    grep -q "before IK" "$work/synth.txt" || fail "no residuals before IK"
    grep -q "after IK" "$work/synth.txt" || fail "no residuals after IK"
    # The BVH reader reads the file back with the frames and the frame time printed.
    read -r bvh_frames bvh_dt <<EOT
$("$tool" bvh "$work/clip.bvh")
EOT
    [ "$bvh_frames" -eq "$frames" ] || fail "BVH has $bvh_frames frames, synth said $frames"
    # synth prints 6 significant digits.
    awk -v n="$bvh_frames" -v dt="$bvh_dt" -v d="$duration" \
      'BEGIN { if ((n - 1) * dt - d > 1e-5 * d || d - (n - 1) * dt > 1e-5 * d) exit 1 }' || fail "BVH lasts ($bvh_frames - 1) * $bvh_dt s, synth said $duration s"
    # Stored: one network motion with its model row and the goal as given.
    [ "$(q "$work/synth.db" "SELECT count(*) FROM motions m JOIN models d ON d.id = m.model_id WHERE m.source = 'network' AND m.frame_count = $frames AND abs(m.goal_x + 0.35) < 1e-12 AND m.height_m = 1.8")" = 1 ] \
      || fail "synth --library did not store the motion"
    # --no-ik, and the other formats.
    "$exe" synth "$model" --height 1.7 --velocity 1.0 --goal=-0.3,1.0,0.4 --no-ik -o "$work/clip.glb" | grep -q "no IK"
    "$exe" synth "$model" --height 1.7 --velocity 1.0 --goal=-0.3,1.0,0.4 -o "$work/clip.fbx" >/dev/null
    [ -s "$work/clip.glb" ] && [ -s "$work/clip.fbx" ] || fail "no glb or fbx"
    ;;
  grid)
    "$exe" sweep "$work/grid.db" --model "$model" $grid --name grid16 --quiet 2> "$work/err.txt"
    cat "$work/err.txt"
    db=$work/grid.db
    sweep="(SELECT id FROM sweeps WHERE name = 'grid16')"
    [ "$(q "$db" "SELECT count(*) FROM motions WHERE sweep_id = $sweep AND source = 'network' AND model_id IS NOT NULL")" = 16 ] \
      || fail "not the 16 motions of the 2x2x2x1x2 grid"
    [ "$(q "$db" "SELECT count(*) FROM models")" = 1 ] || fail "model not registered once"
    [ "$(q "$db" "SELECT group_concat(v) FROM (SELECT DISTINCT height_m AS v FROM motions ORDER BY v)")" = "1.6,1.8" ] || fail heights
    [ "$(q "$db" "SELECT group_concat(v) FROM (SELECT DISTINCT velocity_mps AS v FROM motions ORDER BY v)")" = "1.0,1.4" ] || fail velocities
    [ "$(q "$db" "SELECT group_concat(v) FROM (SELECT DISTINCT goal_x AS v FROM motions ORDER BY v)")" = "-0.3,-0.2" ] || fail goal_x
    [ "$(q "$db" "SELECT group_concat(v) FROM (SELECT DISTINCT goal_y AS v FROM motions ORDER BY v)")" = "1.1" ] || fail goal_y
    [ "$(q "$db" "SELECT group_concat(v) FROM (SELECT DISTINCT goal_z AS v FROM motions ORDER BY v)")" = "0.35,0.45" ] || fail goal_z
    # Every quality metric measured and finite (SQLite stores NaN as NULL).
    cols=$(q "$db" "SELECT group_concat(name || ' IS NULL', ' OR ') FROM pragma_table_info('motions') WHERE name IN ('hand_position_error_m','hand_rotation_error_rad','min_clearance_m','max_foot_slide_m','limit_violation_rad','com_margin_m','jerk_mps3','path_straightness') OR name LIKE 'uncorrected%'")
    [ -n "$cols" ] || fail "no metric columns found"
    [ "$(q "$db" "SELECT count(*) FROM motions WHERE $cols")" = 0 ] || fail "a metric is missing: $cols"
    [ "$(q "$db" "SELECT count(*) FROM sweeps WHERE name = 'grid16' AND config LIKE '%\"heights_m\":[1.6,1.8]%'")" = 1 ] || fail "sweep config"
    grep -q "16 motions stored of 16 items, 0 skipped" "$work/err.txt" || fail "summary"
    # Re-running finds the finished job.
    "$exe" sweep "$db" --model "$model" $grid --name grid16 --quiet 2>&1 | grep -q "job already complete"
    [ "$(q "$db" "SELECT count(*) FROM motions")" = 16 ] || fail "re-run added rows"
    # The same configuration under another name is refused (its job is
    # grid16's: it would store nothing), and so is grid16 of another grid.
    rc=0; "$exe" sweep "$db" --model "$model" $grid --name copy --quiet 2> "$work/copy.txt" || rc=$?
    [ "$rc" = 2 ] || fail "another name: exit $rc"
    grep -qx "reachdb: this configuration was already swept into '.*' as 'grid16': its motions are that sweep's (query or export --sweep grid16); change a setting for another sweep" "$work/copy.txt" \
      || { cat "$work/copy.txt"; fail "another name's message"; }
    rc=0; "$exe" sweep "$db" --model "$model" --heights 1.7 --velocities 1.0 --goal-x=-0.3 --goal-y 1.1 \
      --goal-z 0.4 --name grid16 --quiet 2> "$work/taken.txt" || rc=$?
    [ "$rc" = 2 ] || fail "a taken name: exit $rc"
    grep -q "sweep 'grid16' already exists in '.*' with another configuration (heights_m: \[1.6,1.8\] there, \[1.7\] here)" "$work/taken.txt" \
      || { cat "$work/taken.txt"; fail "a taken name's message"; }
    [ "$(q "$db" "SELECT count(*) FROM sweeps WHERE name = 'copy'")" = 0 ] || fail "the refused sweep was added"
    # Goals beyond reach are skipped and counted, never stored.
    "$exe" sweep "$db" --model "$model" --heights 1.7 --velocities 1.0 --goal-x=-0.3 --goal-y 1.1 \
      --goal-z 0.4,2.5 --name far --quiet 2> "$work/far.txt"
    grep -q "1 motions stored of 2 items, 1 skipped" "$work/far.txt" || { cat "$work/far.txt"; fail "far goal not skipped"; }
    # Random draws: goals from the workspace, the sampler's rotations, the seed stored.
    "$exe" sweep "$db" --model "$model" --random 20 --seed 3 --heights 1.6:1.9 --velocities 0.8:2.0 \
      --goal-rot sampled --name random20 --quiet 2> "$work/random.txt"
    grep -q "20 motions stored of 20 items, 0 skipped" "$work/random.txt" || { cat "$work/random.txt"; fail "random draws"; }
    [ "$(q "$db" "SELECT count(*) FROM motions WHERE sweep_id = (SELECT id FROM sweeps WHERE name = 'random20') AND seed = 3 AND height_m BETWEEN 1.6 AND 1.9 AND velocity_mps BETWEEN 0.8 AND 2.0")" = 20 ] \
      || fail "random draws not stored with their seed and bounds"
    "$exe" check "$db" >/dev/null
    ;;
  interrupt)
    "$exe" sweep "$work/ref.db" --model "$model" $big --quiet --threads 1 --batch 6
    total=$(q "$work/ref.db" "SELECT item_count FROM jobs")
    # Threads and batch size do not change the rows (synthesis pads the chain's
    # products to whole SIMD packets): killed with one, resumed with others.
    killed_run "$work/killed.db" "$total" --model "$model" $big --quiet --threads 1 --batch 4
    "$exe" check "$work/killed.db" >/dev/null
    "$exe" sweep "$work/killed.db" --model "$model" $big --quiet --threads 2 --batch 37
    sh "$here/../generate_cli/compare_libraries.sh" "$sqlite3" "$work/ref.db" "$work/killed.db"
    ;;
  shards)
    # A 600-item grid and 20 random draws, each in 3 shards (other threads and
    # batch sizes; shard 1 of the grid killed with kill -9 after its first
    # batch and resumed), merged in another order: equal to one run of both
    # row for row (motions, frames, skeletons, the model, sweeps, the finished jobs).
    random="--random 20 --seed 3 --heights 1.6:1.9 --velocities 0.8:2.0 --goal-rot sampled"
    # 600 items, so the killed shard's 100 transactions of 2 outlast the
    # polling even on an idle machine (at 40 items it finished in 60 ms).
    big="--heights 1.5:1.9:0.1 --velocities 0.8,1.2,1.6,2.0 --goal-x=-0.35:-0.15:0.1 --goal-y 1.0,1.2 --goal-z 0.3:0.5:0.05"
    "$exe" sweep "$work/ref.db" --model "$model" $big --name a-grid --quiet --threads 1
    "$exe" sweep "$work/ref.db" --model "$model" $random --name b-random --quiet --threads 1
    for k in 0 2; do
      "$exe" sweep "$work/part$k.db" --model "$model" $big --name a-grid --quiet --shard $k/3 --threads 2 --batch 7
    done
    killed_run "$work/part1.db" 200 --model "$model" $big --name a-grid --quiet --shard 1/3 --threads 1 --batch 2
    "$exe" sweep "$work/part1.db" --model "$model" $big --name a-grid --quiet --shard 1/3 --threads 2 --batch 5
    [ "$(q "$work/part1.db" "SELECT min(gen_index) || '-' || max(gen_index) FROM motions")" = "200-399" ] \
      || fail "shard 1/3 of 600 items is not items 200..399"
    for k in 0 1 2; do
      "$exe" sweep "$work/part$k.db" --model "$model" $random --name b-random --quiet --shard $k/3 --batch 4
    done
    "$exe" merge "$work/merged.db" "$work/part2.db" "$work/part0.db" "$work/part1.db"
    sh "$here/../generate_cli/compare_libraries.sh" "$sqlite3" "$work/ref.db" "$work/merged.db"
    # The merged file holds the finished single-run jobs; a missing shard is refused.
    "$exe" sweep "$work/merged.db" --model "$model" $big --name a-grid --quiet 2>&1 | grep -q "job already complete" \
      || fail "the merged grid is not the finished job"
    if "$exe" merge "$work/partial.db" "$work/part0.db" "$work/part2.db" 2> "$work/err.txt"; then fail "merged 2 of 3 shards"; fi
    grep -q "2 of 3 shards given: merge needs every shard" "$work/err.txt" || { cat "$work/err.txt"; fail "missing shard message"; }
    # A shard of another sweep under the same name is refused, exit 2, nothing written.
    "$exe" sweep "$work/other1.db" --model "$model" $grid --name a-grid --quiet --shard 1/3
    rc=0; "$exe" merge "$work/mixed.db" "$work/part0.db" "$work/other1.db" "$work/part2.db" 2> "$work/err.txt" || rc=$?
    [ "$rc" -eq 2 ] && [ ! -e "$work/mixed.db" ] || { cat "$work/err.txt"; fail "merge of another sweep's shard: exit $rc"; }
    grep -qx "reachdb: .*other1.db: sweep a-grid has another configuration than in the other parts: merge takes the shards of one run" "$work/err.txt" \
      || { cat "$work/err.txt"; fail "another sweep's shard: message"; }
    # A re-run of a finished shard writes nothing.
    "$exe" sweep "$work/part1.db" --model "$model" $big --name a-grid --quiet --shard 1/3 2>&1 | grep -q "job already complete" \
      || fail "a finished shard ran again"
    ;;
  query-export)
    "$exe" sweep "$work/qe.db" --model "$model" $grid --name qe --quiet
    "$exe" query "$work/qe.db" --sweep qe --ids > "$work/ids.txt"
    [ "$(wc -l < "$work/ids.txt")" -eq 16 ] || fail "query --sweep qe found $(wc -l < "$work/ids.txt") motions"
    "$exe" export "$work/qe.db" --sweep qe --format bvh --out "$work/clips" --force >/dev/null
    [ "$(ls "$work/clips"/*.bvh | wc -l)" -eq 16 ] || fail "export wrote $(ls "$work/clips"/*.bvh | wc -l) clips"
    grep -q '"source": "network"' "$work/clips/manifest.json" || fail "manifest"
    ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
