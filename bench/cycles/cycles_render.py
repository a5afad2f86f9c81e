# Renders a frame written by `mien export` (SHOT.####.scene.json and its OBJ) with Blender's
# Cycles on the CPU, denoising and adaptive sampling off, and reports the render's wall and CPU
# time. Run by bench/cycles/compare.sh (docs/BENCHMARKS.md, "Against Blender's Cycles"):
#
#   blender -b --factory-startup --python-exit-code 1 --python bench/cycles/cycles_render.py -- \
#     SCENE_JSON OUT_EXR --samples N --threads T --maps DIR --report REPORT_JSON
#
# DIR holds the scene's colour maps converted to Linear sRGB (Blender's scene-linear space),
# one per map file under its own name. Colours in the scene file are ACEScg; they are turned
# into linear Rec.709 here by the matrix OCIO's "UTILITY - ACES-AP1_to_LINEAR-REC709_BFD"
# applies (looks/config.ocio's "Linear sRGB"), so the EXR this writes is Linear sRGB.
import argparse
import json
import math
import os
import sys
import time

import bpy
from mathutils import Matrix, Vector

# ACEScg (AP1) to linear Rec.709, Bradford from the ACES white to D65 (the ACES configs' value).
AP1_TO_REC709 = ((1.70505, -0.62179, -0.08326),
                 (-0.13026, 1.14080, -0.01055),
                 (-0.02400, -0.12897, 1.15297))
# Blender's area light of power P watts over area A emits radiance P / (4 A) in Cycles 3.4
# (measured: a 1 x 0.5 m light of 3 W seen by the camera reads 1.5; docs/BENCHMARKS.md).
AREA_LIGHT_WATTS_PER_RADIANCE_AREA = 4.0


def rec709(c):
    return [sum(AP1_TO_REC709[i][j] * c[j] for j in range(3)) for i in range(3)]


def albedo709(c):
    return [min(max(x, 0.0), 1.0) for x in rec709(c)] + [1.0]


def parse():
    p = argparse.ArgumentParser()
    p.add_argument("scene")
    p.add_argument("out")
    p.add_argument("--samples", type=int, required=True)
    p.add_argument("--threads", type=int, required=True)
    p.add_argument("--maps", required=True)
    p.add_argument("--report", required=True)
    return p.parse_args(sys.argv[sys.argv.index("--") + 1:])


def image_node(nodes, links, uv_out, m, maps_dir, colour):
    if m["rotation"] != 0.0:
        raise SystemExit("a map's KHR_texture_transform rotation is not carried over")
    # mien reads (s, t) = offset + scale * (s, t), t down from the top (glTF); Blender's v is
    # up from the bottom, so v' = 1 - offset_t - scale_t + scale_t * v.
    mapping = nodes.new("ShaderNodeMapping")
    mapping.inputs["Location"].default_value = (m["offset"][0], 1.0 - m["offset"][1] - m["scale"][1], 0.0)
    mapping.inputs["Scale"].default_value = (m["scale"][0], m["scale"][1], 1.0)
    links.new(uv_out, mapping.inputs["Vector"])
    tex = nodes.new("ShaderNodeTexImage")
    path = os.path.join(maps_dir, os.path.basename(m["file"])) if colour else m["file"]
    tex.image = bpy.data.images.load(path, check_existing=True)
    tex.image.colorspace_settings.name = "Linear" if colour else "Non-Color"
    tex.interpolation = "Linear"
    tex.extension = "REPEAT"
    links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    return tex


