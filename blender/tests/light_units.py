"""The add-on's light units against Cycles; run by ctest (blender.light_units) as

  blender -b --factory-startup --python-exit-code 1 --addons covariant_blender --python blender/tests/light_units.py -- --out FOLDER

A grey Lambertian plane (a Diffuse BSDF: covariant's diffuse material) seen from above,
lit by one light at a time: a point light of radius 0 and a sun of angle 0, so that Cycles'
direct light (no bounces) is exact at one sample. Where the plane is, covariant's Combined pass
must equal Cycles' within 1% per pixel: the point light's P / (4 pi^2) and the sun's S / pi
make covariant's BRDF without 1/pi light the plane as Cycles' albedo / pi does.

A world colour C alone must light it as Cycles' uniform sky does, albedo x C (on average over
the plane, within 2%: Cycles samples the sky). Then the plane gets a Principled BSDF (specular 0) whose base colour is a checker image file,
lit by the sun straight down and seen from straight above, where Cycles' Principled diffuse is
Lambertian: over the plane, each channel must correlate with Cycles' by at least 0.95 (pixels
near the squares' edges differ, where the two texture filters differ); an image read upside down
anticorrelates, one not read does not correlate.
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare  # noqa: E402  (beside this file: its render and pass reading)

ALBEDO = 0.6
MAX_RELATIVE = 0.01
WORLD, WORLD_MAX_RELATIVE = (0.3, 0.4, 0.5), 0.02
# The checker's pattern must be Cycles': correlated per channel over the plane. (A pbr material's
# dielectric highlight, which Cycles' Principled BSDF at Specular 0 lacks, is smooth and leaves it.)
MIN_TEXTURE_CORRELATION = 0.95
# name, Blender light type, power (W) or strength (W/m^2), location, rotation (radians)
LIGHTS = (
    ("point", "POINT", 300.0, (0.7, -0.4, 2.5), (0.0, 0.0, 0.0)),
    ("sun", "SUN", 2.5, (0.0, 0.0, 5.0), (0.5, 0.3, 0.0)),
)


def plane_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_plane_add(size=8.0)
    plane = bpy.context.active_object
    plane.pass_index = 1
    material = bpy.data.materials.new("grey")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.remove(nodes["Principled BSDF"])
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (ALBEDO, ALBEDO, ALBEDO, 1.0)
    material.node_tree.links.new(diffuse.outputs["BSDF"], nodes["Material Output"].inputs["Surface"])
    plane.data.materials.append(material)
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera)
    camera.location = (0.0, 0.0, 6.0)
    scene.camera = camera
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    layer = scene.view_layers[0]
    layer.use_pass_z = layer.use_pass_normal = layer.use_pass_object_index = True
    compare.cycles_settings(scene)
    scene.cycles.max_bounces = 0
    scene.covariant.samples = 1
    return scene


def add_light(scene, kind, energy, location, rotation):
    data = bpy.data.lights.new("light", kind)
    data.energy = energy
    if kind == "SUN":
        data.angle = 0.0
    else:
        data.shadow_soft_size = 0.0
    light = bpy.data.objects.new("light", data)
    light.location, light.rotation_euler = location, rotation
    scene.collection.objects.link(light)
    return light


def checker_material(folder):
    """A Principled BSDF (no specular) whose Base Color is a PNG file of 4 x 4 squares."""
    size, squares = 32, 4
    image = bpy.data.images.new("checker", size, size)
    pixels = np.zeros((size, size, 4), np.float32)
    rows, columns = np.indices((size, size)) * squares // size
    pixels[..., :3] = np.where(((rows + columns) % 2 == 1)[..., None], 0.85, 0.2)
    pixels[..., 3] = 1.0
    image.pixels.foreach_set(pixels.ravel())
    image.filepath_raw = os.path.join(folder, "checker.png")
    image.file_format = "PNG"
    image.save()
    material = bpy.data.materials.new("checker")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    principled = nodes["Principled BSDF"]
    principled.inputs["Specular"].default_value = 0.0
    texture = nodes.new("ShaderNodeTexImage")
    texture.image = image
    material.node_tree.links.new(texture.outputs["Color"], principled.inputs["Base Color"])
    return material


def check_texture(scene, out):
    os.makedirs(out, exist_ok=True)
    plane = next(o for o in scene.objects if o.type == "MESH")
    plane.data.materials[0] = checker_material(out)
    light = add_light(scene, "SUN", 3.0, (0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    ours, _ = compare.render(scene, "COVARIANT", os.path.join(out, "covariant"))
    cycles, _ = compare.render(scene, "CYCLES", os.path.join(out, "cycles"))
    bpy.data.objects.remove(light)
    plane_pixels = cycles["IndexOB"][..., 0] == 1
    a, b = ours["Image"][..., :3][plane_pixels], cycles["Image"][..., :3][plane_pixels]
    agree = (np.abs(a - b) <= MAX_RELATIVE * b).all(axis=-1)
    correlation = [np.corrcoef(a[:, c], b[:, c])[0, 1] for c in range(3)]
    ok = min(correlation) >= MIN_TEXTURE_CORRELATION
    print(f"{'ok' if ok else 'FAIL'}: base colour image: correlation with Cycles per channel "
          f"{np.round(correlation, 4).tolist()} (at least {MIN_TEXTURE_CORRELATION}); "
          f"{agree.mean():.1%} of the plane's pixels within {MAX_RELATIVE:.0%}")
    return ok


def check_world(scene, out):
    """A uniform world colour C lights the open plane with albedo x C: covariant's ambient light
    against Cycles' sky, averaged over the plane (Cycles samples the sky: 64 samples)."""
    scene.world = bpy.data.worlds.new("sky")
    scene.world.color = WORLD
    scene.cycles.samples = 64
    ours, _ = compare.render(scene, "COVARIANT", os.path.join(out, "covariant"))
    cycles, _ = compare.render(scene, "CYCLES", os.path.join(out, "cycles"))
    scene.world, scene.cycles.samples = None, 1
    plane = cycles["IndexOB"][..., 0] == 1
    ratio = ours["Image"][..., :3][plane].mean(axis=0) / cycles["Image"][..., :3][plane].mean(axis=0)
    ok = bool(np.all(np.abs(ratio - 1.0) <= WORLD_MAX_RELATIVE))
    print(f"{'ok' if ok else 'FAIL'}: world colour: mean covariant/Cycles per channel "
          f"{np.round(ratio, 4).tolist()} (at most {WORLD_MAX_RELATIVE:.0%} off)")
    return ok


