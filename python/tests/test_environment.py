# Environment lights through the module: a dict-built scene takes the scene file's entry (a file
# relative to the current folder, one environment at most), and covariant.load reads one.
import numpy as np
import pytest

import covariant
from conftest import (CAMERA, EXAMPLES, LIGHTS, MATRICES, OCTAHEDRON, arrays_scene, read_obj,
                      scene_file_text)


def octahedra(light):
    scene = covariant.Scene()
    vertices, normals, indices = read_obj(OCTAHEDRON)
    scene.add_mesh("octahedron", vertices=vertices, indices=indices, normals=normals)
    scene.add_light(light)
    scene.camera = CAMERA
    scene.add_instances("octahedron", matrices=MATRICES)
    return scene


def test_a_dict_built_scene_renders_under_a_uniform_environment_and_sees_it_where_it_misses():
    out = covariant.render(octahedra({"type": "environment", "color": [0.2, 0.4, 0.6]}), spp=4)
    missed = out["alpha"][..., 0] == 0.0
    assert missed.any() and (~missed).any()
    assert np.allclose(out["color"][missed], [0.2, 0.4, 0.6])
    # Lit from every side but where the octahedra hide each other: never above radiance x 1.
    lit = out["color"][~missed]
    assert 0.0 < lit[:, 2].mean() < 0.6


def test_an_environment_file_is_relative_to_the_current_folder(monkeypatch):
    monkeypatch.chdir(EXAMPLES)
    scene = octahedra({"type": "environment", "file": "textures/sky.hdr", "rotate_deg": 20})
    assert scene.light_count == 1
    assert covariant.render(scene, spp=2)["color"].max() > 0.0


def test_entry_errors_name_the_lights_pointer():
    scene = covariant.Scene()
    with pytest.raises(covariant.InputError) as caught:
        scene.add_light({"type": "environment", "file": "nowhere.exr"})
    assert "/lights/0/file" in str(caught.value) and "no such file" in str(caught.value)
    scene.add_light({"type": "environment"})
    with pytest.raises(covariant.InputError) as caught:
        scene.add_light({"type": "environment", "intensity": 2})
    assert "/lights/1" in str(caught.value) and "one environment light at most" in str(caught.value)
    assert scene.light_count == 1


def test_load_reads_the_environment_example():
    scene = covariant.load(str(EXAMPLES / "environment.json"))
    image = covariant.render(scene, spp=1, resolution=(48, 30))["color"]
    assert image.shape == (30, 48, 3) and image.max() > 0.0


def test_a_scene_without_lights_is_lit_as_the_same_scene_file_is(tmp_path):
    # The scene file loader's grey environment (and the CLI's): the same for a dict-built scene,
    # for the render only, so that a light added afterwards is the scene's only light.
    path = tmp_path / "unlit.json"
    path.write_text(scene_file_text(lights=[]))
    from_file = covariant.render(covariant.load(str(path)), spp=2)
    scene = arrays_scene(lights=[])
    from_arrays = covariant.render(scene, spp=2)
    surface = from_arrays["alpha"][..., 0] > 0.0
    assert surface.any() and from_arrays["color"][surface].mean() > 0.1
    assert np.array_equal(from_arrays["color"], from_file["color"])
    assert scene.light_count == 0
    scene.add_light(LIGHTS[0])
    path.write_text(scene_file_text(lights=LIGHTS[:1]))
    assert np.array_equal(covariant.render(scene, spp=2)["color"],
                          covariant.render(covariant.load(str(path)), spp=2)["color"])
