#!/bin/sh
# failure_cli_test.sh MODE REACHDB SQLITE3 WORKDIR [TOOL]: what the real
# binary leaves behind when it fails or is killed (docs/failure-model.md).
#   utf8-door      non-UTF-8 arguments and BVH joint names are refused, exit 2
#   utf8-stored    a library holding non-UTF-8 names (stored by an older build)
#                  still gives info --json, query --json and export, valid JSON
#   generate-huge  --count 10^12 starts at once in little memory and resumes
#   litter         failed synth / import leave no clip and no empty library
#   export-kill    kill -9 of export at random moments and while publishing;
#                  the re-run clears the litter and publishes every clip; a live
#                  run's marker is busy (TOOL: db_test_writer, which makes the library)
#   merge-kill     kill -9 of merge while it writes: no partial output, and the
#                  re-run gives the same library as an uninterrupted merge
set -eu
mode=$1 exe=$2 sqlite3=$3 work=$4 tool=${5:-}
here=$(dirname "$0")
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
q() { "$sqlite3" "$1" "$2"; }
ff=$(printf '\377')
# expect CODE REGEX CMD...: CMD exits with CODE and prints one line matching REGEX.
expect() {
  code=$1 regex=$2
  shift 2
  set +e
  "$@" > "$work/out.txt" 2>&1
  rc=$?
  set -e
  [ "$rc" -eq "$code" ] || { cat "$work/out.txt"; fail "$*: exit $rc, expected $code"; }
  [ "$(wc -l < "$work/out.txt")" -eq 1 ] || { cat "$work/out.txt"; fail "$*: not one line"; }
  grep -Eq "$regex" "$work/out.txt" || { cat "$work/out.txt"; fail "$*: no '$regex'"; }
}
# The JSON a command printed or wrote parses (Debian's Python).
valid_json() { /usr/bin/python3 -c 'import json, sys; json.load(open(sys.argv[1], encoding="utf-8"))' "$1" \
  || fail "$1 is not valid UTF-8 JSON"; }
# The export folder holds exactly the manifest's clips and the manifest, no temporaries.
complete_export() {
  dir=$1 want=$2
  [ -f "$dir/manifest.json" ] || fail "$dir has no manifest"
  valid_json "$dir/manifest.json"
  /usr/bin/python3 - "$dir" "$want" <<'PY' || fail "$dir is not one complete export"
import json, os, sys
d, want = sys.argv[1], int(sys.argv[2])
listed = {c["file"] for c in json.load(open(os.path.join(d, "manifest.json")))["clips"]}
present = set(os.listdir(d)) - {"manifest.json"}
if len(listed) != want or present != listed:
    sys.exit(f"{len(listed)} clips listed (want {want}); extra files: {sorted(present - listed)[:5]}, "
             f"missing: {sorted(listed - present)[:5]}")
PY
}
# Wait (at most 60 s) until "$@" succeeds while process $pid runs; 1 when it ended first.
wait_for() {
  pid=$1
  shift
  n=0
  until "$@"; do
    kill -0 "$pid" 2>/dev/null || return 1
    n=$((n + 1))
    [ $n -lt 600000 ] || fail "timed out waiting for: $*"
  done
}

