#!/bin/sh
# control_bytes.sh REACHDB WORKDIR: a BVH whose joint is named with terminal
# escape sequences (ESC [ 3 1 m, a bell) and whose CHANNELS are bad: the error
# quotes the name with the control bytes escaped (\x1b, \x07), none raw.
set -eu
exe=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
esc=$(printf '\033')
bel=$(printf '\007')
printf 'HIERARCHY\nROOT %s[31mRed%s\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Wrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0\n' "$esc" "$bel" > "$work/escape.bvh"
rc=0
"$exe" import "$work/lib.db" "$work/escape.bvh" 2> "$work/err.txt" || rc=$?
[ "$rc" -eq 2 ] || { echo "exit $rc, expected 2"; exit 1; }
if grep -q "$esc\|$bel" "$work/err.txt"; then echo "raw control bytes on stderr"; exit 1; fi
grep -F 'of joint \x1b[31mRed\x07' "$work/err.txt"
