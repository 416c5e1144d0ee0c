"""covariant's path tracer against Cycles' on a glTF scene where light bounces; run as

  PYTHONPATH=build/release/python blender -b --factory-startup --python-exit-code 1 \
      --python blender/tests/gi_compare.py -- --out FOLDER [--spp N] [--bounces N] [--scale S] \
      [--figure docs/gi-vs-cycles.png]

The scene (gi_scene below) is a box open to the camera: a white floor and back wall, a red wall
lit by a sun from the right, a green wall in the sun's shadow, a white sphere and a white satin
sphere; no world (black), so that every bit of light on the green wall and under the spheres has
bounced. Each renderer renders it twice, direct light only (covariant's `direct` integrator,
Cycles' max_bounces 0) and path traced (covariant's `path` with --max-bounces N, every Cycles
bounce limit N), with the same camera, size, samples, a 1 px box pixel filter, no denoiser, no
clamping, in linear radiance. Per region (each object's pixels in both renders, away from its
silhouette; the floor also split into its left and right halves) it prints the ratio of the mean
radiances covariant/Cycles of the direct images, of the path-traced ones and of what bouncing
adds (path minus direct): the last one is the global illumination alone, whose ratio does not
depend on how the two direct images differ (docs/pbr-vs-cycles.md: Cycles' Principled diffuse
is Disney's, without glTF's 1 - F weight).
"""
import argparse
import math
import os
import sys

import numpy

numpy.bool = numpy.bool_  # Blender 3.4's glTF importer on Debian's numpy 1.24
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare  # noqa: E402
import pbr_scenes  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cycles_import import import_gltf_for_cycles  # noqa: E402

SIZE = (240, 180)  # at scale 1
NAMES = ["floor", "back wall", "red wall", "green wall", "sphere", "satin sphere"]


def arguments():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", required=True, help="folder for the scene and the renders")
    parser.add_argument("--spp", type=int, default=64)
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


def gi_scene(folder):
    g = pbr_scenes.Gltf()

    def material(name, color, roughness=1.0):
        return g.material({"name": name, "doubleSided": True, "pbrMetallicRoughness": {
            "baseColorFactor": [*color, 1.0], "metallicFactor": 0.0,
            "roughnessFactor": roughness}})

    white, red, green = (material("white", (0.8, 0.8, 0.8)), material("red", (0.8, 0.1, 0.08)),
                         material("green", (0.1, 0.7, 0.12)))
    satin = material("satin", (0.8, 0.8, 0.8), 0.35)
    quads = {k: g.mesh(*pbr_scenes.quad(2.0), m) for k, m in
             (("white", white), ("red", red), ("green", green))}
    g.node({"name": "floor", "mesh": quads["white"], "rotation": turn("x", -90)})
    g.node({"name": "back wall", "mesh": quads["white"], "translation": [0, 2, -2]})
    g.node({"name": "red wall", "mesh": quads["red"], "translation": [-2, 2, 0],
            "rotation": turn("y", 90)})
    g.node({"name": "green wall", "mesh": quads["green"], "translation": [2, 2, 0],
            "rotation": turn("y", -90)})
    sphere = pbr_scenes.uv_sphere()
    g.node({"name": "sphere", "mesh": g.mesh(*sphere, white), "translation": [-0.7, 0.7, -0.3],
            "scale": [0.7, 0.7, 0.7]})
    g.node({"name": "satin sphere", "mesh": g.mesh(*sphere, satin),
            "translation": [0.9, 0.5, 0.6], "scale": [0.5, 0.5, 0.5]})
    g.camera((0.0, 1.6, 7.5), 40.0, SIZE[0] / SIZE[1])
    # The sun from the upper right, in front: it lights the red wall, the green one is in shade.
    g.light({"type": "directional", "intensity": 3.0, "name": "sun"},
            {"name": "sun", "rotation": pbr_scenes.rotation_to((-0.6, -1.0, -0.5))})
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "gi.gltf")
    g.write(path)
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


def render_cycles(path, size, spp, bounces, folder):
    scene = import_gltf_for_cycles(path)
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


def main():
    args = arguments()
    path = gi_scene(os.path.join(args.out, "scene"))
    size = tuple(int(round(s * args.scale)) for s in SIZE)
    ours, ours_ids = render_covariant(path, size, args.spp, args.bounces)
    theirs, cycles_ids = render_cycles(path, size, args.spp, args.bounces, args.out)
    print(f"gi: {size[0]}x{size[1]}, {args.spp} spp, {args.bounces} bounces")
    print_rows(rows(ours, theirs, regions(ours_ids, cycles_ids)))
    if args.figure:  # direct light above, path traced below
        compare.write_figure(args.figure, list(zip(ours, theirs)))


main()
