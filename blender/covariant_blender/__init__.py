"""covariant for Blender: a render engine that hands the evaluated scene to the covariant Python
module as arrays, and an operator that writes covariant's validation report."""
import bpy

from . import engine, operators

bl_info = {
    "name": "covariant",
    "author": "covariant",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Render > Render Engine > covariant",
    "description": "Render with the covariant ray tracer (instances with any affine matrix)",
    "category": "Render",
}


class CovariantSettings(bpy.types.PropertyGroup):
    samples: bpy.props.IntProperty(name="Samples", default=16, min=1, max=65536,
                                   description="Samples per pixel (the cap with a noise threshold)")
    noise_threshold: bpy.props.FloatProperty(
        name="Noise Threshold", default=0.0, min=0.0, max=1.0, precision=4,
        description="Adaptive sampling as Cycles' Noise Threshold: a pixel stops once its error "
                    "estimate and its neighbours' are below it (0: off, every pixel takes Samples)")
    integrator: bpy.props.EnumProperty(
        name="Integrator", default="path",
        items=(("path", "Path Tracing", "Global illumination: light bounces between surfaces"),
               ("direct", "Direct Light", "Light straight from the lights only")))
    max_bounces: bpy.props.IntProperty(
        name="Max Bounces", default=12, min=0, max=1024,
        description="Bounces of a path after the camera's hit (0: direct light alone), as "
                    "Cycles' Total Max Bounces")


class COVARIANT_PT_render(bpy.types.Panel):
    bl_label = "covariant"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {engine.CovariantRenderEngine.bl_idname}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        layout = self.layout
        layout.prop(context.scene.covariant, "samples")
        layout.prop(context.scene.covariant, "noise_threshold")
        layout.prop(context.scene.covariant, "integrator")
        layout.prop(context.scene.covariant, "max_bounces")
        layout.operator(operators.CovariantValidate.bl_idname)


class COVARIANT_PT_passes(bpy.types.Panel):
    bl_label = "Passes"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "view_layer"
    COMPAT_ENGINES = COVARIANT_PT_render.COMPAT_ENGINES

    poll = COVARIANT_PT_render.poll

    def draw(self, context):
        for setting in ("use_pass_z", "use_pass_normal", "use_pass_object_index"):
            self.layout.prop(context.view_layer, setting)


CLASSES = (CovariantSettings, engine.CovariantRenderEngine, operators.CovariantValidate,
           COVARIANT_PT_render, COVARIANT_PT_passes)


def _shared_panels():
    """Blender's own panels that work for any engine (dimensions, output, lights, materials)."""
    return [p for p in bpy.types.Panel.__subclasses__()
            if "BLENDER_RENDER" in getattr(p, "COMPAT_ENGINES", ())
            or p.__name__ in ("EEVEE_MATERIAL_PT_surface", "DATA_PT_EEVEE_light", "DATA_PT_spot",
                              "EEVEE_WORLD_PT_surface")]


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.covariant = bpy.props.PointerProperty(type=CovariantSettings)
    for panel in _shared_panels():
        panel.COMPAT_ENGINES.add(engine.CovariantRenderEngine.bl_idname)


def unregister():
    for panel in _shared_panels():
        panel.COMPAT_ENGINES.discard(engine.CovariantRenderEngine.bl_idname)
    del bpy.types.Scene.covariant
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