def check(name, ours, cycles):
    plane = cycles["IndexOB"][..., 0] == 1
    a, b = ours["Image"][..., :3][plane], cycles["Image"][..., :3][plane]
    relative = np.abs(a - b) / np.maximum(b, 1e-6)
    ok = plane.sum() > plane.size // 2 and relative.max() <= MAX_RELATIVE
    print(f"{'ok' if ok else 'FAIL'}: {name}: {int(plane.sum())} plane pixels, covariant/Cycles "
          f"{(a / b).min():.4f}..{(a / b).max():.4f} (largest difference {relative.max():.2%})")
    return ok


def main():
    out = sys.argv[sys.argv.index("--out") + 1]
    ok = True
    scene = plane_scene()  # once: reading the factory settings again would drop the add-on
    for name, kind, energy, location, rotation in LIGHTS:
        light = add_light(scene, kind, energy, location, rotation)
        ours, _ = compare.render(scene, "COVARIANT", os.path.join(out, name, "covariant"))
        cycles, _ = compare.render(scene, "CYCLES", os.path.join(out, name, "cycles"))
        ok &= check(name, ours, cycles)
        bpy.data.objects.remove(light)
    ok &= check_world(scene, os.path.join(out, "world"))
    ok &= check_texture(scene, os.path.join(out, "texture"))
    return 0 if ok else 1


if __name__ == "__main__":
    compare.exit_with(main)