case $mode in
  utf8-door)
    expect 2 "^reachdb: argument 'lib\\\\xff.db' is not valid UTF-8 \(byte 0xff at offset 3\): valid are UTF-8 names and paths$" \
      "$exe" info "lib$ff.db"
    "$exe" skeleton -o "$work/ok.bvh" > /dev/null
    expect 2 "argument 'walk\\\\xff' is not valid UTF-8" "$exe" import "$work/lib.db" "$work/ok.bvh" --tag "walk$ff"
    [ ! -e "$work/lib.db" ] || fail "a refused import created the library"
    # A joint name of the file itself.
    sed "s/JOINT Spine$/JOINT Spine$ff/" "$work/ok.bvh" > "$work/bad.bvh"
    grep -q "Spine$ff" "$work/bad.bvh" || fail "the test BVH has no bad joint name"
    expect 2 "bad.bvh: joint name 'Spine\\\\xff' is not valid UTF-8 \(byte 0xff at offset 5\)" \
      "$exe" import "$work/lib.db" "$work/bad.bvh"
    [ ! -e "$work/lib.db" ] || fail "a refused import left a library file"
    # Valid multi-byte names pass.
    "$exe" import "$work/lib.db" "$work/ok.bvh" --tag "gehen-ä-步" > /dev/null
    "$exe" info "$work/lib.db" --json > "$work/info.json"
    valid_json "$work/info.json"
    grep -q "gehen-ä-步" "$work/info.json" || fail "the UTF-8 tag is not in info --json"
    ;;
  utf8-stored)
    "$tool" "$work/lib.db"
    "$exe" skeleton -o "$work/ok.bvh" > /dev/null
    "$exe" import "$work/lib.db" "$work/ok.bvh" --tag walk > /dev/null
    # Names written before the door checked them: raw 0xff bytes in TEXT columns.
    q "$work/lib.db" "UPDATE sweeps SET name = name || CAST(X'FF' AS TEXT), description = CAST(X'64FF65' AS TEXT);
                      UPDATE tags SET name = CAST(X'77616C6BFF' AS TEXT) WHERE name = 'walk'"
    "$exe" info "$work/lib.db" --json > "$work/info.json" || fail "info --json failed"
    valid_json "$work/info.json"
    grep -q "walk�" "$work/info.json" || fail "info --json does not show the bad byte as U+FFFD"
    "$exe" query "$work/lib.db" --json > "$work/query.json" || fail "query --json failed"
    valid_json "$work/query.json"
    "$exe" export "$work/lib.db" --format bvh --out "$work/clips" > /dev/null || fail "export failed"
    valid_json "$work/clips/manifest.json"
    grep -q "grid-h-gy�" "$work/clips/manifest.json" || fail "the manifest does not name the sweep"
    ! ls -a "$work/clips" | grep -q '^\.reachdb-' || fail "export left a temporary"
    ;;
  generate-huge)
    # The documented maximum count: the remaining work is one range, not 10^12 indices.
    count=1000000000000
    run_huge() {
      (ulimit -v 2000000; exec "$exe" generate "$work/huge.db" --count $count --seed 5 --quiet --threads 1 --batch 2) \
        > "$work/huge.txt" 2>&1 &
      pid=$!
    }
    done_items() { q "$work/huge.db" "SELECT count(*) FROM job_items" 2>/dev/null || echo 0; }
    first_batch() { [ "$(done_items)" -ge 2 ]; }
    run_huge
    wait_for $pid first_batch || { cat "$work/huge.txt"; fail "generate --count $count ended: $(cat "$work/huge.txt")"; }
    rss_kb=$(sed -n 's/^VmRSS:[^0-9]*\([0-9]*\).*/\1/p' /proc/$pid/status)
    kill -9 $pid
    wait $pid 2>/dev/null || true
    echo "first run: $(done_items) indices done, resident $rss_kb kB"
    [ "$rss_kb" -lt 500000 ] || fail "generate --count $count holds $rss_kb kB"
    before=$(done_items)
    # Resumed: further indices, none twice.
    run_huge
    more() { [ "$(done_items)" -ge $((before + 2)) ]; }
    wait_for $pid more || fail "the resumed run ended: $(cat "$work/huge.txt")"
    kill -9 $pid
    wait $pid 2>/dev/null || true
    [ "$(q "$work/huge.db" "SELECT count(*) - count(DISTINCT item_index) FROM job_items")" = 0 ] \
      || fail "an index was done twice"
    [ "$(q "$work/huge.db" "SELECT min(item_index) FROM job_items")" = 0 ] || fail "the run did not start at index 0"
    "$exe" check "$work/huge.db" > /dev/null || fail "check fails on the killed library"
    ;;
  litter)
    "$exe" skeleton -o "$work/ok.bvh" > /dev/null
    # synth refuses a library that is not one before writing its clip.
    echo "not a library" > "$work/text.db"
    set +e
    "$exe" synth "$tool" --height 1.8 --velocity 1.2 --goal=-0.35,1.1,0.45 -o "$work/clip.bvh" --library "$work/text.db"
    rc=$?
    set -e
    [ $rc -eq 2 ] || fail "synth --library text.db: exit $rc, expected 2"
    [ ! -e "$work/clip.bvh" ] || fail "synth wrote the clip although the library was refused"
    # A failed import into a new path leaves no library (a truncated file is refused).
    head -c 200 "$work/ok.bvh" > "$work/short.bvh"
    set +e
    "$exe" import "$work/new.db" "$work/ok.bvh" "$work/short.bvh"
    rc=$?
    set -e
    [ $rc -eq 2 ] || fail "import of a truncated BVH: exit $rc, expected 2"
    ! ls "$work" | grep -q '^new\.db' || fail "a failed import left $(ls "$work" | grep '^new\.db')"
    ;;
  export-kill)
    # 300 short synthetic motions: long enough to be killed in every phase.
    "$tool" "$work/lib.db" 100 3 7 > /dev/null
    t0=$(date +%s%N)
    "$exe" export "$work/lib.db" --format bvh --out "$work/ref" > /dev/null
    t1=$(date +%s%N)
    complete_export "$work/ref" 300
    span_ms=$(( (t1 - t0) / 1000000 ))
    # A marker whose process runs (this shell) is another export publishing: busy.
    mkdir -p "$work/busy"
    : > "$work/busy/.reachdb-publishing-$$"
    expect 4 "is being published into by \.reachdb-publishing-$$: another export is writing there$" \
      "$exe" export "$work/lib.db" --format bvh --out "$work/busy"
    [ "$(ls -A "$work/busy")" = ".reachdb-publishing-$$" ] || fail "a busy export touched the folder"
    echo "a whole export takes $span_ms ms"
    # 4 kills at random moments, then kills while the files move into the
    # folder until 2 landed there (the move lasts milliseconds: at most 16 tries).
    i=0
    publishing_kills=0
    while [ $i -lt 4 ] || { [ $publishing_kills -lt 2 ] && [ $i -lt 20 ]; }; do
      i=$((i + 1))
      out=$work/out
      "$exe" export "$work/lib.db" --format bvh --out "$out" > /dev/null 2>&1 &
      pid=$!
      if [ $i -le 4 ]; then
        delay_ms=$(awk -v s=$span_ms -v r="$(od -An -N2 -tu2 /dev/urandom)" 'BEGIN { printf "%d", s * r / 65536 }')
        sleep "$(awk -v d=$delay_ms 'BEGIN { printf "%.3f", d / 1000 }')"
      else
        # Builtins only (a glob, no fork), so the poll is fast enough for the move.
        marker() { set -- "$out"/.reachdb-publishing-*; [ -e "$1" ]; }
        wait_for $pid marker || true
      fi
      kill -9 $pid 2>/dev/null || true
      rc=0
      wait $pid 2>/dev/null || rc=$?
      if [ $rc -ne 137 ]; then
        echo "kill $i: the export had finished (exit $rc)"
        complete_export "$out" 300
        rm -rf "$out"
        continue
      fi
      files=$(ls "$out" 2>/dev/null | wc -l)
      [ $i -le 4 ] || [ "$files" -eq 0 ] || publishing_kills=$((publishing_kills + 1))
      echo "kill $i: $files files, $(ls -a "$out" 2>/dev/null | grep -c '^\.reachdb-' || true) temporaries"
      # The same command again: the killed run's litter goes, every clip comes.
      # Killed after its files all moved and its marker went (only the staging
      # folder left to remove), the export is complete: replacing it takes --force.
      force=
      set -- "$out"/.reachdb-publishing-*
      if [ -f "$out/manifest.json" ] && [ ! -e "$1" ]; then force=--force; fi
      "$exe" export "$work/lib.db" --format bvh --out "$out" $force > "$work/rerun.txt" 2>&1 \
        || fail "re-run after kill $i: $(cat "$work/rerun.txt")"
      complete_export "$out" 300
      rm -rf "$out"
    done
    echo "$publishing_kills kills while publishing"
    [ $publishing_kills -ge 2 ] || fail "fewer than 2 kills landed while the files moved"
    ;;
  merge-kill)
    for k in 0 1; do
      "$exe" generate "$work/part$k.db" --count 16 --seed 9 --shard $k/2 --quiet --threads 1
    done
    "$exe" merge "$work/ref.db" "$work/part0.db" "$work/part1.db" 2> /dev/null
    i=0
    killed=0
    while [ $i -lt 5 ]; do
      rm -f "$work"/out.db* "$work"/.out.db*
      "$exe" merge "$work/out.db" "$work/part0.db" "$work/part1.db" 2> /dev/null &
      pid=$!
      writing() { set -- "$work"/out.db "$work"/.out.db.merge-*; [ -e "$1" ] || [ -e "$2" ]; }
      if wait_for $pid writing && kill -9 $pid 2>/dev/null; then
        killed=$((killed + 1))
        wait $pid 2>/dev/null || true
        if [ -e "$work/out.db" ]; then
          # Only a whole merge may stand at the output.
          sh "$here/../generate_cli/compare_libraries.sh" "$sqlite3" "$work/ref.db" "$work/out.db" > /dev/null \
            || fail "kill $i left a partial library at the output"
        fi
      fi
      wait $pid 2>/dev/null || true
      "$exe" merge "$work/out.db" "$work/part0.db" "$work/part1.db" 2> "$work/rerun.txt" \
        || fail "re-run after kill $i: $(cat "$work/rerun.txt")"
      sh "$here/../generate_cli/compare_libraries.sh" "$sqlite3" "$work/ref.db" "$work/out.db" > /dev/null \
        || fail "the re-run after kill $i differs from an uninterrupted merge"
      ! ls -a "$work" | grep -q '^\.out\.db\.merge-' || fail "the re-run left $(ls -a "$work" | grep '^\.out\.db')"
      i=$((i + 1))
    done
    echo "$killed of 5 merges killed while writing"
    [ $killed -ge 1 ] || fail "no merge was killed while writing"
    ;;
  *)
    fail "unknown mode $mode"
    ;;
esac
echo "$mode: ok"
