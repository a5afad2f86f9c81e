# Run by Blender: blender -b --python-exit-code 1 --python import_mesh_cache.py -- DIR SHOT FIRST FRAME...
# Imports DIR/SHOT.obj (the rest mesh `mien animate` writes) with Blender's OBJ importer, adds a
# Mesh Cache modifier reading DIR/SHOT.pc2, then DIR/SHOT.mdd, as docs/exports.md says to (time
# mode Frame, Frame Start the cache's first frame FIRST), steps the scene to each FRAME (mien's
# numbering) and checks every vertex against DIR/SHOT.FRAME.obj, the posed mesh of that frame.
import sys

import bpy
import numpy as np

args = sys.argv[sys.argv.index("--") + 1:]
out, shot, first, frames = args[0], args[1], int(args[2]), [int(a) for a in args[3:]]


def obj_vertices(path):
    with open(path) as f:
        return np.array([[float(x) for x in line.split()[1:4]] for line in f if line.startswith("v ")])


bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
bpy.ops.wm.obj_import(filepath=f"{out}/{shot}.obj")
obj = next(o for o in scene.objects if o.type == "MESH")
rest = obj_vertices(f"{out}/{shot}.obj")
# The importer keeps the OBJ's y-up coordinates and turns the object a quarter about x, so the
# mesh's own coordinates are mien's, which the cache holds: the modifier's axes stay +Y, +Z.
base = np.empty(len(obj.data.vertices) * 3)
obj.data.vertices.foreach_get("co", base)
assert len(obj.data.vertices) == len(rest), f"{len(obj.data.vertices)} vertices imported, {len(rest)} in the OBJ"
assert np.abs(base.reshape(-1, 3) - rest).max() < 1e-7, "the importer changed the vertices' order or coordinates"

for cache_format in ("PC2", "MDD"):
    modifier = obj.modifiers.new("mien", "MESH_CACHE")
    modifier.cache_format = cache_format
    modifier.filepath = f"{out}/{shot}.{cache_format.lower()}"
    modifier.time_mode = "FRAME"
    modifier.frame_start = first
    for frame in frames:
        scene.frame_set(frame)
        evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
        mesh = evaluated.to_mesh()
        got = np.empty(len(mesh.vertices) * 3)
        mesh.vertices.foreach_get("co", got)
        evaluated.to_mesh_clear()
        expected = obj_vertices(f"{out}/{shot}.{frame:04d}.obj")
        error = np.linalg.norm(got.reshape(-1, 3) - expected, axis=1).max()
        moved = np.linalg.norm(expected - rest, axis=1).max()
        print(f"{cache_format} frame {frame}: worst vertex {error * 1e3:.6f} mm off the posed mesh (largest motion {moved * 1e3:.2f} mm)")
        assert moved > 1e-3, f"frame {frame}: the face did not move"
        assert error < 1e-7, f"{cache_format} frame {frame}: vertex {int(error.argmax())} is {error * 1e3:.6f} mm off"
    obj.modifiers.remove(modifier)
print(f"{out}: PC2 and MDD match the posed meshes at frames {frames}")
