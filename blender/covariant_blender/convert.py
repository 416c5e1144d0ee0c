"""An evaluated Blender depsgraph as a covariant.Scene built from arrays (no scene file).

Every mesh-like object instance in the depsgraph (plain objects, collection instances,
geometry-nodes instances) is read once per unique evaluated data and material list; its
instances become one (N, 4, 4) float64 array of matrix_world (shear and mirrors as they are).
"""
import numpy as np

from . import camera, lights, materials, meshes

MESH_TYPES = {"MESH", "CURVE", "SURFACE", "FONT", "META"}
# Blender's matrices are float32: a singular value this small next to the largest is zero there
# (a zero scale), and covariant renders no singular instance.
FLAT = float(np.finfo(np.float32).eps)


class Capabilities:
    """What the covariant module takes that it did not always: pbr materials, spot lights,
    environment lights."""

    def __init__(self, covariant):
        probe = covariant.Scene()
        self.accepts_pbr = self._accepts(covariant, probe.add_material, "probe",
                                         {"type": "pbr", "base_color": [1, 1, 1]})
        spot = {"type": "spot", "position": [0, 0, 0], "direction": [0, 0, -1],
                "inner_cone_deg": 10, "outer_cone_deg": 20}
        self.light_types = {"directional", "point", "ambient"}
        if self._accepts(covariant, probe.add_light, spot):
            self.light_types.add("spot")
        if self._accepts(covariant, probe.add_light, {"type": "environment"}):
            self.light_types.add("environment")

    @staticmethod
    def _accepts(covariant, add, *args):
        try:
            add(*args)
            return True
        except covariant.InputError:
            return False


class _Group:
    """The instances of one unique evaluated mesh with one list of materials."""

    def __init__(self, name, submeshes, slot_materials):
        self.name, self.submeshes, self.slot_materials = name, submeshes, slot_materials
        self.matrices, self.pass_index, self.names = [], [], []

    def add(self, matrix, pass_index, name):
        self.matrices.extend(matrix[0])
        self.matrices.extend(matrix[1])
        self.matrices.extend(matrix[2])
        self.matrices.extend(matrix[3])
        self.pass_index.append(pass_index)
        self.names.append(name)


class _Groups:
    """The groups by unique evaluated data and material list. What an instance's object gives
    (group, pass index, name) is looked up once per original object, data and instancer: the
    depsgraph hands every instance the same temporary object."""

    def __init__(self):
        self.by_key, self.by_source = {}, {}

    def of(self, instance):
        obj = instance.object
        data = obj.data.as_pointer() if obj.data is not None else 0
        parent = instance.parent.as_pointer() if instance.is_instance else 0
        source = (obj.original.as_pointer(), data, parent)
        found = self.by_source.get(source)
        if found is None:
            found = self.by_source[source] = (self._group(obj, data), obj.pass_index, obj.name)
        return found

    def _group(self, obj, data):
        slot_materials = tuple(slot.material for slot in obj.material_slots)
        key = (data or obj.original.as_pointer(),
               tuple(m.name if m is not None else "" for m in slot_materials))
        if key not in self.by_key:
            self.by_key[key] = _Group(obj.name, meshes.from_object(obj), slot_materials)
        return self.by_key[key]


def _walk(depsgraph, capabilities, warn):
    """The mesh groups and the light dicts of the depsgraph's visible object instances."""
    groups, light_dicts = _Groups(), []
    for instance in depsgraph.object_instances:
        if not instance.show_self:
            continue
        kind = instance.object.type
        if kind == "LIGHT":
            light_dicts.append(lights.convert(instance.object.data, instance.matrix_world.copy(),
                                              capabilities.light_types, warn))
        elif kind in MESH_TYPES:
            group, pass_index, name = groups.of(instance)
            if group.submeshes:
                group.add(instance.matrix_world, pass_index, name)
    return groups.by_key, light_dicts


class Converted:
    """The covariant scene and, per covariant instance, the Blender object's pass index."""

    def __init__(self, scene, pass_index, warnings):
        self.scene, self.pass_index, self.warnings = scene, pass_index, warnings


class _Builder:
    def __init__(self, covariant, capabilities, images):
        self.scene = covariant.Scene()
        self.capabilities, self.images = capabilities, images
        self.material_ids, self.pass_index = {}, []

    def material(self, blender_material):
        name = blender_material.name if blender_material is not None else "covariant-default"
        if name not in self.material_ids:
            self.material_ids[name] = self.scene.add_material(name, materials.convert(
                blender_material, self.images, self.capabilities.accepts_pbr))
        return self.material_ids[name]

    def group(self, group, warn):
        matrices = np.array(group.matrices, dtype=np.float64).reshape(-1, 4, 4)
        singular_values = np.linalg.svd(matrices[:, :3, :3], compute_uv=False)
        keep = singular_values[:, 2] > FLAT * singular_values[:, 0]
        if not keep.all():
            warn(f"'{group.name}': {np.count_nonzero(~keep)} instances with a zero scale (a singular matrix) are left out")
        matrices = np.ascontiguousarray(matrices[keep])
        names = [n for n, k in zip(group.names, keep) if k]
        pass_index = np.asarray(group.pass_index, np.float32)[keep]
        if len(matrices) == 0:
            return
        for sub in group.submeshes:
            slot = group.slot_materials[sub.slot] if sub.slot < len(group.slot_materials) else None
            mesh = self.scene.add_mesh(f"{group.name}.{sub.slot}", vertices=sub.vertices,
                                       indices=sub.indices, normals=sub.normals, uvs=sub.uvs)
            self.scene.add_instances(mesh, matrices=matrices, material=self.material(slot),
                                     names=names)
            self.pass_index.append(pass_index)


def build(depsgraph, covariant, image_folder):
    """A Converted scene from an evaluated depsgraph; packed images are written into
    image_folder. Raises camera.ConversionError for what cannot be rendered at all."""
    warnings = []
    capabilities = Capabilities(covariant)
    builder = _Builder(covariant, capabilities, materials.ImageFiles(image_folder, warnings.append))
    groups, light_dicts = _walk(depsgraph, capabilities, warnings.append)
    for group in groups.values():
        if group.submeshes:
            builder.group(group, warnings.append)
    scene = depsgraph.scene_eval
    for light in light_dicts:
        builder.scene.add_light(light)
    world = lights.world_colour(scene.world)
    if world is not None and max(world) > 0.0:
        builder.scene.add_light(lights.world_light(world, capabilities.light_types))
    elif not light_dicts:
        # Cycles renders a scene without lights under a black world black; covariant would light
        # it with its grey default environment: an ambient light of 0 says that there is none.
        builder.scene.add_light({"type": "ambient", "intensity": 0.0})
    builder.scene.background = None if scene.render.film_transparent or world is None else world
    builder.scene.camera = camera.convert(scene.camera, scene.render, warnings.append)
    pass_index = np.concatenate(builder.pass_index) if builder.pass_index else np.zeros(0, np.float32)
    return Converted(builder.scene, pass_index, warnings)
