"""render.covariant_validate: covariant's validate on the scene, its HTML report written to a file."""
import os
import tempfile

import bpy

from . import engine

REPORT_NAME = "covariant-validate.html"


def default_report_path():
    """Next to the saved .blend, else in the temporary folder."""
    if bpy.data.filepath:
        return os.path.join(os.path.dirname(bpy.data.filepath), REPORT_NAME)
    return os.path.join(tempfile.gettempdir(), REPORT_NAME)


class CovariantValidate(bpy.types.Operator):
    """Render the scene in every shading variant with covariant and write the validation report"""

    bl_idname = "render.covariant_validate"
    bl_label = "Validate with covariant"

    filepath: bpy.props.StringProperty(name="Report", subtype="FILE_PATH",
                                       description="The HTML page to write (default: next to the .blend, or in the temporary folder)")
    width: bpy.props.IntProperty(name="Width", default=160, min=1)
    height: bpy.props.IntProperty(name="Height", default=120, min=1)

    def execute(self, context):
        covariant, error = engine.import_covariant()
        if covariant is None:
            self.report({"ERROR"}, error)
            return {"CANCELLED"}
        path = bpy.path.abspath(self.filepath) if self.filepath else default_report_path()
        with tempfile.TemporaryDirectory(prefix="covariant-blender-") as image_folder:
            converted, error = engine.convert_scene(covariant, context.evaluated_depsgraph_get(),
                                                    image_folder)
            if converted is None:
                self.report({"ERROR"}, error)
                return {"CANCELLED"}
            try:
                report = covariant.validate(converted.scene, resolution=(self.width, self.height),
                                            report=path)
            except (covariant.InputError, covariant.ResourceError) as error:
                self.report({"ERROR"}, f"covariant: {error}")
                return {"CANCELLED"}
        verdict = "PASS" if report["pass"] else "FAIL"
        self.report({"INFO"}, f"covariant validate: {verdict}, report written to {path}")
        return {"FINISHED"}
