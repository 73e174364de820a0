#!/bin/sh
# sweep_by_name.sh REACHDB SQLITE3 WORKDIR: --sweep is a name, --sweep-id an
# id. Two generate runs make sweeps 1 and 2; sweep 2 renamed "1": --sweep 1
# selects sweep 2 (it used to pick id 1), --sweep-id 1 selects sweep 1.
set -eu
exe=$1 sqlite3=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
lib="$work/lib.db"
"$exe" generate "$lib" --count 8 --seed 1 --threads 1 --quiet
"$exe" generate "$lib" --count 8 --seed 2 --threads 1 --quiet
"$sqlite3" "$lib" "UPDATE sweeps SET name = '1' WHERE id = 2"
ids() { "$sqlite3" "$lib" "SELECT id FROM motions WHERE sweep_id = $1 ORDER BY id"; }
[ "$("$exe" query "$lib" --sweep 1 --ids)" = "$(ids 2)" ] || { echo "--sweep 1 is not the sweep named 1"; exit 1; }
[ "$("$exe" query "$lib" --sweep-id 1 --ids)" = "$(ids 1)" ] || { echo "--sweep-id 1 is not sweep 1"; exit 1; }
rc=0
"$exe" query "$lib" --sweep 3 2> "$work/err.txt" || rc=$?
[ "$rc" -eq 2 ]
grep -qx "reachdb: no sweep named '3' in library '$lib' (a sweep is selected by its name or, separately, by its id)" "$work/err.txt"
"$exe" query --help | grep -q -- "--sweep-id"
