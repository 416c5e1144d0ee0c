"""The "covariant" render engine: Blender's evaluated depsgraph rendered by the covariant module."""
import tempfile
import time

import bpy

from . import camera, convert, passes


def import_covariant():
    """The covariant module, or None after reporting how to install it."""
    try:
        import covariant
    except ImportError as error:
        return None, (f"the covariant Python module is not importable ({error}): install it with "
                      "cmake --install (see the add-on's docs/blender.md)")
    return covariant, None


def convert_scene(covariant, depsgraph, image_folder):
    """The Converted scene, or None and the error's one line."""
    try:
        return convert.build(depsgraph, covariant, image_folder), None
    except (camera.ConversionError, covariant.InputError, ValueError) as error:
        return None, f"covariant: {error}"


class CovariantRenderEngine(bpy.types.RenderEngine):
    bl_idname = "COVARIANT"
    bl_label = "covariant"
    bl_use_preview = False
    # Blender's own shader nodes (the Principled BSDF the add-on reads) in the node editor, and
    # EEVEE for the viewport's material preview and rendered shading.
    bl_use_shading_nodes_custom = False
    bl_use_eevee_viewport = True

    def update_render_passes(self, scene=None, renderlayer=None):
        self.register_pass(scene, renderlayer, "Combined", 4, "RGBA", "COLOR")
        for name, channels, ids, kind, _, _ in passes.wanted(renderlayer):
            self.register_pass(scene, renderlayer, name, channels, ids, kind)

    def render(self, depsgraph):
        covariant, error = import_covariant()
        if covariant is None:
            self.report({"ERROR"}, error)
            return
        with tempfile.TemporaryDirectory(prefix="covariant-blender-") as image_folder:
            start = time.perf_counter()
            converted, error = convert_scene(covariant, depsgraph, image_folder)
            if converted is None:
                self.report({"ERROR"}, error)
                return
            for warning in converted.warnings:
                self.report({"WARNING"}, f"covariant: {warning}")
            self.render_converted(covariant, converted, depsgraph, time.perf_counter() - start)

    def _progress(self, fraction):
        """covariant's progress callback: Blender's bar, and False (stop) on Esc / cancel."""
        self.update_progress(fraction)
        return not self.test_break()

    def render_converted(self, covariant, converted, depsgraph, convert_seconds):
        scene, view_layer = depsgraph.scene, depsgraph.view_layer
        aovs = tuple(row[5] for row in passes.wanted(view_layer))
        self.update_stats("", "covariant: rendering")
        start = time.perf_counter()
        try:
            out = covariant.render(converted.scene, spp=scene.covariant.samples, aovs=aovs,
                                   noise_threshold=scene.covariant.noise_threshold,
                                   integrator=scene.covariant.integrator,
                                   max_bounces=scene.covariant.max_bounces,
                                   progress=self._progress)
        except (covariant.Cancelled, KeyboardInterrupt):
            return
        if self.test_break():
            return
        self.update_stats("", f"covariant: {converted.scene.instance_count} instances converted in "
                              f"{convert_seconds:.2f} s, rendered in {time.perf_counter() - start:.2f} s")
        width, height = camera.resolution(scene.render)
        opaque = converted.scene.background is not None
        result = self.begin_result(0, 0, width, height, layer=view_layer.name)
        layer = result.layers[0]
        for name, rows in passes.images(out, converted, view_layer, opaque).items():
            layer.passes[name].rect = rows
        self.end_result(result)
