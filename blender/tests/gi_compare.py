"""covariant's path tracer against Cycles' on a scene where light bounces; run by ctest
(blender.gi_matches_cycles, at --scale 0.5) as

  PYTHONPATH=build/release/python blender -b --factory-startup --python-exit-code 1 \
      --python blender/tests/gi_compare.py -- --out FOLDER [--spp N] [--bounces N] [--scale S] \
      [--figure docs/gi-vs-cycles.png]

The scene (OBJECTS) is a box open to the camera: a white floor and back wall, a red wall lit by a
sun from the right, a green wall in the sun's shade, two white spheres; no world (black), so that
all the light on the green wall, and all the light under the spheres, has bounced. Cycles gets it
as glTF through Blender's importer, its Principled BSDFs replaced by Lambertian Diffuse BSDFs of
the base colours; covariant gets the same objects, matrices, camera and sun in its own format with
"diffuse" (Lambertian) materials: both compute one integral, whatever their BRDF models do (those
are compared in pbr_compare.py). Each renderer renders it twice, direct light only (covariant's
`direct` integrator, Cycles' max_bounces 0) and path traced (covariant's `path` with
--max-bounces N, every Cycles bounce limit N), with the same size and samples, a 1 px box pixel
filter, no denoiser, no clamping, in linear radiance. Per region (each object's pixels in both
renders, away from its silhouette; the floor also split into its halves) it prints and checks the
ratio of the mean radiances covariant/Cycles of the direct images, of the path-traced ones and of
the light bouncing adds (path minus direct).
"""
import argparse
import json
import math
import os
import sys

import numpy

numpy.bool = numpy.bool_  # Blender 3.4's glTF importer on Debian's numpy 1.24
import bpy  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare  # noqa: E402
import pbr_scenes  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cycles_import import import_gltf_for_cycles  # noqa: E402

SIZE = (240, 180)  # at scale 1
# covariant/Cycles per region. Both are Lambertian with the same albedos, so both direct images are
# one estimate of one integral: within DIRECT_TOLERANCE (the small sphere's tessellations differ:
# 1.3%); the path-traced ones within PATH_TOLERANCE; the bounced light alone, a difference of two
# noisy images, within BOUNCED_TOLERANCE (at the test's 16 samples the worst region is off by 2.9%,
# at 64 by 0.9%).
DIRECT_TOLERANCE, PATH_TOLERANCE, BOUNCED_TOLERANCE = 0.025, 0.025, 0.06


def arguments():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", required=True, help="folder for the scene and the renders")
    parser.add_argument("--spp", type=int, default=16)
    parser.add_argument("--bounces", type=int, default=4)
    parser.add_argument("--scale", type=float, default=1.0, help="of the image's size")
    parser.add_argument("--figure", help="write the side-by-side figure (PNG) here")
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return parser.parse_args(argv)


def turn(axis, degrees):
    """The unit quaternion (x, y, z, w) of a turn about a coordinate axis."""
    half = math.radians(degrees) / 2
    q = [0.0, 0.0, 0.0, math.cos(half)]
    q["xyz".index(axis)] = math.sin(half)
    return q


def matrix(node):
    """A node's T R S as a 4x4 matrix."""
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * np.array(node.get("scale", [1.0, 1.0, 1.0]))
    m[:3, 3] = node.get("translation", [0.0, 0.0, 0.0])
    return m


# The box: per object its glTF node, its colour and its shape. "quad" is pbr_scenes.quad(2) (the
# xy square facing +z), which is covariant's "plane" (the xz square [-1, 1]^2 facing +y) turned
# by 90 degrees about x and scaled by 2.
HALF = 2.0
OBJECTS = [
    ("floor", "white", "quad", {"rotation": turn("x", -90)}),
    ("back wall", "white", "quad", {"translation": [0, 2, -2]}),
    ("red wall", "red", "quad", {"translation": [-2, 2, 0], "rotation": turn("y", 90)}),
    ("green wall", "green", "quad", {"translation": [2, 2, 0], "rotation": turn("y", -90)}),
    ("sphere", "white", "sphere", {"translation": [-0.7, 0.7, -0.3], "scale": [0.7] * 3}),
    ("small sphere", "white", "sphere", {"translation": [0.9, 0.5, 0.6], "scale": [0.5] * 3}),
]
NAMES = [name for name, *_ in OBJECTS]
COLORS = {"white": (0.8, 0.8, 0.8), "red": (0.8, 0.1, 0.08), "green": (0.1, 0.7, 0.12)}
EYE, YFOV = (0.0, 1.6, 7.5), 40.0
SUN_LUX, SUN_DIRECTION = 3.0, (-0.6, -1.0, -0.5)  # from the upper right, in front
QUAD_FROM_PLANE = matrix({"rotation": turn("x", 90), "scale": [HALF] * 3})


