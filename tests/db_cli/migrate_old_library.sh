#!/bin/sh
# migrate_old_library.sh REACHDB SQLITE3 FIXTURE WORKDIR: a library of an
# older schema (the frozen version-4 fixture) is refused by a reading command
# with the way to migrate it, untouched; `check --migrate` migrates it in
# place and checks it; then the reading command works.
set -eu
exe=$1 sqlite3=$2 fixture=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
lib="$work/old.db"
"$sqlite3" "$lib" < "$fixture"
before=$(cksum < "$lib")
rc=0
"$exe" info "$lib" 2> "$work/err.txt" || rc=$?
[ "$rc" -eq 2 ] || { echo "info exited $rc"; exit 1; }
grep -q "has schema version 4, older than .*: migrate it with reachdb check --migrate" "$work/err.txt" \
  || { cat "$work/err.txt"; exit 1; }
[ "$(cksum < "$lib")" = "$before" ] || { echo "a refused read changed the file"; exit 1; }
"$exe" check "$lib" --migrate > "$work/check.txt" 2> "$work/check_err.txt"
grep -q ": ok (2 motions" "$work/check.txt" || { cat "$work/check.txt"; exit 1; }
grep -q "is at schema version" "$work/check_err.txt"
"$exe" info "$lib" | grep -q "2 motions"
