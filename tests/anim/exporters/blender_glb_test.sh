#!/bin/sh
# The animated .glb through Blender's glTF importer (docs/exports.md): `mien animate` writes the
# shot's .glb and the posed control meshes of some frames; import_glb.py imports the .glb,
# steps to those frames and compares every vertex. Skipped (77) where blender is not installed.
# Usage: blender_glb_test.sh MIEN SCRIPT OUT_DIR
set -eu
mien=$1 script=$2 out=$3
. "$(dirname "$0")/require_blender.sh"
rm -rf "$out"
# Frames 10-40 run through the words: jaw, lips, head and gaze move; every fifth is checked.
"$mien" animate "$script" -o "$out" --frames 10-40 --obj-sequence --glb "$out/glb/blender.glb"
frames=$(seq 10 5 40)
exec blender -b --factory-startup --python-exit-code 1 --python "$(dirname "$0")/import_glb.py" -- \
  "$out/glb/blender.glb" "$out" blender $frames
