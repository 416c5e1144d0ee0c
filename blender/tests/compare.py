"""Renders blender/tests/test_scene.py through the covariant add-on and through Cycles in the
same Blender and compares their passes; run by ctest (blender.normals_match_cycles) as

  blender -b --factory-startup --python-exit-code 1 --addons covariant_blender --python blender/tests/compare.py -- \
      --out FOLDER [--validate-report HTML] [--screenshot PNG] [--spp N] [--resolution W H PERCENT]

It checks, on the pixels away from silhouettes (those whose 3x3 neighbourhood has one object
index in both renders and no background):
  - the Normal passes agree within 1e-3 rad on at least 99.9% of them (Cycles' at 1 sample),
  - the IndexOB passes are equal on at least 99.9% of them, and every object's index is there,
  - the Depth passes agree within 1e-4 relative on at least 99.9% of them,
  - covariant's Combined pass is not black where there are objects.
It prints both render times. --validate-report runs the add-on's validate operator, which must
write that page with a verdict. --screenshot writes the picture of docs/blender.md: covariant's and
Cycles' Combined pass above their Normal passes. Exit 0 when every check holds, 1 otherwise.
"""
import argparse
import os
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_scene  # noqa: E402  (beside this file)

PASSES = {"Image": 4, "Depth": 1, "Normal": 3, "IndexOB": 1}
MAX_ANGLE_RAD = 1e-3
MAX_DEPTH_RELATIVE = 1e-4
MIN_AGREEING = 0.999


def arguments():
    parser = argparse.ArgumentParser(prog="compare.py")
    parser.add_argument("--out", required=True, help="folder for the renders")
    parser.add_argument("--screenshot", help="PNG to write: both renders' Combined and Normal")
    parser.add_argument("--validate-report",
                        help="also run render.covariant_validate and check it wrote this page")
    parser.add_argument("--spp", type=int, default=1, help="samples per pixel of both renders")
    parser.add_argument("--resolution", type=int, nargs=3, default=(320, 240, 50),
                        metavar=("W", "H", "PERCENT"))
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return parser.parse_args(argv)


def file_outputs(scene, folder):
    """Compositor: every pass of the render layer to its own float EXR in folder."""
    scene.use_nodes = True
    scene.render.use_compositing = True
    tree = scene.node_tree
    tree.nodes.clear()
    layer = tree.nodes.new("CompositorNodeRLayers")
    output = tree.nodes.new("CompositorNodeOutputFile")
    output.base_path = folder + os.sep
    output.format.file_format = "OPEN_EXR"
    output.format.color_depth = "32"
    output.file_slots.clear()
    for name in PASSES:
        output.file_slots.new(name + "_")
        tree.links.new(layer.outputs[name], output.inputs[name + "_"])


def read_passes(folder, frame):
    """Each pass as a top-down (H, W, channels) float array."""
    out = {}
    for name, channels in PASSES.items():
        image = bpy.data.images.load(os.path.join(folder, f"{name}_{frame:04d}.exr"))
        image.colorspace_settings.name = "Non-Color"
        width, height = image.size
        pixels = np.empty(width * height * 4, np.float32)
        image.pixels.foreach_get(pixels)
        out[name] = pixels.reshape(height, width, 4)[::-1, :, :channels]
        bpy.data.images.remove(image)
    return out


def render(scene, engine, folder):
    scene.render.engine = engine
    os.makedirs(folder, exist_ok=True)
    file_outputs(scene, folder)
    start = time.perf_counter()
    bpy.ops.render.render()
    seconds = time.perf_counter() - start
    return read_passes(folder, scene.frame_current), seconds


def cycles_settings(scene):
    """Cycles on the CPU, one sample at the pixel centre (a 0.01 px wide Gaussian pixel filter:
    Cycles makes a box filter 1 px wide whatever its width says), no denoising.

    The Normal pass is the mean of the samples' normals: even within 0.01 px, 4 samples move a
    smooth normal by more than 1e-3 rad on 0.08% of the pixels (16 samples on 0.12%), so the
    reference is one sample; with --spp N > 1 Cycles also renders N samples, for the picture
    and the time."""
    cycles = scene.cycles
    cycles.device = "CPU"
    cycles.samples = 1
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.pixel_filter_type = "GAUSSIAN"
    cycles.filter_width = 0.01


def interior(index_a, index_b):
    """Pixels whose 3x3 neighbourhood holds one object index in both renders, not background."""
    a, b = index_a[..., 0], index_b[..., 0]
    padded_a, padded_b = np.pad(a, 1, constant_values=0), np.pad(b, 1, constant_values=0)
    keep = (a > 0) & (a == b)
    height, width = a.shape
    for dy in range(3):
        for dx in range(3):
            keep &= padded_a[dy:dy + height, dx:dx + width] == a
            keep &= padded_b[dy:dy + height, dx:dx + width] == a
    return keep


def angles(n_a, n_b):
    cross = np.linalg.norm(np.cross(n_a, n_b), axis=-1)
    return np.arctan2(cross, np.sum(n_a * n_b, axis=-1))