def gltf_scene(folder):
    """The box as glTF, for Cycles (Blender's importer)."""
    g = pbr_scenes.Gltf()
    materials = {k: g.material({"name": k, "doubleSided": True, "pbrMetallicRoughness": {
        "baseColorFactor": [*c, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}})
        for k, c in COLORS.items()}
    meshes = {}
    for name, color, shape, node in OBJECTS:
        if (shape, color) not in meshes:
            data = pbr_scenes.quad(HALF) if shape == "quad" else pbr_scenes.uv_sphere()
            meshes[shape, color] = g.mesh(*data, materials[color])
        g.node({"name": name, "mesh": meshes[shape, color], **node})
    g.camera(EYE, YFOV, SIZE[0] / SIZE[1])
    g.light({"type": "directional", "intensity": SUN_LUX, "name": "sun"},
            {"name": "sun", "rotation": pbr_scenes.rotation_to(SUN_DIRECTION)})
    path = os.path.join(folder, "gi.gltf")
    g.write(path)
    return path


def json_scene(folder, size):
    """The same box in covariant's scene format, with Lambertian ("diffuse") materials."""
    instances = []
    for name, color, shape, node in OBJECTS:
        m = matrix(node) @ (QUAD_FROM_PLANE if shape == "quad" else np.eye(4))
        instances.append({"name": name, "mesh": "plane" if shape == "quad" else "ball",
                          "material": color, "transform": {"matrix": m[:3].ravel().tolist()}})
    scene = {
        "camera": {"eye": list(EYE), "look_at": [EYE[0], EYE[1], EYE[2] - 1.0],
                   "fov_y_deg": YFOV, "resolution": list(size)},
        # glTF's lux over covariant's unit of pi lux (docs/scene-format.md, Lights).
        "lights": [{"type": "directional", "direction": list(SUN_DIRECTION),
                    "intensity": SUN_LUX / math.pi}],
        "materials": {k: {"type": "diffuse", "albedo": list(c)} for k, c in COLORS.items()},
        "meshes": {"plane": {"shape": "plane"}, "ball": {"shape": "sphere"}},
        "instances": instances}
    path = os.path.join(folder, "gi.json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    return path


def render_covariant(path, size, spp, bounces):
    import covariant
    scene = covariant.load(path)
    names = [i.get("name", "") for i in covariant.info(scene, instances=True)["instance_list"]]
    images = []
    for integrator in ("direct", "path"):
        out = covariant.render(scene, spp=spp, resolution=size, aovs=("instance",),
                               integrator=integrator, max_bounces=bounces)
        images.append(out["color"][..., :3])
    ids = np.zeros(out["instance"].shape[:2], np.int32)
    for k, name in enumerate(names):
        if name in NAMES:
            ids[out["instance"][..., 0] == k] = NAMES.index(name) + 1
    return images, ids


def lambertian(material):
    """The imported Principled BSDF replaced by a Diffuse BSDF (roughness 0: Lambert's) of its
    base colour, covariant's "diffuse" material."""
    tree = material.node_tree
    principled = next(n for n in tree.nodes if n.type == "BSDF_PRINCIPLED")
    output = next(n for n in tree.nodes if n.type == "OUTPUT_MATERIAL")
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = principled.inputs["Base Color"].default_value
    diffuse.inputs["Roughness"].default_value = 0.0
    tree.links.new(diffuse.outputs["BSDF"], output.inputs["Surface"])


def render_cycles(path, size, spp, bounces, folder):
    scene = import_gltf_for_cycles(path)
    for material in bpy.data.materials:
        lambertian(material)
    for obj in scene.objects:
        obj.pass_index = NAMES.index(obj.name) + 1 if obj.name in NAMES else 0
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    layer = scene.view_layers[0]
    layer.use_pass_z = layer.use_pass_normal = layer.use_pass_object_index = True
    compare.cycles_settings(scene)
    cycles = scene.cycles
    cycles.samples = spp
    cycles.pixel_filter_type = "BOX"  # a 1 px box, covariant's pixel
    cycles.seed = 0
    cycles.caustics_reflective = cycles.caustics_refractive = True
    cycles.blur_glossy = 0.0
    cycles.sample_clamp_direct = cycles.sample_clamp_indirect = 0.0
    cycles.light_sampling_threshold = 0.0
    images = []
    for count in (0, bounces):
        for limit in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
                      "volume_bounces", "transparent_max_bounces"):
            setattr(cycles, limit, count)
        passes, _ = compare.render(scene, "CYCLES", os.path.join(folder, f"bounces-{count}"))
        images.append(passes["Image"][..., :3])
    return images, passes["IndexOB"][..., 0].round().astype(np.int32)


def regions(ours_ids, cycles_ids):
    """Each object's pixels in both renders, away from its silhouette; the floor's halves."""
    keep = compare.interior(ours_ids[..., None], cycles_ids[..., None])
    masks = {name: keep & (ours_ids == k + 1) for k, name in enumerate(NAMES)}
    left = np.zeros_like(keep)
    left[:, : keep.shape[1] // 2] = True
    masks["floor, left half"] = masks["floor"] & left
    masks["floor, right half"] = masks["floor"] & ~left
    return masks


def ratio(a, b):
    return a.mean(0).sum() / max(b.mean(0).sum(), 1e-9)


def rows(ours, theirs, masks):
    """(region, pixels, direct, path and bounced light's ratio covariant/Cycles, the share of
    bounced light in Cycles' path-traced region)."""
    out = []
    for name, mask in masks.items():
        if mask.sum() == 0:
            continue
        (d_a, p_a), (d_b, p_b) = ([image[mask] for image in images] for images in (ours, theirs))
        share = 1.0 - d_b.mean(0).sum() / max(p_b.mean(0).sum(), 1e-9)
        out.append((name, int(mask.sum()), ratio(d_a, d_b), ratio(p_a, p_b),
                    ratio(p_a - d_a, p_b - d_b), share))
    return out


def print_rows(table):
    print("region, pixels, covariant/Cycles: direct, path traced, bounced light alone; "
          "bounced share of Cycles' path-traced radiance")
    for name, count, direct, path, bounced, share in table:
        print(f"  {name:<20} {count:6d}  {direct:7.4f}  {path:7.4f}  {bounced:7.4f}  {share:6.1%}")


def check(table):
    """Every region within the tolerances, the green wall (in the sun's shade) lit by bounced light
    alone in both; False, with what failed printed, otherwise."""
    ok = len(table) == len(NAMES) + 2
    for name, _count, direct, path, bounced, share in table:
        unlit = name == "green wall"
        good = (abs(direct - 1.0) <= DIRECT_TOLERANCE or (unlit and share > 0.999)) and \
            abs(path - 1.0) <= PATH_TOLERANCE and abs(bounced - 1.0) <= BOUNCED_TOLERANCE
        if not good:
            print(f"FAIL: {name}: direct {direct:.4f}, path {path:.4f}, bounced {bounced:.4f}, "
                  f"bounced share {share:.1%}")
        ok &= good
    print(("ok" if ok else "FAIL") + f": {len(table)} regions: direct within "
          f"{DIRECT_TOLERANCE:.1%}, path traced within {PATH_TOLERANCE:.1%}, bounced light within "
          f"{BOUNCED_TOLERANCE:.0%}")
    return ok


def main():
    args = arguments()
    folder = os.path.join(args.out, "scene")
    os.makedirs(folder, exist_ok=True)
    size = tuple(int(round(s * args.scale)) for s in SIZE)
    ours, ours_ids = render_covariant(json_scene(folder, size), size, args.spp, args.bounces)
    theirs, cycles_ids = render_cycles(gltf_scene(folder), size, args.spp, args.bounces,
                                       args.out)
    print(f"gi: {size[0]}x{size[1]}, {args.spp} spp, {args.bounces} bounces")
    table = rows(ours, theirs, regions(ours_ids, cycles_ids))
    print_rows(table)
    ok = check(table)
    if args.figure:  # direct light above, path traced below
        compare.write_figure(args.figure, list(zip(ours, theirs)))
    if not ok:
        sys.exit(1)


main()
