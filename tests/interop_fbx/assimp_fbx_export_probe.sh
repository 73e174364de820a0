#!/usr/bin/env bash
# Why reachdb writes FBX itself: export a one-quad OBJ and a reachdb glb clip
# with Assimp's own FBX exporters (binary "fbx", ASCII "fbxa") and try to read
# the results back with Assimp and Blender. With Debian 12's Assimp 5.2.5 the
# binary files are unreadable (Assimp issue 4686, fixed in 5.3.0) and Blender
# refuses ASCII FBX. Not a CTest: it documents a third-party defect
# (docs/fbx-gltf.md quotes its output).
#   tests/interop_fbx/assimp_fbx_export_probe.sh <folder> [<clip.glb>]
set -uo pipefail
out="${1:?usage: assimp_fbx_export_probe.sh <folder> [<clip.glb>]}"
mkdir -p "$out"
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n' > "$out/quad.obj"
sources=("$out/quad.obj")
[ $# -ge 2 ] && sources+=("$2")
dpkg-query -W -f='assimp-utils ${Version}\n' assimp-utils 2>/dev/null
for src in "${sources[@]}"; do
  base="$(basename "${src%.*}")"
  for fmt in fbx fbxa; do
    dst="$out/${base}_assimp_${fmt}.fbx"
    assimp export "$src" "$dst" -f"$fmt" > /dev/null 2>&1 || echo "$dst: assimp export failed"
    echo "== $(basename "$dst") ($(stat -c %s "$dst") bytes)"
    echo -n "  assimp info: "
    assimp info "$dst" 2>&1 | grep -E "ERROR|Nodes:" | head -1
    echo -n "  blender import: "
    blender -b --factory-startup --python-expr "
import bpy, sys
try:
    bpy.ops.import_scene.fbx(filepath='$dst')
    print('RESULT imported', len(bpy.data.objects), 'objects')
except Exception as e:
    print('RESULT', str(e).strip().splitlines()[-1])
" 2>&1 | grep RESULT | sed 's/^RESULT //'
  done
done
