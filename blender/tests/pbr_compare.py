"""covariant's physically based materials against Cycles on glTF files; run by ctest
(blender.pbr_matches_cycles) as

  blender -b --factory-startup --python-exit-code 1 --python blender/tests/pbr_compare.py -- \
      --out FOLDER [--spp N] [--scale S] [--figure docs/pbr-vs-cycles.png]

Writes the scenes of pbr_scenes.py (a metallic x roughness grid of spheres; opaque, MASK and BLEND
panels, a mirrored normal-mapped instance, double- and single-sided panels seen from behind;
normal-mapped metal spheres, one mirrored),
renders each with covariant (its Python module, loading the glTF file) and with Cycles through
Blender's own glTF importer, and compares them per region (sphere, panel): the ratio of the mean
radiances and the fraction of pixels within 10%. Both compute direct light only (Cycles'
max_bounces 0), from the file's one punctual light of zero size, with the same camera, size and
samples, a 1 px box pixel filter, no denoiser, in linear radiance (EXR).

Blender 3.4's importer gives Cycles what glTF says except three things. Two it leaves to EEVEE's
material settings, which Cycles ignores: a MASK material's cut-off (EEVEE's alpha clip) and a
single-sided material's culled back (EEVEE's backface culling); the script adds both to the
imported node trees (alpha > alphaCutoff; a Transparent BSDF on back faces seen by camera rays,
as covariant culls them). And Cycles premultiplies an image's colour by its alpha where the
node's Alpha output is unused (an OPAQUE material's texture goes dark where its alpha is 0),
which glTF's texels are not: the script marks the images "Channel Packed". So Cycles renders what
the file means (docs/pbr-vs-cycles.md).

The checks (what must agree where both compute the same model, and what must hold in each):
* metals (metallic 1): GGX with the separable Smith term and F0 = base colour in both (the
  importer's Principled BSDF is single-scattering GGX): each sphere's mean within METAL_TOLERANCE;
* roughness 0.1 within SHARP_TOLERANCE (a highlight smaller than a pixel);
* every other sphere in [DIELECTRIC_LOW, 1]: Cycles' Principled diffuse is Disney's, with
  its retro-reflection, not Lambert's, and its diffuse is not weighted by 1 - F as Appendix B's
  fresnel_mix is: the dielectric rows differ by design, the table names how much;
* panels (opaque, the mirrored pair, the double-sided back, where the single-sided back shows
  the backdrop, the backdrop: dielectrics) in PANEL_RANGE, the blend panel in BLEND_RANGE;
* the MASK panel's cut-outs at the same pixels (its object in both renders, away from edges);
* the single-sided panel seen from behind is not seen in either render;
* the normal-mapped metal spheres (tangents generated from the UVs by both, MikkTSpace's) within
  MAPPED_TOLERANCE;
* each mirrored instance (the panel, the sphere) is the mirror image of its twin in each render
  (the bitangent flips where det A < 0), and measurably not the unmirrored image.
"""
import argparse
import math
import os
import sys

import numpy

numpy.bool = numpy.bool_  # Blender 3.4's glTF importer on Debian's numpy 1.24
import bpy  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare  # noqa: E402  (beside this file: pass outputs and reading)
import pbr_scenes  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cycles_import import import_gltf_for_cycles  # noqa: E402

