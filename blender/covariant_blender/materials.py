"""Blender materials as covariant materials.

The node on a material's output decides: a Principled BSDF is read into the keys of the scene
format's "pbr" material, and `to_module` is the one place that decides what the module is given
for it (the "pbr" material when the module accepts it, else the "diffuse" material it had
before); a Diffuse BSDF is covariant's Lambertian "diffuse" material; anything else is a
diffuse material of the viewport colour, with a warning.
"""
import os

MATERIAL_OUTPUT = "ShaderNodeOutputMaterial"
PRINCIPLED = "ShaderNodeBsdfPrincipled"
DIFFUSE = "ShaderNodeBsdfDiffuse"
IMAGE_TEXTURE = "ShaderNodeTexImage"
# The image files covariant's texture reader takes, by Blender's file_format name.
IMAGE_SUFFIXES = {"PNG": ".png", "JPEG": ".jpg"}


def _output_node(tree):
    outputs = [n for n in tree.nodes if n.bl_idname == MATERIAL_OUTPUT]
    active = [n for n in outputs if n.is_active_output and n.target in ("ALL", "CYCLES")]
    return (active or outputs or [None])[0]


def _linked_node(socket):
    return socket.links[0].from_node if socket.is_linked else None


def _surface_node(material):
    """The node linked into the active material output's Surface, or None."""
    if material is None or not material.use_nodes or material.node_tree is None:
        return None
    output = _output_node(material.node_tree)
    return None if output is None else _linked_node(output.inputs["Surface"])


class ImageFiles:
    """Paths covariant can read for Blender images: the file itself, or for a packed image its
    bytes written once to a temporary folder that the caller removes after the render."""

    def __init__(self, folder, warn):
        self.folder, self.warn, self.paths = folder, warn, {}

    def path(self, image):
        if image.name not in self.paths:
            self.paths[image.name] = self._path(image)
        return self.paths[image.name]

    def _path(self, image):
        suffix = IMAGE_SUFFIXES.get(image.file_format)
        if suffix is None:
            self.warn(f"image '{image.name}': {image.file_format} is not converted (PNG and JPEG are)")
            return None
        if image.packed_file is not None:
            path = os.path.join(self.folder, f"image{len(self.paths)}{suffix}")
            with open(path, "wb") as out:
                out.write(image.packed_file.data)
            return path
        path = os.path.abspath(image.filepath_from_user())
        if not os.path.isfile(path):
            self.warn(f"image '{image.name}': {path} does not exist")
            return None
        return path


def _colour(node, name, images):
    """An input colour: its value, or white and the file of an Image Texture linked into it."""
    socket = node.inputs[name]
    texture = _linked_node(socket)
    if texture is not None and texture.bl_idname == IMAGE_TEXTURE and texture.image is not None:
        return [1.0, 1.0, 1.0], images.path(texture.image)
    if texture is not None:
        images.warn(f"'{node.id_data.name}': a {texture.bl_idname} into {name} is not converted")
    return list(socket.default_value)[:3], None


def principled(node, images):
    """The pbr keys of a Principled BSDF: its unlinked values and base colour image."""
    base_color, texture = _colour(node, "Base Color", images)
    out = {"base_color": base_color, "metallic": node.inputs["Metallic"].default_value,
           "roughness": node.inputs["Roughness"].default_value,
           "emissive": list(node.inputs["Emission"].default_value)[:3],
           "emissive_strength": node.inputs["Emission Strength"].default_value}
    if texture is not None:
        out["base_color_texture"] = texture
    return out


def to_module(pbr, accepts_pbr):
    """The material dict handed to covariant for a Principled BSDF: "pbr" as it is when the
    module takes it, else the "diffuse" material (base colour and its image; metal, roughness and
    emission dropped)."""
    if accepts_pbr:
        return {"type": "pbr", **pbr}
    return diffuse(pbr["base_color"], pbr.get("base_color_texture"))


def diffuse(albedo, texture=None):
    out = {"type": "diffuse", "albedo": albedo}
    if texture is not None:
        out["albedo_texture"] = texture
    return out


def convert(material, images, accepts_pbr):
    """The covariant material dict for a Blender material (None: Blender's default grey)."""
    if material is None:
        return diffuse([0.8, 0.8, 0.8])
    node = _surface_node(material)
    kind = node.bl_idname if node is not None else None
    if kind == PRINCIPLED:
        return to_module(principled(node, images), accepts_pbr)
    if kind == DIFFUSE:  # Lambertian: its roughness (Oren-Nayar) is not converted
        return diffuse(*_colour(node, "Color", images))
    images.warn(f"material '{material.name}': no Principled or Diffuse BSDF on its output, its viewport colour is used")
    return diffuse(list(material.diffuse_color)[:3])
