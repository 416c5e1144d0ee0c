"""The Blender scene of the add-on's test and of docs/blender.png, built by script.

Instances with non-uniform scale, shear and a mirror: two instances of one collection (one
scaled non-uniformly, one mirrored and sheared through its parent inverse), geometry-nodes
instances (Instance on Points, a rotation and a non-uniform scale per point), a mesh with
modifiers, a textured plane, a point, a sun, a spot and an area light and a world colour.
"""
import math

import bpy
from mathutils import Matrix, Vector

# The objects' pass indices (IndexOB): ground, ball, box, the geometry-nodes object, monkey.
GROUND, BALL, BOX, SCATTER, MONKEY = PASS_INDICES = (1, 2, 3, 4, 5)


def _principled(name, color, metallic=0.0, roughness=0.5):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    bsdf = material.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Metallic"].default_value = metallic
    bsdf.inputs["Roughness"].default_value = roughness
    return material


def _checker_material():
    """A Principled BSDF whose base colour is a packed image (a checker made here)."""
    size = 64
    image = bpy.data.images.new("checker", size, size)
    pixels = []
    for y in range(size):
        for x in range(size):
            light = ((x // 4) + (y // 4)) % 2
            pixels += [0.8, 0.8, 0.75, 1.0] if light else [0.25, 0.3, 0.35, 1.0]
    image.pixels = pixels
    image.pack()
    material = _principled("ground", (1, 1, 1))
    nodes = material.node_tree.nodes
    texture = nodes.new("ShaderNodeTexImage")
    texture.image = image
    texture.interpolation = "Closest"
    material.node_tree.links.new(texture.outputs["Color"], nodes["Principled BSDF"].inputs["Base Color"])
    return material


def _mesh_object(name, mesh, material, pass_index, collection):
    obj = bpy.data.objects.new(name, mesh)
    obj.data.materials.append(material)
    obj.pass_index = pass_index
    collection.objects.link(obj)
    return obj


def _primitive(op, name, **kwargs):
    """A mesh made by a primitive operator, unlinked from the scene, smooth shaded."""
    op(**kwargs)
    obj = bpy.context.active_object
    mesh = obj.data
    mesh.name = name
    for polygon in mesh.polygons:
        polygon.use_smooth = True
    bpy.data.objects.remove(obj)
    return mesh


def _prototypes():
    """A collection, not in the scene, of a smooth sphere and a flat cube."""
    protos = bpy.data.collections.new("prototypes")
    sphere = _primitive(bpy.ops.mesh.primitive_uv_sphere_add, "ball", segments=32, ring_count=16,
                        radius=0.5)
    cube = _primitive(bpy.ops.mesh.primitive_cube_add, "box", size=0.8)
    for polygon in cube.polygons:
        polygon.use_smooth = False
    ball = _mesh_object("ball", sphere, _principled("red", (0.8, 0.2, 0.15)), BALL, protos)
    box = _mesh_object("box", cube, _principled("steel", (0.7, 0.7, 0.75), 1.0, 0.3), BOX, protos)
    box.location = (1.1, 0, 0)
    box.rotation_euler = (0.3, 0.5, 0.2)
    return protos, ball


def _collection_instance(name, protos, matrix, parent_inverse=None):
    empty = bpy.data.objects.new(name, None)
    empty.instance_type = "COLLECTION"
    empty.instance_collection = protos
    bpy.context.scene.collection.objects.link(empty)
    if parent_inverse is not None:
        parent = bpy.data.objects.new(name + "-parent", None)
        bpy.context.scene.collection.objects.link(parent)
        empty.parent = parent
        empty.matrix_parent_inverse = parent_inverse
    empty.matrix_basis = matrix
    return empty


def _instance_on_points(ball):
    """A geometry-nodes object: a line of points, each instancing the ball with its own
    rotation and non-uniform scale."""
    tree = bpy.data.node_groups.new("scatter", "GeometryNodeTree")
    tree.inputs.new("NodeSocketGeometry", "Geometry")
    tree.outputs.new("NodeSocketGeometry", "Geometry")
    nodes, links = tree.nodes, tree.links
    output = nodes.new("NodeGroupOutput")
    line = nodes.new("GeometryNodeMeshLine")
    line.inputs["Count"].default_value = 4
    line.inputs["Offset"].default_value = (1.5, 0.0, 0.0)
    points = nodes.new("GeometryNodeMeshToPoints")
    info = nodes.new("GeometryNodeObjectInfo")
    info.inputs["Object"].default_value = ball
    rotation = nodes.new("FunctionNodeRandomValue")
    rotation.data_type = "FLOAT_VECTOR"
    rotation.inputs["Min"].default_value = (0, 0, 0)
    rotation.inputs["Max"].default_value = (math.pi, math.pi, math.pi)
    rotation.inputs["Seed"].default_value = 3
    scale = nodes.new("FunctionNodeRandomValue")
    scale.data_type = "FLOAT_VECTOR"
    scale.inputs["Min"].default_value = (0.6, 0.9, 0.7)
    scale.inputs["Max"].default_value = (1.4, 1.0, 1.3)
    scale.inputs["Seed"].default_value = 7
    instance = nodes.new("GeometryNodeInstanceOnPoints")
    links.new(line.outputs["Mesh"], points.inputs["Mesh"])
    links.new(points.outputs["Points"], instance.inputs["Points"])
    links.new(info.outputs["Geometry"], instance.inputs["Instance"])
    links.new(rotation.outputs[0], instance.inputs["Rotation"])
    links.new(scale.outputs[0], instance.inputs["Scale"])
    links.new(instance.outputs["Instances"], output.inputs["Geometry"])
    obj = bpy.data.objects.new("scatter", bpy.data.meshes.new("scatter"))
    obj.pass_index = SCATTER
    obj.modifiers.new("scatter", "NODES").node_group = tree
    obj.location = (-2.4, 1.6, 0.6)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def _modified_mesh():
    """A single-user mesh whose modifiers (subdivision) the add-on must apply."""
    mesh = _primitive(bpy.ops.mesh.primitive_monkey_add, "monkey", size=1.0)
    obj = _mesh_object("monkey", mesh, _principled("clay", (0.8, 0.6, 0.5), 0.0, 0.8), MONKEY,
                       bpy.context.scene.collection)
    obj.modifiers.new("subdivision", "SUBSURF").levels = 1
    obj.location = (2.5, 0.1, 0.9)
    obj.rotation_euler = (0, 0, math.radians(200))
    obj.scale = (0.9, 0.9, 0.9)
    return obj


def _ground():
    mesh = _primitive(bpy.ops.mesh.primitive_plane_add, "ground", size=30.0)
    return _mesh_object("ground", mesh, _checker_material(), GROUND, bpy.context.scene.collection)


def _light(name, kind, energy, location, rotation=(0, 0, 0), **settings):
    light = bpy.data.lights.new(name, kind)
    light.energy = energy
    for key, value in settings.items():
        setattr(light, key, value)
    obj = bpy.data.objects.new(name, light)
    obj.location = location
    obj.rotation_euler = rotation
    bpy.context.scene.collection.objects.link(obj)


def _lights_camera_world(scene):
    _light("sun", "SUN", 2.0, (0, 0, 10), (math.radians(40), math.radians(10), math.radians(30)))
    _light("lamp", "POINT", 400.0, (-3, -3, 4), color=(1.0, 0.9, 0.8))
    _light("spot", "SPOT", 600.0, (3, -2, 5), (math.radians(30), 0, math.radians(30)),
           spot_size=math.radians(50), spot_blend=0.3)
    _light("panel", "AREA", 150.0, (0, 4, 3), (math.radians(-60), 0, 0), size=1.0)
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    camera.data.lens = 50
    scene.collection.objects.link(camera)
    camera.location = (0.0, -8.0, 5.5)
    direction = Vector((0.0, 0.2, 0.4)) - camera.location
    camera.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    scene.camera = camera
    scene.world = bpy.data.worlds.new("world")
    scene.world.color = (0.05, 0.06, 0.08)


def _shear_xz(k):
    m = Matrix.Identity(4)
    m[0][2] = k  # x += k z
    return m


def build(resolution=(320, 240), percentage=50):
    """Replaces the open file's scene by the test scene; returns the scene."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    protos, ball = _prototypes()
    _collection_instance("stretched", protos, Matrix.LocRotScale(
        Vector((-2.2, -1.3, 0.6)), Matrix.Rotation(0.4, 3, "Z"), Vector((1.4, 0.6, 0.9))))
    _collection_instance("mirrored", protos, Matrix.LocRotScale(
        Vector((0.9, -1.6, 0.6)), Matrix.Rotation(-0.3, 3, "Z"), Vector((-0.9, 0.8, 1.2))),
        parent_inverse=_shear_xz(0.6))
    _instance_on_points(ball)
    _modified_mesh()
    _ground()
    _lights_camera_world(scene)
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = percentage
    layer = scene.view_layers[0]
    layer.use_pass_z = layer.use_pass_normal = layer.use_pass_object_index = True
    return scene