METAL_TOLERANCE = 0.02
# Roughness 0.1 under a sun of zero angle: a highlight smaller than a pixel, which 16 samples
# estimate with a large variance in either renderer.
SHARP_ROUGHNESS, SHARP_TOLERANCE = 0.1, 0.25
# Cycles' dielectric is brighter by design (Disney diffuse, no 1 - F weight): covariant/Cycles
# lies in [DIELECTRIC_LOW, 1].
DIELECTRIC_LOW = 0.85
# The panels are dielectrics too (roughness 0.6 and 1): covariant/Cycles in these ranges, the
# blend panel's wider for its stochastic transparency.
PANEL_RANGE = (0.92, 1.01)
BLEND_RANGE = (0.90, 1.03)
PIXEL_TOLERANCE = 0.10  # a pixel "agrees" within 10% (or 0.01 absolute in the dark)
MIN_CUTOUT_AGREEMENT = 0.99
MIN_MIRROR_AGREEMENT = 0.90
MAPPED_TOLERANCE, MIN_MAPPED_AGREEMENT = 0.02, 0.90  # the normal-mapped metal spheres
EDGE_PX = 1.5  # panel regions stay this far inside the panel's projected square


def arguments():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", required=True, help="folder for the scenes and the renders")
    parser.add_argument("--spp", type=int, default=16)
    parser.add_argument("--scale", type=float, default=1.0, help="of the images' sizes")
    parser.add_argument("--figure", help="write the side-by-side figure (PNG) here")
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return parser.parse_args(argv)


def save_png(path, pixels):
    """An (h, w, 4) array of values in [0, 1], row 0 at the top, as an 8-bit PNG of those values."""
    height, width = pixels.shape[:2]
    image = bpy.data.images.new(os.path.basename(path), width, height, alpha=True)
    image.pixels.foreach_set(np.ascontiguousarray(pixels[::-1], np.float32).ravel())
    image.filepath_raw = path
    image.file_format = "PNG"
    image.save()
    bpy.data.images.remove(image)


def render_covariant(path, size, spp):
    import covariant
    scene = covariant.load(path)
    out = covariant.render(scene, spp=spp, resolution=size, aovs=("instance",),
                           integrator="direct")  # Cycles renders direct light alone here
    names = [i.get("name", "") for i in covariant.info(scene, instances=True)["instance_list"]]
    ids = np.zeros(out["instance"].shape[:2], np.int32)
    for k, name in enumerate(names):
        region = name.split(" > ")[-1]
        if any(region in names for names in pbr_scenes.REGIONS.values()):
            ids[out["instance"][..., 0] == k] = region_id(region)
    return out["color"], ids


def region_id(name):
    """1 + the region's index in its scene's list; 0 is the background."""
    for names in pbr_scenes.REGIONS.values():
        if name in names:
            return names.index(name) + 1
    return 0


