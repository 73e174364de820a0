#!/bin/sh
# compare_libraries.sh SQLITE3 A.db B.db: exit 0 when the two libraries hold
# the same motions (every column but created_at, exact REAL values), the same
# frame BLOB bytes, skeletons, models, sweeps, jobs with their done counts and
# job rejection counts; else print the first differences and exit 1.
set -eu
sqlite3=$1
dump() {
  cols=$("$sqlite3" "$1" "SELECT group_concat('quote(' || name || ')', ' || ''|'' || ') FROM pragma_table_info('motions') WHERE name <> 'created_at'")
  "$sqlite3" "$1" "SELECT $cols FROM motions ORDER BY id;" \
    "SELECT motion_id, hex(keyframes), hex(frames) FROM motion_frames ORDER BY motion_id;" \
    "SELECT id, kind, quote(height_m), joint_count, joint_names, joint_parents, hex(offsets) FROM skeletons ORDER BY id;" \
    "SELECT id, name, file_sha256, training_config, validation_metrics FROM models ORDER BY id;" \
    "SELECT id, name, description, config FROM sweeps ORDER BY id;" \
    "SELECT id, key, description, item_count, (SELECT count(*) FROM job_items i WHERE i.job_id = j.id) FROM jobs j ORDER BY id;" \
    "SELECT reason, count FROM job_rejections ORDER BY reason;"
}
dump "$2" > "$2.dump"
dump "$3" > "$3.dump"
if ! cmp -s "$2.dump" "$3.dump"; then
  echo "libraries differ: $2 $3"
  diff "$2.dump" "$3.dump" | cut -c1-300 | head -20
  exit 1
fi
rows=$("$sqlite3" "$2" "SELECT count(*) FROM motions")
[ "$rows" -gt 0 ] || { echo "no motions in $2"; exit 1; }
echo "same: $rows motions"
