"""How covariant hands a glTF file to Cycles, for its comparisons and its bench: Blender's own
glTF importer with lights in glTF's physical units and of no size. Imported by
blender/tests/pbr_compare.py and embedded into `covariant bench --sections cycles` at build time.
"""
import numpy

numpy.bool = numpy.bool_  # Blender 3.4's glTF importer on Debian's numpy 1.24
import bpy  # noqa: E402


def import_gltf_for_cycles(path):
    """Empties Blender (no world: no light but the file's), imports `path` and returns the scene,
    its camera the file's."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    # "COMPAT": lux and candela become W/m^2 and W/sr, so that Cycles' albedo / pi BRDF gives
    # glTF's radiance (the default "SPEC" divides by 683 lm/W).
    bpy.ops.import_scene.gltf(filepath=path, convert_lighting_mode="COMPAT")
    scene = bpy.context.scene
    scene.camera = next(o for o in scene.objects if o.type == "CAMERA")
    for light in bpy.data.lights:  # glTF's punctual lights have no size
        light.shadow_soft_size = 0.0
        if light.type == "SUN":
            light.angle = 0.0
    return scene


# glTF's +y up is Blender's +z: the importer maps (x, y, z) to (x, -z, y), points and matrices.
_FROM_GLTF = numpy.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _rotations(quaternions_xyzw):
    """The rotation matrices of unit quaternions (n, 4), glTF's x, y, z, w order."""
    x, y, z, w = quaternions_xyzw.T
    return numpy.stack([
        numpy.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        numpy.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        numpy.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def _euler_xyz(m):
    """Blender's XYZ Euler angles (Rz Ry Rx) of rotation matrices (n, 3, 3)."""
    return numpy.stack([numpy.arctan2(m[:, 2, 1], m[:, 2, 2]),
                        numpy.arcsin(numpy.clip(-m[:, 2, 0], -1.0, 1.0)),
                        numpy.arctan2(m[:, 1, 0], m[:, 0, 0])], -1)


def _node(tree, kind, **inputs):
    node = tree.nodes.new(kind)
    for name, value in inputs.items():
        if isinstance(value, bpy.types.NodeSocket):
            tree.links.new(value, node.inputs[name])
        else:
            node.inputs[name].default_value = value
    return node


def _attribute(tree, name):
    node = tree.nodes.new("GeometryNodeInputNamedAttribute")
    node.data_type = "FLOAT_VECTOR"
    node.inputs["Name"].default_value = name
    return node.outputs["Attribute"]


def _instancing_tree(mesh_object):
    """Geometry nodes that put `mesh_object`'s mesh on every point as T R S Q^T: instanced with
    the rotation Q^T, then scaled by S and turned by R in global space about the point."""
    tree = bpy.data.node_groups.new("covariant instances", "GeometryNodeTree")
    tree.inputs.new("NodeSocketGeometry", "Geometry")
    tree.outputs.new("NodeSocketGeometry", "Geometry")
    points = tree.nodes.new("NodeGroupInput").outputs[0]
    mesh = tree.nodes.new("GeometryNodeObjectInfo")
    mesh.transform_space = "ORIGINAL"
    mesh.inputs["Object"].default_value = mesh_object
    position = tree.nodes.new("GeometryNodeInputPosition").outputs[0]
    placed = _node(tree, "GeometryNodeInstanceOnPoints", Points=points,
                   Instance=mesh.outputs["Geometry"], Rotation=_attribute(tree, "q"))
    scaled = _node(tree, "GeometryNodeScaleInstances", Instances=placed.outputs[0],
                   Scale=_attribute(tree, "s"), Center=position)
    scaled.inputs["Local Space"].default_value = False
    turned = _node(tree, "GeometryNodeRotateInstances", Instances=scaled.outputs[0],
                   Rotation=_attribute(tree, "r"))
    tree.links.new(position, turned.inputs["Pivot Point"])
    turned.inputs["Local Space"].default_value = False
    tree.links.new(turned.outputs[0], tree.nodes.new("NodeGroupOutput").inputs[0])
    return tree


def add_factored_instances(path, mesh_object):
    """Instances of `mesh_object`'s mesh, one per record of the file `path` (little-endian
    float64: translation x y z, R as a quaternion x y z w, scales x y z, Q as x y z w; glTF's
    axes), each with the linear part R S Q^T, as one object of geometry nodes: Blender makes no
    object per instance, which its importer does per glTF node. Raises if an instance Blender
    made is not the record's matrix."""
    records = numpy.fromfile(path, dtype="<f8").reshape(-1, 14)
    t, r, s, q = records[:, 0:3], records[:, 3:7], records[:, 7:10], records[:, 10:14]
    to_blender = lambda m: _FROM_GLTF @ m @ _FROM_GLTF.T  # noqa: E731
    points = bpy.data.meshes.new("covariant instance points")
    points.vertices.add(len(records))
    points.vertices.foreach_set("co", (t @ _FROM_GLTF.T).astype(numpy.float32).ravel())
    for name, rotation in (("r", _rotations(r)), ("q", _rotations(q).transpose(0, 2, 1))):
        euler = _euler_xyz(to_blender(rotation)).astype(numpy.float32)
        points.attributes.new(name, "FLOAT_VECTOR", "POINT").data.foreach_set("vector", euler.ravel())
    scales = s[:, [0, 2, 1]].astype(numpy.float32)  # diag(s) in Blender's axes
    points.attributes.new("s", "FLOAT_VECTOR", "POINT").data.foreach_set("vector", scales.ravel())
    holder = bpy.data.objects.new("covariant instances", points)
    bpy.context.scene.collection.objects.link(holder)
    holder.modifiers.new("instances", "NODES").node_group = _instancing_tree(mesh_object)
    _check_instances(holder, t, _rotations(r) * s[:, None, :] @ _rotations(q).transpose(0, 2, 1),
                     to_blender)


def _check_instances(holder, t, linear, to_blender):
    """Blender's instances of `holder` against the records' matrices: their count, and the first,
    middle and last one (the check walks them all: a few seconds per million)."""
    wanted, got, count = {0, len(t) // 2, len(t) - 1}, {}, 0
    for instance in bpy.context.evaluated_depsgraph_get().object_instances:
        if instance.is_instance and instance.parent and instance.parent.original == holder:
            if count in wanted:
                got[count] = numpy.array(instance.matrix_world)
            count += 1
    if count != len(t):
        raise RuntimeError(f"geometry nodes made {count} instances of {len(t)}")
    for k, matrix in got.items():
        want = numpy.eye(4)
        want[:3, :3], want[:3, 3] = to_blender(linear[k]), _FROM_GLTF @ t[k]
        if not numpy.allclose(matrix, want, atol=1e-4 * (1 + abs(want).max())):
            raise RuntimeError(f"instance {k}: geometry nodes made {matrix}, not {want}")
