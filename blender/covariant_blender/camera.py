"""The scene's camera as covariant's pinhole camera, and the render size."""
import math


class ConversionError(Exception):
    """What the add-on cannot render, said in one line."""


def resolution(render):
    """The image size Blender renders: the resolution times its percentage."""
    scale = render.resolution_percentage / 100.0
    return max(1, int(render.resolution_x * scale)), max(1, int(render.resolution_y * scale))


def tan_half_fov_y(data, width, height):
    """tan(fov_y / 2) of a perspective camera from its lens, sensor and sensor fit (Blender's
    AUTO fit spans the sensor width over the image's longer side)."""
    fit = data.sensor_fit
    sensor = data.sensor_height if fit == "VERTICAL" else data.sensor_width
    if fit == "AUTO":
        fit = "HORIZONTAL" if width >= height else "VERTICAL"
    tan_half = sensor / (2.0 * data.lens)
    return tan_half * height / width if fit == "HORIZONTAL" else tan_half


def convert(camera_object, render, warn):
    """covariant's camera dict for a Blender camera object (evaluated)."""
    if camera_object is None:
        raise ConversionError("the scene has no camera")
    data = camera_object.data
    if data.type != "PERSP":
        raise ConversionError(f"camera '{camera_object.name}': a {data.type} camera is not converted (perspective is)")
    if data.shift_x != 0.0 or data.shift_y != 0.0:
        warn(f"camera '{camera_object.name}': its lens shift is not converted")
    if render.pixel_aspect_x != render.pixel_aspect_y:
        warn("the pixel aspect is not converted (square pixels are rendered)")
    width, height = resolution(render)
    matrix = camera_object.matrix_world
    eye = matrix.translation
    forward = -matrix.col[2].xyz.normalized()
    return {"eye": list(eye), "look_at": list(eye + forward),
            "up": list(matrix.col[1].xyz.normalized()),
            "fov_y_deg": math.degrees(2.0 * math.atan(tan_half_fov_y(data, width, height))),
            "resolution": [width, height]}
