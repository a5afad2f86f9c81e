# Run by Blender: blender -b --python-exit-code 1 --python import_glb.py -- FILE.glb OBJ_DIR SHOT FRAME...
# Imports a mien .glb with Blender's own glTF importer, steps the scene to each FRAME (1-based,
# mien's numbering) and checks every vertex of the evaluated mesh (shape keys, then the
# armature) against OBJ_DIR/SHOT.FRAME.obj, the posed control mesh `mien animate` wrote.
import json
import struct
import sys

import bpy
import numpy as np

TOLERANCE_M = 1e-5  # 0.01 mm

args = sys.argv[sys.argv.index("--") + 1:]
glb, obj_dir, shot, frames = args[0], args[1], args[2], [int(a) for a in args[3:]]

# The glTF's own JSON and binary chunk: the rest positions and the primitives' indices.
with open(glb, "rb") as f:
    data = f.read()
magic, version, _ = struct.unpack_from("<4sII", data, 0)
assert magic == b"glTF" and version == 2, "not a glTF 2.0 binary"
json_length, = struct.unpack_from("<I", data, 12)
gltf = json.loads(data[20:20 + json_length])
binary = data[20 + json_length + 8:]


def accessor(index, dtype, width):
    a = gltf["accessors"][index]
    view = gltf["bufferViews"][a["bufferView"]]
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    return np.frombuffer(binary, dtype=dtype, count=a["count"] * width, offset=start).reshape(a["count"], width)


mesh = gltf["meshes"][0]
rest = accessor(mesh["primitives"][0]["attributes"]["POSITION"], np.float32, 3)
component = {5125: np.uint32, 5123: np.uint16}
# The character vertex each glTF vertex is: a UV seam's copies (after the character's own
# vertices) name theirs in _MIEN_VERTEX (docs/character.md).
attributes = mesh["primitives"][0]["attributes"]
source = (accessor(attributes["_MIEN_VERTEX"], component[gltf["accessors"][attributes["_MIEN_VERTEX"]]["componentType"]], 1).ravel()
          if "_MIEN_VERTEX" in attributes else np.arange(len(rest)))
# Blender's importer makes a vertex per used index of each primitive in turn, in index order;
# the rest positions check that reading below.
order = np.concatenate([
    np.unique(accessor(p["indices"], component[gltf["accessors"][p["indices"]]["componentType"]], 1))
    for p in mesh["primitives"]])

fps = gltf["scenes"][0]["extras"]["mien"]["fps"]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = round(fps)
scene.render.fps_base = round(fps) / fps
# Shading "SMOOTH": the importer's default ("NORMALS") fails on Debian 12, whose numpy 1.24 has
# no np.bool any more (io_scene_gltf2 3.4's set_poly_smoothing).
bpy.ops.import_scene.gltf(filepath=glb, import_shading="SMOOTH")
obj = next(o for o in scene.objects if o.type == "MESH")
assert len(obj.data.vertices) == len(order), f"{len(obj.data.vertices)} vertices imported, {len(order)} expected"
assert obj.data.shape_keys is not None and len(obj.data.shape_keys.key_blocks) == len(mesh["primitives"][0]["targets"]) + 1


def to_blender(p):  # glTF's y-up to Blender's z-up, as the importer converts
    return np.stack([p[:, 0], -p[:, 2], p[:, 1]], axis=1)


def evaluated_world():
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    m = evaluated.to_mesh()
    co = np.empty(len(m.vertices) * 3, dtype=np.float64)
    m.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    world = np.array(obj.matrix_world)
    return co.reshape(-1, 3) @ world[:3, :3].T + world[:3, 3]


base = np.empty(len(obj.data.vertices) * 3, dtype=np.float64)
obj.data.vertices.foreach_get("co", base)
rest_error = np.abs(base.reshape(-1, 3) - to_blender(rest[order])).max()
assert rest_error < 1e-6, f"imported rest positions differ from the glTF's by {rest_error} m"

for frame in frames:
    with open(f"{obj_dir}/{shot}.{frame:04d}.obj") as f:
        expected = np.array([[float(x) for x in line.split()[1:4]] for line in f if line.startswith("v ")])
    scene.frame_set(frame - 1)  # the importer keys time t at Blender frame t * fps; mien's frame n is at (n - 1) / fps
    got = evaluated_world()
    error = np.linalg.norm(got - to_blender(expected[source[order]]), axis=1)
    moved = np.linalg.norm(expected[source] - rest, axis=1).max()
    print(f"frame {frame}: worst vertex {error.max() * 1e3:.5f} mm off the posed mesh (largest motion {moved * 1e3:.2f} mm)")
    assert error.max() < TOLERANCE_M, f"frame {frame}: vertex {int(error.argmax())} is {error.max() * 1e3:.4f} mm off"
print(f"{glb}: {len(frames)} frames match the posed meshes within {TOLERANCE_M * 1e3} mm")