def check(label, agreeing, count):
    share = agreeing / max(count, 1)
    ok = count > 0 and share >= MIN_AGREEING
    print(f"{'ok' if ok else 'FAIL'}: {label}: {agreeing} of {count} pixels ({100 * share:.3f}%)")
    return ok


def compare(ours, cycles, object_indices):
    mask = interior(ours["IndexOB"], cycles["IndexOB"])
    count = int(mask.sum())
    total = mask.size
    print(f"{count} of {total} pixels away from silhouettes")
    ok = count >= total // 4
    if not ok:
        print("FAIL: fewer than a quarter of the pixels are away from silhouettes")
    theta = angles(ours["Normal"], cycles["Normal"])[mask]
    largest = theta.max() if count else float("nan")
    ok &= check(f"Normal within {MAX_ANGLE_RAD} rad (largest {largest:.2e} rad)",
                int((theta <= MAX_ANGLE_RAD).sum()), count)
    both = (ours["IndexOB"][..., 0] > 0) | (cycles["IndexOB"][..., 0] > 0)
    ok &= check("IndexOB equal where either has an object",
                int((ours["IndexOB"] == cycles["IndexOB"])[..., 0][both].sum()), int(both.sum()))
    seen = set(np.unique(cycles["IndexOB"][..., 0][mask]).astype(int))
    if not set(object_indices) <= seen:
        print(f"FAIL: object indices {sorted(set(object_indices) - seen)} are not in the image")
        ok = False
    depth_a, depth_b = ours["Depth"][..., 0][mask], cycles["Depth"][..., 0][mask]
    ok &= check(f"Depth within {MAX_DEPTH_RELATIVE} relative",
                int((np.abs(depth_a - depth_b) <= MAX_DEPTH_RELATIVE * depth_b).sum()), count)
    lit = ours["Image"][..., :3][mask].max(axis=-1) > 0.0
    ok &= check("Combined not black on objects", int(lit.sum()), count)
    return ok


def srgb(linear):
    linear = np.clip(linear, 0.0, 1.0)
    return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)


def screenshot(path, ours, cycles):
    """covariant | Cycles, Combined above Normal (0.5 + 0.5 n), as an 8-bit PNG."""
    def picture(passes):
        colour = srgb(passes["Image"][..., :3])
        normal = np.where(passes["IndexOB"] > 0, 0.5 + 0.5 * passes["Normal"], 0.0)
        return np.concatenate([colour, normal], axis=0)
    rgb = np.concatenate([picture(ours), picture(cycles)], axis=1)
    height, width = rgb.shape[:2]
    rgba = np.concatenate([rgb, np.ones((height, width, 1))], axis=2)[::-1]
    image = bpy.data.images.new("screenshot", width, height)
    image.pixels.foreach_set(rgba.astype(np.float32).ravel())
    image.filepath_raw = path
    image.file_format = "PNG"
    image.save()


def save_png(path, pixels):
    """An (h, w, 4) array of values in [0, 1], row 0 at the top, as an 8-bit PNG of those values."""
    height, width = pixels.shape[:2]
    image = bpy.data.images.new(os.path.basename(path), width, height, alpha=True)
    image.pixels.foreach_set(np.ascontiguousarray(pixels[::-1], np.float32).ravel())
    image.filepath_raw = path
    image.file_format = "PNG"
    image.save()
    bpy.data.images.remove(image)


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


def validate_report(path):
    """The operator writes the page, and says where (and the verdict) in its report."""
    if os.path.exists(path):
        os.remove(path)
    bpy.ops.render.covariant_validate(filepath=path, width=80, height=60)
    ok = os.path.isfile(path) and os.path.getsize(path) > 0
    print(f"{'ok' if ok else 'FAIL'}: render.covariant_validate wrote {path}")
    return ok


def main():
    args = arguments()
    width, height, percentage = args.resolution
    scene = test_scene.build((width, height), percentage)
    scene.covariant.samples = args.spp
    cycles_settings(scene)
    ours, ours_seconds = render(scene, "COVARIANT", os.path.join(args.out, "covariant"))
    reference, cycles_seconds = render(scene, "CYCLES", os.path.join(args.out, "cycles"))
    cycles = reference
    if args.spp > 1:
        scene.cycles.samples = args.spp
        cycles, cycles_seconds = render(scene, "CYCLES", os.path.join(args.out, "cycles-spp"))
    size = ours["Image"].shape
    print(f"{size[1]}x{size[0]}, {args.spp} spp: covariant add-on {ours_seconds:.2f} s, "
          f"Cycles {cycles_seconds:.2f} s (render operator wall time, conversion included)")
    if args.screenshot:
        screenshot(args.screenshot, ours, cycles)
    ok = compare(ours, reference, test_scene.PASS_INDICES)
    if args.validate_report:
        ok &= validate_report(args.validate_report)
    return 0 if ok else 1


def exit_with(main_function):
    """Ends Blender with main's exit code; any exception fails (Blender's own exit code after a
    --python script that raised would be 0)."""
    try:
        code = main_function()
    except Exception as error:
        import traceback
        traceback.print_exc()
        print(f"FAIL: {error}")
        code = 1
    sys.stdout.flush()
    os._exit(code)


if __name__ == "__main__":
    exit_with(main)
