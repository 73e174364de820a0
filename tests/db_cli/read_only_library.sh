#!/bin/sh
# read_only_library.sh REACHDB WORKDIR: a library on a real read-only file
# system (a read-only bind mount in a private mount namespace: as root, or in
# an unprivileged user namespace otherwise). The reading commands read it;
# the writing ones say the file system is read-only (exit 3).
set -eu
exe=$1 work=$2
ro="$work/ro"
if [ "${REACHDB_IN_NAMESPACE:-}" != 1 ]; then
  rm -rf "$work"
  mkdir -p "$ro" "$work/out"
  # Closed by generate: a WAL library without -wal or -shm, as it is copied or shipped.
  "$exe" generate "$ro/library.db" --count 20 --seed 3 --threads 1 --quiet
  if [ "$(id -u)" = 0 ]; then ns="unshare -m"; else ns="unshare -rm"; fi
  REACHDB_IN_NAMESPACE=1 exec $ns sh "$0" "$@"
fi
mount --bind "$ro" "$ro"
mount -o remount,bind,ro "$ro"
if touch "$ro/probe" 2>/dev/null; then echo "$ro is not read-only"; exit 1; fi
lib="$ro/library.db"
"$exe" info "$lib" > "$work/info.txt"
grep -q ": schema version [0-9]*, [0-9]* motions$" "$work/info.txt"
"$exe" query "$lib" --limit 2 --ids > "$work/ids.txt"
[ "$(wc -l < "$work/ids.txt")" -eq 2 ]
"$exe" check "$lib" | grep -q ": ok ("
"$exe" export "$lib" --format bvh --out "$work/out/clips" --ids "$(head -1 "$work/ids.txt")" > /dev/null
ls "$work/out/clips/"*.bvh > /dev/null
for cmd in "generate $lib --count 30 --seed 3 --quiet" "import $lib $work/out/clips/$(ls "$work/out/clips" | grep bvh | head -1)"; do
  rc=0
  # shellcheck disable=SC2086
  "$exe" $cmd 2> "$work/err.txt" || rc=$?
  [ "$rc" -eq 3 ] || { echo "reachdb $cmd: exit $rc, expected 3"; cat "$work/err.txt"; exit 1; }
  grep -qx "reachdb: library '$lib' is on a read-only file system: this command writes to it" "$work/err.txt"
done
echo "read-only library: read by info, query, check, export; refused by generate, import (exit 3)"