def principled(nodes, links, d, roughness, base_out, rough_out, detail):
    """detail: the sockets of the maps every lobe shares ("metallic", "normal", "emission"), None where unmapped."""
    bsdf = nodes.new("ShaderNodeBsdfPrincipled")
    bsdf.distribution = "GGX"
    bsdf.subsurface_method = "RANDOM_WALK_FIXED_RADIUS"  # the radius is the mean free path as given
    bsdf.inputs["Specular"].default_value = d["specular_f0"] / 0.08  # Principled's F0 = 0.08 * Specular
    bsdf.inputs["Specular Tint"].default_value = 0.0
    bsdf.inputs["Sheen Tint"].default_value = 0.0
    bsdf.inputs["Roughness"].default_value = roughness
    if base_out is None:
        bsdf.inputs["Base Color"].default_value = albedo709(d["base_color"])
        bsdf.inputs["Subsurface Color"].default_value = albedo709(d["base_color"])
    else:
        links.new(base_out, bsdf.inputs["Base Color"])
        links.new(base_out, bsdf.inputs["Subsurface Color"])
    if rough_out is not None:
        links.new(rough_out, bsdf.inputs["Roughness"])
    # glTF's metallic-roughness (Appendix B): Principled's Metallic is the same mix.
    bsdf.inputs["Metallic"].default_value = d["metallic"]
    bsdf.inputs["Emission"].default_value = [max(x, 0.0) for x in rec709(d["emission"])] + [1.0]
    bsdf.inputs["Emission Strength"].default_value = 1.0
    for name, socket in (("metallic", "Metallic"), ("normal", "Normal"), ("emission", "Emission")):
        if detail[name] is not None:
            links.new(detail[name], bsdf.inputs[socket])
    mfp = d["mean_free_path_mm"]
    if max(mfp) > 0.0:
        bsdf.inputs["Subsurface"].default_value = 1.0  # also the radius's multiplier
        bsdf.inputs["Subsurface Radius"].default_value = [x * 1e-3 for x in mfp]  # mm -> m
        bsdf.inputs["Subsurface Anisotropy"].default_value = 0.0  # mien's walk is isotropic
    return bsdf


def build_material(mat, d, maps_dir):
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    if d["dielectric_ior"] > 0.0:
        # mien's cornea: camera rays refract and reflect; shadow rays and every ray after the
        # first scattering vertex pass through it (docs/render.md, "Eyes").
        glass = nodes.new("ShaderNodeBsdfGlass")
        glass.distribution = "SHARP"
        glass.inputs["IOR"].default_value = d["dielectric_ior"]
        clear = nodes.new("ShaderNodeBsdfTransparent")
        path = nodes.new("ShaderNodeLightPath")
        mix = nodes.new("ShaderNodeMixShader")
        links.new(path.outputs["Is Camera Ray"], mix.inputs["Fac"])
        links.new(clear.outputs["BSDF"], mix.inputs[1])
        links.new(glass.outputs["BSDF"], mix.inputs[2])
        links.new(mix.outputs["Shader"], out.inputs["Surface"])
        return
    if d["lambertian"]:
        diffuse = nodes.new("ShaderNodeBsdfDiffuse")
        diffuse.inputs["Color"].default_value = albedo709(d["base_color"])
        links.new(diffuse.outputs["BSDF"], out.inputs["Surface"])
        return
    uv = nodes.new("ShaderNodeTexCoord").outputs["UV"]
    # A glTF's own material: its maps multiply the constants; the look's replace them.
    scale = d.get("maps_scale_constants", False)

    def times(socket, factor, vector=False):
        node = nodes.new("ShaderNodeVectorMath" if vector else "ShaderNodeMath")
        node.operation = "MULTIPLY"
        links.new(socket, node.inputs[0])
        node.inputs[1].default_value = factor
        return node.outputs["Vector" if vector else "Value"]

    def channel(m, name):
        split = nodes.new("ShaderNodeSeparateColor")
        links.new(image_node(nodes, links, uv, m, maps_dir, False).outputs["Color"], split.inputs["Color"])
        return split.outputs[name]

    base_out = rough_out = None
    if d["base_color_map"]:
        base_out = image_node(nodes, links, uv, d["base_color_map"], maps_dir, True).outputs["Color"]
        if scale:
            base_out = times(base_out, albedo709(d["base_color"])[:3], vector=True)
    detail = {"metallic": None, "normal": None, "emission": None}
    if d["metallic_map"]:
        detail["metallic"] = channel(d["metallic_map"], "Blue")
        if scale:
            detail["metallic"] = times(detail["metallic"], d["metallic"])
    if d.get("normal_map"):
        # Tangent space from the UVs by MikkTSpace, as mien generates it (render/scene/tangents.h);
        # Blender's glTF importer reads normalTexture.scale as the node's Strength the same way.
        normal = nodes.new("ShaderNodeNormalMap")
        normal.space = "TANGENT"
        normal.inputs["Strength"].default_value = d["normal_scale"]
        links.new(image_node(nodes, links, uv, d["normal_map"], maps_dir, False).outputs["Color"], normal.inputs["Color"])
        detail["normal"] = normal.outputs["Normal"]
    if d.get("emission_map"):
        emission = image_node(nodes, links, uv, d["emission_map"], maps_dir, True).outputs["Color"]
        detail["emission"] = times(emission, [max(x, 0.0) for x in rec709(d["emission"])], vector=True)
    # occlusion_map is not carried over: Cycles traces the occlusion itself and has no such input.
    rough2_out = None
    if d["roughness_map"]:
        rough_out = channel(d["roughness_map"], "Green")
        if scale:
            rough_out = times(rough_out, d["roughness"])
        # The second lobe keeps its ratio to the mapped roughness (docs/render.md, "Maps").
        ratio = nodes.new("ShaderNodeMath")
        ratio.operation = "MULTIPLY"
        ratio.inputs[1].default_value = d["specular_lobe_2"]["roughness"] / d["roughness"]
        links.new(rough_out, ratio.inputs[0])
        rough2_out = ratio.outputs["Value"]
    surface = out.inputs["Surface"]
    if d["opacity_map"]:
        # A cutout (the lash cards): a hole for every ray where the map's alpha is below the
        # cutoff, as in mien (docs/render.md, "Maps", cutouts).
        alpha = image_node(nodes, links, uv, d["opacity_map"], maps_dir, False).outputs["Alpha"]
        hole = nodes.new("ShaderNodeMath")
        hole.operation = "LESS_THAN"
        hole.inputs[1].default_value = d["alpha_cutoff"]
        links.new(alpha, hole.inputs[0])
        cut = nodes.new("ShaderNodeMixShader")
        links.new(hole.outputs["Value"], cut.inputs["Fac"])
        links.new(nodes.new("ShaderNodeBsdfTransparent").outputs["BSDF"], cut.inputs[2])
        links.new(cut.outputs["Shader"], surface)
        surface = cut.inputs[1]
    first = principled(nodes, links, d, d["roughness"], base_out, rough_out, detail)
    w2 = d["specular_lobe_2"]["weight"]
    if w2 <= 0.0:
        links.new(first.outputs["BSDF"], surface)
        return
    # Two Principled BSDFs with the same base and medium, mixed by the second lobe's weight:
    # the specular is (1 - w) GGX(r) + w GGX(r2) over the same subsurface, as in mien.
    second = principled(nodes, links, d, d["specular_lobe_2"]["roughness"], base_out, rough2_out, detail)
    mix = nodes.new("ShaderNodeMixShader")
    mix.inputs["Fac"].default_value = w2
    links.new(first.outputs["BSDF"], mix.inputs[1])
    links.new(second.outputs["BSDF"], mix.inputs[2])
    links.new(mix.outputs["Shader"], surface)


