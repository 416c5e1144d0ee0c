# Errors are Python exceptions that say where: the JSON pointer of a dict entry, FILE:LINE:COL
# of a file, the keyword argument of a bad setting.
import json
import os
import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import covariant
from conftest import arrays_scene


def raises_at(location, call, *args, **kwargs):
    with pytest.raises(covariant.InputError) as caught:
        call(*args, **kwargs)
    assert caught.value.location == location, str(caught.value)
    assert str(caught.value).startswith(location + ": ")
    return caught.value


@pytest.mark.parametrize("material, location", [
    ({"type": "difuse"}, "/materials/clay/type"),
    ({"albedo": [0.8, float("nan"), 0.2]}, "/materials/clay/albedo/1"),
    ({"albedo": [0.8, 0.5]}, "/materials/clay/albedo"),
    ({"albedoo": [0.8, 0.5, 0.2]}, "/materials/clay/albedoo"),
    ({"type": "phong", "shininess": 0}, "/materials/clay/shininess"),
    ({"albedo_texture": "no-such-file.png"}, "/materials/clay/albedo_texture"),
])
def test_material_errors_carry_the_scene_format_pointer(material, location):
    error = raises_at(location, covariant.Scene().add_material, "clay", material)
    assert error.pointer == location


def test_light_camera_and_background_errors():
    scene = covariant.Scene()
    scene.add_light({"type": "ambient"})
    raises_at("/lights/1/intensity", scene.add_light,
              {"type": "point", "position": [0, 1, 0], "intensity": -1})
    raises_at("/lights/1/type", scene.add_light, {"type": "laser"})  # "spot" is one now
    with pytest.raises(covariant.InputError) as caught:
        scene.camera = {"eye": [0, 0, 0], "look_at": [0, 0, 0]}
    assert caught.value.pointer == "/camera/look_at"
    with pytest.raises(covariant.InputError) as caught:
        scene.background = [1, 2]
    assert caught.value.pointer == "/background"
    assert scene.light_count == 1


def test_scene_file_errors_carry_file_line_and_column(tmp_path):
    broken = tmp_path / "broken.json"
    broken.write_text('{"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},\n "lights": [,]}')
    with pytest.raises(covariant.InputError) as caught:
        covariant.load(str(broken))
    assert caught.value.location.startswith(str(broken) + ":2:")
    assert caught.value.pointer is None  # a syntax error
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},
                                 "materials": {"m": {"albedo": "red"}}}, indent=1))
    with pytest.raises(covariant.InputError) as caught:
        covariant.load(str(wrong))
    assert caught.value.pointer == "/materials/m/albedo"
    assert caught.value.location.startswith(str(wrong) + ":")
    raises_at(str(tmp_path / "missing.json"), covariant.load, str(tmp_path / "missing.json"))


def test_a_render_larger_than_memory_is_a_resource_error():
    # Under a 300 MB address-space headroom a 4096 x 4096 render of every AOV (1 GiB of
    # framebuffer) fails before allocating. The sanitizers reserve terabytes of address space.
    if "asan" in os.environ.get("LD_PRELOAD", ""):
        pytest.skip("RLIMIT_AS cannot be combined with AddressSanitizer")
    script = textwrap.dedent("""
        import resource, covariant
        from conftest import arrays_scene
        scene = arrays_scene()
        size = int(open("/proc/self/statm").read().split()[0]) * resource.getpagesize()
        resource.setrlimit(resource.RLIMIT_AS, (size + (300 << 20), resource.RLIM_INFINITY))
        try:
            covariant.render(scene, spp=1, resolution=(4096, 4096), aovs="all")
        except covariant.ResourceError as error:
            print("ResourceError:", error)
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            cwd=pathlib.Path(__file__).parent, timeout=120)
    assert "ResourceError:" in result.stdout and "more than" in result.stdout, result.stderr


@pytest.mark.parametrize("arguments, location", [
    ({"spp": 0}, "spp"),
    ({"threads": -1}, "threads"),
    ({"resolution": (0, 10)}, "resolution"),
    ({"resolution": (10, 10, 10)}, "resolution"),
    ({"shading": "wrld"}, "shading"),
    ({"aovs": ["normals"]}, "aovs"),
    ({"aovs": 5}, "aovs"),
    ({"resolution": (1.5, 2)}, "resolution"),
    ({"cull": "sideways"}, "cull"),
])
def test_bad_render_arguments_name_the_argument(arguments, location):
    raises_at(location, covariant.render, arrays_scene(), **arguments)


def test_unknown_names_are_hinted():
    error = raises_at("shading", covariant.render, arrays_scene(), shading="wrld")
    assert "world" in str(error)
    error = raises_at("mesh", arrays_scene().add_instances, "octahedorn",
                      matrices=np.eye(3, 4)[None])
    assert '"octahedron"' in str(error) or "'octahedron'" in str(error)
    raises_at("material", arrays_scene().add_instances, 0, matrices=np.eye(3, 4)[None],
              material="cly")


def test_validate_checks_its_page_and_tolerance_first(tmp_path):
    raises_at("tolerance", covariant.validate, arrays_scene(), tolerance=-1.0)
    with pytest.raises(covariant.InputError):
        covariant.validate(arrays_scene(), report=str(tmp_path / "no" / "such" / "page.html"))