def gltf_meaning_for_cycles(material):
    """What Blender 3.4's importer leaves to EEVEE: MASK's cut-off and a single side. Single-sided
    surfaces are culled for camera rays only, as covariant does (glTF leaves shadows open): a
    single-sided surface still casts its shadow."""
    if not material.use_nodes:
        return
    tree = material.node_tree
    principled = next((n for n in tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    output = next((n for n in tree.nodes if n.type == "OUTPUT_MATERIAL"), None)
    if principled is None or output is None:
        return
    alpha = principled.inputs["Alpha"]
    if material.blend_method == "CLIP" and alpha.is_linked:
        step = tree.nodes.new("ShaderNodeMath")
        step.operation = "GREATER_THAN"
        step.inputs[1].default_value = material.alpha_threshold
        tree.links.new(alpha.links[0].from_socket, step.inputs[0])
        tree.links.new(step.outputs[0], alpha)
    if material.use_backface_culling:  # seen from behind by a camera ray: transparent
        mix = tree.nodes.new("ShaderNodeMixShader")
        geometry = tree.nodes.new("ShaderNodeNewGeometry")
        path = tree.nodes.new("ShaderNodeLightPath")
        both = tree.nodes.new("ShaderNodeMath")
        both.operation = "MULTIPLY"
        transparent = tree.nodes.new("ShaderNodeBsdfTransparent")
        tree.links.new(geometry.outputs["Backfacing"], both.inputs[0])
        tree.links.new(path.outputs["Is Camera Ray"], both.inputs[1])
        tree.links.new(both.outputs[0], mix.inputs["Fac"])
        tree.links.new(principled.outputs["BSDF"], mix.inputs[1])
        tree.links.new(transparent.outputs["BSDF"], mix.inputs[2])
        tree.links.new(mix.outputs["Shader"], output.inputs["Surface"])


def render_cycles(path, size, spp, folder):
    scene = import_gltf_for_cycles(path)
    for material in bpy.data.materials:
        gltf_meaning_for_cycles(material)
    for image in bpy.data.images:  # glTF's colour is not premultiplied by its alpha
        image.alpha_mode = "CHANNEL_PACKED"
    for obj in scene.objects:
        obj.pass_index = region_id(obj.name)
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    layer = scene.view_layers[0]
    layer.use_pass_z = layer.use_pass_normal = layer.use_pass_object_index = True
    layer.pass_alpha_threshold = 0.5  # the object index of surfaces at least half opaque
    compare.cycles_settings(scene)
    cycles = scene.cycles
    cycles.samples = spp
    cycles.max_bounces = 0  # direct light only, as covariant
    cycles.pixel_filter_type = "BOX"  # a 1 px box, covariant's pixel
    cycles.seed = 0
    passes, seconds = compare.render(scene, "CYCLES", folder)
    return passes["Image"][..., :3], passes["IndexOB"][..., 0].round().astype(np.int32), seconds


def panel_masks(size):
    """Each panel's projected square (the camera at z = 9 looking down -z, yfov 40 degrees),
    EDGE_PX inside its edges, as boolean images; the backdrop where no panel is near."""
    width, height = size
    focal = 0.5 * height / math.tan(math.radians(20.0))
    x = (np.arange(width) + 0.5 - 0.5 * width) / focal * 9.0
    y = (0.5 * height - np.arange(height) - 0.5) / focal * 9.0
    X, Y = np.meshgrid(x, y)
    edge = EDGE_PX / focal * 9.0
    centres = {"opaque": (-2, 1), "mask": (0, 1), "blend": (2, 1), "mirrored": (-1, -1),
               "unmirrored": (1, -1), "double-sided back": (-3, -1), "single-sided back": (3, -1)}
    masks = {k: (abs(X - cx) < 0.8 - edge) & (abs(Y - cy) < 0.8 - edge)
             for k, (cx, cy) in centres.items()}
    near = np.zeros_like(X, bool)
    for cx, cy in centres.values():
        near |= (abs(X - cx) < 0.8 + 4 * edge) & (abs(Y - cy) < 0.8 + 4 * edge)
    masks["backdrop"] = ~near & (abs(X) < 5.5) & (abs(Y) < 3.0)
    return masks


def agreement(a, b):
    """Per pixel: within PIXEL_TOLERANCE of b (relative), or 0.01 absolute, in every channel."""
    return (np.abs(a - b) <= np.maximum(PIXEL_TOLERANCE * np.abs(b), 0.01)).all(axis=-1)


def region_rows(ours, theirs, masks):
    rows = []
    for name, mask in masks.items():
        if mask.sum() == 0:
            continue
        a, b = ours[mask], theirs[mask]
        ratio = a.mean(0).sum() / max(b.mean(0).sum(), 1e-9)
        rows.append((name, int(mask.sum()), ratio, agreement(a, b).mean()))
    return rows


def object_masks(ours_ids, cycles_ids, names):
    """Each object's pixels in both renders, away from its silhouette."""
    keep = compare.interior(ours_ids[..., None], cycles_ids[..., None])
    return {name: keep & (ours_ids == k + 1) for k, name in enumerate(names)}


def print_rows(title, rows):
    print(f"{title}: region, pixels, mean radiance covariant/Cycles, pixels within "
          f"{PIXEL_TOLERANCE:.0%}")
    for name, count, ratio, within in rows:
        print(f"  {name:<22} {count:6d}  {ratio:7.4f}  {within:6.1%}")


def check(ok, text):
    print(("ok" if ok else "FAIL") + ": " + text)
    return ok


def sphere_class(name):
    """'sharp' (roughness 0.1), 'metal' (metallic 1) or 'dielectric' (anything less)."""
    metallic, roughness = (float(w[1:]) for w in name.split()[1:])
    if roughness <= SHARP_ROUGHNESS:
        return "sharp"
    return "metal" if metallic == 1.0 else "dielectric"


def check_spheres(rows):
    ok = len(rows) == len(pbr_scenes.SPHERE_NAMES)
    ranges = {}
    for name, _count, ratio, _within in rows:
        kind = sphere_class(name)
        ranges.setdefault(kind, []).append(ratio)
        if kind == "metal":
            good = abs(ratio - 1.0) <= METAL_TOLERANCE
        elif kind == "sharp":
            good = abs(ratio - 1.0) <= SHARP_TOLERANCE
        else:
            good = DIELECTRIC_LOW <= ratio <= 1.0
        if not good:
            ok = check(False, f"{name} ({kind}): mean ratio {ratio:.4f}")
    span = {k: f"{min(v):.4f}..{max(v):.4f}" for k, v in ranges.items()}
    return check(ok, f"{len(rows)} spheres: metals {span.get('metal')} (within "
                     f"{METAL_TOLERANCE:.0%}), dielectrics {span.get('dielectric')} (in "
                     f"[{DIELECTRIC_LOW}, 1]), roughness {SHARP_ROUGHNESS} {span.get('sharp')} "
                     f"(within {SHARP_TOLERANCE:.0%})") and ok


def check_panels(rows, ours, theirs, ours_ids, cycles_ids, masks):
    ok = True
    for name, _count, ratio, _within in rows:
        low, high = BLEND_RANGE if name == "blend" else PANEL_RANGE
        ok &= check(low <= ratio <= high, f"{name}: mean ratio {ratio:.4f} (in [{low}, {high}])")
    mask_id = region_id("mask")
    square = masks["mask"]
    solid_a, solid_b = ours_ids == mask_id, cycles_ids == mask_id
    away = compare.interior(np.where(solid_a, 1, 2)[..., None], np.where(solid_b, 1, 2)[..., None])
    same = (solid_a == solid_b)[square].mean()
    ok &= check(same >= MIN_CUTOUT_AGREEMENT and solid_a[square].mean() < 0.9,
                f"mask: the cut-outs at the same pixels on {same:.2%} of the panel "
                f"(covariant's panel covers {solid_a[square].mean():.1%} of it; "
                f"{(away & square).sum()} pixels away from the cut-outs' edges)")
    single = region_id("single-sided back")
    seen = [(ids == single).sum() for ids in (ours_ids, cycles_ids)]
    ok &= check(seen == [0, 0], f"single-sided back: seen on {seen} pixels (covariant, Cycles)")
    for label, image in (("covariant", ours), ("Cycles", theirs)):
        ok &= check_mirror(label, image, masks["mirrored"], masks["unmirrored"])
    return ok


def check_mirror(label, image, left, right):
    """The mirrored instance (left) against its twin (right) flipped left to right about the
    image's centre, and against the twin as it is, shifted onto it: on the pixels where all three
    are the objects'."""
    columns = np.nonzero(left.any(0))[0], np.nonzero(right.any(0))[0]
    shift = int(round(columns[1].mean() - columns[0].mean()))
    shifted = np.roll(image, -shift, axis=1)  # shifted[y, x] = image[y, x + shift]
    keep = left & right[:, ::-1] & np.roll(right, -shift, axis=1)
    a = image[keep]
    mirror = agreement(a, image[:, ::-1][keep]).mean()
    plain = agreement(a, shifted[keep]).mean()
    return check(mirror >= MIN_MIRROR_AGREEMENT and mirror > plain + 0.2,
                 f"{label}: the mirrored instance is its twin's mirror image on {mirror:.1%} of "
                 f"{int(keep.sum())} pixels (at least {MIN_MIRROR_AGREEMENT:.0%}; its twin as is: "
                 f"{plain:.1%})")


def check_mapped(rows, ours, theirs, masks):
    """Normal-mapped metal: the same tangent frames (MikkTSpace's) give the same picture."""
    ok = True
    for name, _count, ratio, within in rows:
        ok &= check(abs(ratio - 1.0) <= MAPPED_TOLERANCE and within >= MIN_MAPPED_AGREEMENT,
                    f"{name}: mean ratio {ratio:.4f} (within {MAPPED_TOLERANCE:.0%}), "
                    f"{within:.1%} of its pixels within {PIXEL_TOLERANCE:.0%} (at least "
                    f"{MIN_MAPPED_AGREEMENT:.0%})")
    for label, image in (("covariant", ours), ("Cycles", theirs)):
        ok &= check_mirror(label, image, masks["mapped mirrored"], masks["mapped"])
    return ok


def srgb(linear):
    c = np.clip(linear, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def ratio_picture(ours, theirs):
    """Red where covariant is brighter, blue where Cycles is, saturated at 20%."""
    a, b = ours.sum(-1), theirs.sum(-1)
    r = np.where(np.maximum(a, b) > 0.02, a / np.maximum(b, 1e-6) - 1.0, 0.0)
    out = np.zeros(ours.shape)
    out[..., 0], out[..., 2] = np.clip(5 * r, 0, 1), np.clip(-5 * r, 0, 1)
    return out


def write_figure(path, pairs):
    """One row per scene: covariant, Cycles, their ratio; 4 px of white between pictures."""
    rows = []
    for ours, theirs in pairs:
        gap = np.ones((ours.shape[0], 4, 3))
        rows.append(np.concatenate([srgb(ours), gap, srgb(theirs), gap,
                                    ratio_picture(ours, theirs)], 1))
    width = max(r.shape[1] for r in rows)
    padded = []
    for r in rows:
        padded += [np.pad(r, ((0, 4), (0, width - r.shape[1]), (0, 0)), constant_values=1.0)]
    picture = np.concatenate(padded, 0)[:-4]
    save_png(path, np.concatenate([picture, np.ones(picture.shape[:2] + (1,))], -1))
    print(f"wrote {path}")


def main():
    args = arguments()
    paths = pbr_scenes.write_all(os.path.join(args.out, "scenes"), save_png)
    ok, pairs = True, []
    for name in ("spheres", "panels", "mapped"):
        size = tuple(int(round(s * args.scale)) for s in pbr_scenes.SIZES[name])
        ours, ours_ids = render_covariant(paths[name], size, args.spp)
        theirs, cycles_ids, seconds = render_cycles(paths[name], size, args.spp,
                                                    os.path.join(args.out, name))
        print(f"{name}: {size[0]}x{size[1]}, {args.spp} spp; Cycles {seconds:.1f} s")
        if name == "spheres":
            rows = region_rows(ours, theirs, object_masks(ours_ids, cycles_ids,
                                                          pbr_scenes.SPHERE_NAMES))
            print_rows(name, rows)
            ok &= check_spheres(rows)
        elif name == "mapped":
            masks = object_masks(ours_ids, cycles_ids, pbr_scenes.MAPPED_NAMES)
            rows = region_rows(ours, theirs, masks)
            print_rows(name, rows)
            ok &= check_mapped(rows, ours, theirs, masks)
        else:
            masks = panel_masks(size)
            rows = region_rows(ours, theirs, masks)
            print_rows(name, rows)
            ok &= check_panels(rows, ours, theirs, ours_ids, cycles_ids, masks)
        pairs.append((ours, theirs))
    if args.figure:
        write_figure(args.figure, pairs)
    if not ok:
        sys.exit(1)


main()