def frame_matrix(x, y, z, origin):
    m = Matrix.Identity(4)
    for row in range(3):
        m[row][0], m[row][1], m[row][2], m[row][3] = x[row], y[row], z[row], origin[row]
    return m


def build_scene(s, args):
    sc = bpy.context.scene
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    # mien's coordinates as they are (+Y up): OBJ forward +Y, up +Z is the identity.
    bpy.ops.wm.obj_import(filepath=os.path.join(os.path.dirname(args.scene), s["mesh"]),
                          forward_axis="Y", up_axis="Z")
    head = bpy.context.selected_objects[0]
    head.data.use_auto_smooth = True  # the OBJ's normals (mien's limit normals) as custom normals
    head.data.auto_smooth_angle = math.pi
    for slot in head.material_slots:
        build_material(slot.material, s["materials"][slot.material.name.split(".")[0]], args.maps)

    cam = s["camera"]
    position, look_at, up = Vector(cam["position"]), Vector(cam["look_at"]), Vector(cam["up"])
    forward = (look_at - position).normalized()
    right = forward.cross(up).normalized()
    true_up = right.cross(forward)
    data = bpy.data.cameras.new("camera")
    data.lens = cam["focal_length_mm"]
    data.sensor_fit = "HORIZONTAL"
    data.sensor_width = cam["image_width_mm"]  # the film back's span of the image's width
    if cam["f_stop"] > 0.0:
        data.dof.use_dof = True
        data.dof.focus_distance = cam["focus_distance"]
        data.dof.aperture_fstop = cam["f_stop"]
        data.dof.aperture_blades = 0  # a disk, as mien's lens
    obj = bpy.data.objects.new("camera", data)
    obj.matrix_world = frame_matrix(right, true_up, -forward, position)  # Blender looks down -Z
    sc.collection.objects.link(obj)
    sc.camera = obj

    for i, l in enumerate(s["area_lights"]):
        u, v = Vector(l["edge_u"]), Vector(l["edge_v"])
        radiance = [max(x, 0.0) for x in rec709(l["radiance"])]
        peak = max(radiance)
        data = bpy.data.lights.new(f"light{i}", "AREA")
        data.shape = "RECTANGLE"
        data.size, data.size_y = u.length, v.length
        data.color = [x / peak for x in radiance]
        data.energy = AREA_LIGHT_WATTS_PER_RADIANCE_AREA * u.length * v.length * peak
        data.cycles.cast_shadow = True
        obj = bpy.data.objects.new(f"light{i}", data)
        # Blender's area light emits along its -Z: X = u, Y = -v, Z = -(u x v).
        obj.matrix_world = frame_matrix(u.normalized(), -v.normalized(), -Vector(l["normal"]),
                                        Vector(l["center"]))
        sc.collection.objects.link(obj)

    # The environment: bottom + (top - bottom) * (d.y + 1) / 2 for the ray's direction d.
    env = s["environment"]
    world = bpy.data.worlds.new("environment")
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    nodes.clear()
    coords = nodes.new("ShaderNodeTexCoord")
    split = nodes.new("ShaderNodeSeparateXYZ")
    links.new(coords.outputs["Generated"], split.inputs["Vector"])
    t = nodes.new("ShaderNodeMapRange")
    t.inputs["From Min"].default_value = -1.0
    t.inputs["From Max"].default_value = 1.0
    links.new(split.outputs["Y"], t.inputs["Value"])
    mix = nodes.new("ShaderNodeMixRGB")
    mix.use_clamp = True
    links.new(t.outputs["Result"], mix.inputs["Fac"])
    mix.inputs["Color1"].default_value = rec709(env["bottom"]) + [1.0]
    mix.inputs["Color2"].default_value = rec709(env["top"]) + [1.0]
    background = nodes.new("ShaderNodeBackground")
    links.new(mix.outputs["Color"], background.inputs["Color"])
    out = nodes.new("ShaderNodeOutputWorld")
    links.new(background.outputs["Background"], out.inputs["Surface"])
    world.cycles.sampling_method = "NONE"  # the environment by BSDF rays only, as in mien
    sc.world = world

    r = s["render"]
    sc.render.engine = "CYCLES"
    c = sc.cycles
    c.device = "CPU"
    c.samples = args.samples
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = 0
    c.sample_clamp_direct = 0.0    # mien clamps nothing
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0            # no filter glossy (a bias mien does not take)
    c.caustics_reflective = True
    c.caustics_refractive = True
    # mien's max_depth counts surface interactions (1 = direct light only); Cycles' bounces
    # count the ones after the first.
    bounces = r["max_depth"] - 1
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = bounces
    c.transparent_max_bounces = 8  # the cornea's pass-through rays
    c.volume_bounces = 0
    c.pixel_filter_type = "BOX"    # mien's box filter over the pixel
    c.filter_width = 1.0
    sc.render.film_transparent = True  # the beauty is the subject only, as mien's R, G, B
    sc.render.resolution_x, sc.render.resolution_y = r["width"], r["height"]
    sc.render.resolution_percentage = 100
    sc.render.threads_mode = "FIXED"
    sc.render.threads = args.threads
    settings = sc.render.image_settings
    settings.file_format = "OPEN_EXR"
    settings.color_depth = "16"  # half float, as mien's EXR
    settings.color_mode = "RGBA"
    settings.exr_codec = "ZIP"
    sc.render.filepath = args.out


def main():
    args = parse()
    with open(args.scene) as f:
        s = json.load(f)
    build_scene(s, args)
    wall, cpu = time.perf_counter(), time.process_time()
    bpy.ops.render.render(write_still=True)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    with open(args.report, "w") as f:
        json.dump({"renderer": "cycles", "blender": bpy.app.version_string, "samples": args.samples,
                   "threads": args.threads, "sampling_pattern": bpy.context.scene.cycles.sampling_pattern,
                   "render_wall_s": wall, "render_cpu_s": cpu}, f)
        f.write("\n")


main()
