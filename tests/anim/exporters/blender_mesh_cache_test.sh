#!/bin/sh
# The point caches through Blender's Mesh Cache modifier (docs/exports.md): `mien animate`
# writes the rest mesh, the PC2 and MDD caches of frames 10-40 and those frames' OBJs;
# import_mesh_cache.py imports the rest OBJ, reads each cache with the modifier and compares
# every vertex at some frames with the OBJ. Skipped (77) where blender is not installed.
# Usage: blender_mesh_cache_test.sh MIEN SCRIPT OUT_DIR
set -eu
mien=$1 script=$2 out=$3
. "$(dirname "$0")/require_blender.sh"
rm -rf "$out"
"$mien" animate "$script" -o "$out" --frames 10-40 --mdd --obj-sequence
exec blender -b --factory-startup --python-exit-code 1 --python "$(dirname "$0")/import_mesh_cache.py" -- \
  "$out" blender 10 10 25 40
