"""What the add-on makes of a Blender scene, checked without rendering; run by ctest
(blender.conversion) as

  blender -b --factory-startup --python-exit-code 1 --addons covariant_blender --python blender/tests/conversion.py

- the camera's fov_y agrees with Blender's own view frame (camera.view_frame) for every sensor
  fit, landscape and portrait, at a resolution percentage;
- a mesh with two material slots becomes two covariant meshes with their own materials, and its
  instances keep their matrices;
- an instance with a zero scale is left out with a warning (Cycles itself cannot render one
  here: Debian's Embree asserts on the rays it makes for it, so the render test has none);
- Blender's light units become covariant's (the render test blender.light_units checks them
  against Cycles for the point light and the sun; here the spot's cone and the area light).
"""
import math
import os
import sys
import tempfile

import bpy
from mathutils import Matrix, Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare  # noqa: E402  (beside this file)
import covariant  # noqa: E402
from covariant_blender import convert, lights  # noqa: E402

FAILURES = []


def expect(condition, what):
    print(f"{'ok' if condition else 'FAIL'}: {what}")
    if not condition:
        FAILURES.append(what)


def converted():
    with tempfile.TemporaryDirectory() as folder:
        return convert.build(bpy.context.evaluated_depsgraph_get(), covariant, folder)


def blender_tan_half_fov_y(scene, camera):
    """From Blender's own frame of the camera (its sensor fit and the image's aspect)."""
    frame = camera.data.view_frame(scene=scene)
    return max(abs(corner.y) for corner in frame) / abs(frame[0].z)


def check_camera(scene, camera):
    for fit in ("AUTO", "HORIZONTAL", "VERTICAL"):
        for size in ((400, 300), (300, 400)):
            camera.data.sensor_fit = fit
            scene.render.resolution_x, scene.render.resolution_y = size
            dict_ = converted().scene.camera
            ours = math.tan(math.radians(dict_["fov_y_deg"]) / 2.0)
            theirs = blender_tan_half_fov_y(scene, camera)
            expect(abs(ours - theirs) <= 1e-6 * theirs and dict_["resolution"] == [size[0] // 4, size[1] // 4],
                   f"camera {fit} {size}: tan(fov_y/2) {ours:.6f}, Blender's {theirs:.6f}, {dict_['resolution']}")


def two_slot_mesh(scene):
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.active_object
    for name in ("first", "second"):
        cube.data.materials.append(bpy.data.materials.new(name))
    for polygon in cube.data.polygons:
        polygon.material_index = polygon.index % 2
    other = cube.copy()  # shares the mesh: one group of two instances
    scene.collection.objects.link(other)
    other.matrix_world = Matrix(((1, 0.5, 0, 3), (0, -1, 0, 0), (0, 0, 2, 0), (0, 0, 0, 1)))
    flat = cube.copy()
    scene.collection.objects.link(flat)
    flat.scale = (1.0, 0.0, 1.0)
    return cube


def check_meshes(scene):
    two_slot_mesh(scene)
    result = converted()
    expect(result.scene.mesh_count == 2 and result.scene.instance_count == 4,
           f"two slots, two instances kept: {result.scene.mesh_count} meshes, {result.scene.instance_count} instances")
    expect({"first", "second"} <= set(result.scene.materials), f"slot materials {result.scene.materials}")
    expect(any("zero scale" in w for w in result.warnings), f"zero scale reported: {result.warnings}")


def check_lights():
    spot = bpy.data.lights.new("spot", "SPOT")
    spot.energy, spot.spot_size, spot.spot_blend = 100.0, math.radians(60), 0.25
    inner, outer = lights.spot_cones_deg(spot)
    # Cycles' smoothstep starts at cos(size/2) and ends blend of the way up to cos 0.
    expected = math.degrees(math.acos(math.cos(math.radians(30)) + (1 - math.cos(math.radians(30))) * 0.25))
    # Blender keeps the angle in float32.
    expect(abs(outer - 30.0) < 1e-5 and abs(inner - expected) < 1e-5, f"spot cones {inner:.4f}, {outer:.4f}")
    area = bpy.data.lights.new("area", "AREA")
    area.energy = 100.0
    facing_down = Matrix.Translation(Vector((1, 2, 3)))  # an area light shines down its -z
    spot_dict = lights.area(area, facing_down)
    expect(spot_dict["position"] == [1.0, 2.0, 3.0] and spot_dict["direction"] == [0.0, 0.0, -1.0]
           and spot_dict["outer_cone_deg"] == 90.0
           and abs(spot_dict["intensity"] - 100 / (4 * math.pi)) < 1e-9,
           f"area light as a half-space spot light: {spot_dict}")
    point = lights.convert(area, facing_down, {"directional", "point", "ambient"}, print)
    expect(point["type"] == "point" and point["intensity"] == spot_dict["intensity"],
           f"without spot lights, a point light: {point}")


def main():
    scene = bpy.context.scene
    for obj in list(scene.objects):
        bpy.data.objects.remove(obj)
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    scene.render.resolution_percentage = 25
    check_camera(scene, camera)
    check_meshes(scene)
    check_lights()
    return 1 if FAILURES else 0


if __name__ == "__main__":
    compare.exit_with(main)
