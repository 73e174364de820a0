#!/bin/sh
# generate_cli_test.sh MODE REACHDB SQLITE3 WORKDIR [HAND_CHECK]: the real binary on real
# library files. Every mode compares against a reference single run of the
# same command (--count 120 --seed 7, one thread; 1500 for the kill, so that
# the run lasts long enough to be killed part-way).
set -eu
mode=$1 exe=$2 sqlite3=$3 work=$4 hand_check=${5:-}
here=$(dirname "$0")
mkdir -p "$work"
rm -f "$work"/*.db "$work"/*.db-wal "$work"/*.db-shm "$work"/*.dump
count=120
[ "$mode" = interrupt ] && count=1500
[ "$mode" = concurrent ] && count=400
run() { "$exe" generate "$@" --count $count --seed 7 --quiet; }
compare() { sh "$here/compare_libraries.sh" "$sqlite3" "$1" "$2"; }
# Wait until the run PID has committed a batch into LIBRARY (or has ended).
first_batch() {
  n=0
  while [ "$n" -eq 0 ]; do
    sleep 0.02
    n=$("$sqlite3" "$2" "SELECT count(*) FROM job_items" 2>/dev/null || echo 0)
    kill -0 "$1" 2>/dev/null || break
  done
}
run "$work/ref.db" --threads 1 --batch 50
case $mode in
  same-seed)
    # Two threads and another batch size: the same rows and bytes.
    run "$work/again.db" --threads 2 --batch 17
    compare "$work/ref.db" "$work/again.db"
    # Re-running a finished command writes nothing.
    run "$work/again.db" --threads 2 2>&1 | grep -q "job already complete"
    compare "$work/ref.db" "$work/again.db"
    # Another seed gives other motions.
    "$exe" generate "$work/other.db" --count $count --seed 8 --quiet
    if compare "$work/ref.db" "$work/other.db" >/dev/null; then echo "seed 8 = seed 7"; exit 1; fi
    # A larger count of the same seed would store indices 0..count-1 again:
    # refused, exit 2, nothing written; its indices past the first run's
    # (the second half of the larger count) are not the first run's.
    cp "$work/again.db" "$work/before.db"
    rc=0; "$exe" generate "$work/again.db" --count $((2 * count)) --seed 7 --quiet 2>"$work/err.txt" || rc=$?
    [ "$rc" -eq 2 ] || { echo "a larger count of the same seed: exit $rc"; cat "$work/err.txt"; exit 1; }
    grep -qx "reachdb: '.*again.db' already holds [0-9]* motions of indices [0-9]*\.\.[0-9]* from 'reachdb generate --count $count --seed 7' (same seed and options): --count $((2 * count)) would store them again; use another --seed for new motions, or that run's --count to resume it" "$work/err.txt"
    compare "$work/before.db" "$work/again.db"
    "$exe" generate "$work/again.db" --count $((2 * count)) --seed 7 --shard 1/2 --quiet
    ;;
  shards)
    for k in 0 1 2; do run "$work/part$k.db" --shard $k/3 --threads 2 --batch 16; done
    "$exe" merge "$work/merged.db" "$work/part2.db" "$work/part0.db" "$work/part1.db"
    compare "$work/ref.db" "$work/merged.db"
    # The merged file is the finished single-run job.
    run "$work/merged.db" 2>&1 | grep -q "job already complete"
    # A missing shard is refused.
    if "$exe" merge "$work/partial.db" "$work/part0.db" "$work/part1.db" 2>"$work/err.txt"; then exit 1; fi
    grep -q "2 of 3 shards given: merge needs every shard" "$work/err.txt"
    # A motion that `reachdb check` flags (a keyframe's Hips quaternion w set
    # to 2.0f, bytes 25-28 of the BLOB) is not merged: refused with a count,
    # nothing written.
    cp "$work/part1.db" "$work/bad1.db"
    "$sqlite3" "$work/bad1.db" "UPDATE motion_frames SET keyframes = CAST(substr(keyframes, 1, 24) || X'00000040' || substr(keyframes, 29) AS BLOB) WHERE motion_id = (SELECT min(motion_id) FROM motion_frames)"
    rc=0; "$exe" check "$work/bad1.db" > "$work/check.txt" || rc=$?
    [ "$rc" -eq 1 ] || { echo "check of a damaged part: exit $rc"; exit 1; }
    grep -q "keyframe 0 joint Hips quaternion has norm" "$work/check.txt"
    rc=0; "$exe" merge "$work/bad-merged.db" "$work/part0.db" "$work/bad1.db" "$work/part2.db" 2>"$work/err.txt" || rc=$?
    [ "$rc" -eq 2 ] || { echo "merge of a damaged part: exit $rc"; cat "$work/err.txt"; exit 1; }
    grep -qx "reachdb: 1 of [0-9]* motions fail the frame check of \`reachdb check\` (first: .*bad1.db motion [0-9]*: keyframe 0 joint Hips quaternion has norm .*): nothing merged" "$work/err.txt"
    [ ! -e "$work/bad-merged.db" ]
    ;;
  interrupt)
    # kill -9 after the first committed batch, then resume: the same rows.
    "$exe" generate "$work/killed.db" --count $count --seed 7 --quiet --threads 1 --batch 4 &
    pid=$!
    first_batch $pid "$work/killed.db"
    kill -9 $pid 2>/dev/null || { echo "run finished before it could be killed"; exit 1; }
    wait $pid || true
    done_items=$("$sqlite3" "$work/killed.db" "SELECT count(*) FROM job_items")
    echo "killed after $done_items of $count indices"
    [ "$done_items" -lt $count ] || { echo "not interrupted"; exit 1; }
    run "$work/killed.db" --threads 2 --batch 32
    compare "$work/ref.db" "$work/killed.db"
    ;;
  concurrent)
    # Two runs of the same job at once: the one that finds an item already
    # written by the other stops with exit 4 (busy) and says so, never a raw
    # UNIQUE constraint; a re-run then finishes the job as a single run would.
    run "$work/both.db" --threads 1 --batch 4 2> "$work/a.txt" &
    a=$!
    first_batch $a "$work/both.db"
    rc_b=0; run "$work/both.db" --threads 1 --batch 4 2> "$work/b.txt" || rc_b=$?
    rc_a=0; wait $a || rc_a=$?
    echo "exit codes: first run $rc_a, second run $rc_b"
    if grep -q "UNIQUE" "$work/a.txt" "$work/b.txt"; then cat "$work/a.txt" "$work/b.txt"; exit 1; fi
    [ $((rc_a + rc_b)) -eq 4 ] || { echo "expected one run to exit 4, the other 0"; cat "$work/a.txt" "$work/b.txt"; exit 1; }
    grep -qx "reachdb: another run of this job is writing to library '$work/both.db' (it has done item [0-9]* of job 1): try again when it has finished; a re-run resumes" "$work/a.txt" "$work/b.txt"
    run "$work/both.db" --threads 1
    compare "$work/ref.db" "$work/both.db"
    ;;
  hands)
    # --hand both: the same rows for any threads and batch size, some of each
    # hand, each palm ending on its stored goal, as many accepted as right-only;
    # --hand left: the left palm on goals that are the right goals mirrored.
    run "$work/both.db" --hand both --threads 1 --batch 50
    run "$work/both2.db" --hand both --threads 2 --batch 17
    compare "$work/both.db" "$work/both2.db"
    "$hand_check" "$work/both.db" both
    "$hand_check" "$work/ref.db" right
    run "$work/left.db" --hand left --threads 2
    "$hand_check" "$work/left.db" left
    "$sqlite3" "$work/left.db" "SELECT config FROM sweeps" | grep -q '"hand":"left"'
    q="SELECT gen_index, quote(goal_x), quote(goal_y), quote(goal_z) FROM motions ORDER BY gen_index"
    "$sqlite3" "$work/ref.db" "$q" > "$work/ref.goals"
    "$sqlite3" "$work/left.db" "SELECT gen_index, quote(-goal_x), quote(goal_y), quote(goal_z) FROM motions ORDER BY gen_index" > "$work/left.goals"
    cmp "$work/ref.goals" "$work/left.goals" || { echo "left goals are not the mirrored right goals"; exit 1; }
    n_both=$("$sqlite3" "$work/both.db" "SELECT count(*) FROM motions")
    n_ref=$("$sqlite3" "$work/ref.db" "SELECT count(*) FROM motions")
    [ "$n_both" -eq "$n_ref" ] || { echo "--hand both accepted $n_both, right $n_ref"; exit 1; }
    ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
