"""covariant's output arrays as Blender's render passes.

covariant's row 0 is the picture's top, Blender's the bottom. Blender's Depth (Z) pass is the
distance along the camera's view axis (Cycles' camera_z_depth), covariant's depth the distance
along the ray; Blender's IndexOB is the object's pass index (0 on the background), covariant's
instance AOV the instance's index (-1 on a miss).
"""
import math

import numpy as np

# Blender's depth of a pixel that hits nothing.
BACKGROUND_DEPTH = 1e10

# name in Blender, channels, channel ids, type: the passes besides Combined, each with the view
# layer setting that asks for it and the covariant AOV that makes it.
PASSES = (
    ("Depth", 1, "Z", "VALUE", "use_pass_z", "depth"),
    ("Normal", 3, "XYZ", "VECTOR", "use_pass_normal", "normal"),
    ("IndexOB", 1, "X", "VALUE", "use_pass_object_index", "instance"),
)


def wanted(view_layer):
    """The PASSES rows the view layer asks for."""
    return [row for row in PASSES if getattr(view_layer, row[4])]


def _ray_length_per_view_depth(camera, width, height):
    """|d| / (d . forward) per pixel centre for covariant's pinhole camera (SPEC's ray formula
    before normalisation), so that view depth = ray distance / this."""
    tan_y = math.tan(math.radians(camera["fov_y_deg"]) / 2.0)
    x = (2.0 * (np.arange(width) + 0.5) / width - 1.0) * tan_y * width / height
    y = (1.0 - 2.0 * (np.arange(height) + 0.5) / height) * tan_y
    return np.sqrt(1.0 + x[None, :] ** 2 + y[:, None] ** 2)


def view_depth(ray_distance, camera):
    height, width = ray_distance.shape[:2]
    depth = ray_distance[..., 0] / _ray_length_per_view_depth(camera, width, height)
    return np.where(np.isfinite(depth), depth, BACKGROUND_DEPTH)[..., None]


def object_index(instance, pass_index):
    """IndexOB from the instance AOV: the pass index of each pixel's instance, 0 on a miss."""
    ids = instance[..., 0].astype(np.int64)
    lookup = np.concatenate([[0.0], pass_index]).astype(np.float32)
    return lookup[ids + 1][..., None]


def combined(out, opaque_background):
    alpha = np.ones_like(out["alpha"]) if opaque_background else out["alpha"]
    return np.concatenate([out["color"], alpha], axis=2)


def blender_rows(image):
    """An (H, W, C) top-down image as Blender's (H * W, C) bottom-up pixel rows."""
    return np.ascontiguousarray(image[::-1]).reshape(-1, image.shape[2])


def images(out, converted, view_layer, opaque_background):
    """The Blender pass images by name, each (H * W, channels) bottom-up."""
    made = {"Combined": combined(out, opaque_background)}
    for name, _, _, _, _, aov in wanted(view_layer):
        if aov == "depth":
            made[name] = view_depth(out["depth"], converted.scene.camera)
        elif aov == "instance":
            made[name] = object_index(out["instance"], converted.pass_index)
        else:
            made[name] = out[aov]
    return {name: blender_rows(image) for name, image in made.items()}
