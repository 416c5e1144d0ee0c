# A scene built from numpy arrays and dicts is the scene a scene file describes.
import numpy as np
import pytest

import covariant
from conftest import CAMERA, EXAMPLES, MATRICES, OCTAHEDRON, arrays_scene, read_obj

ALL_AOVS = ("normal", "geometric_normal", "depth", "position", "instance")


def test_arrays_render_the_image_of_the_scene_file(scene_file):
    from_file = covariant.render(covariant.load(str(scene_file)), spp=4, aovs=ALL_AOVS)
    from_arrays = covariant.render(arrays_scene(), spp=4, aovs=ALL_AOVS)
    assert sorted(from_file) == sorted(from_arrays) == sorted(("color", "alpha") + ALL_AOVS)
    for name, image in from_file.items():
        assert np.array_equal(image, from_arrays[name]), name
    assert from_file["alpha"].max() == 1.0  # something was drawn


def test_outputs_are_float32_height_width_channels():
    out = covariant.render(arrays_scene(), spp=1, resolution=(40, 30), aovs=ALL_AOVS)
    channels = {"color": 3, "alpha": 1, "normal": 3, "geometric_normal": 3, "depth": 1,
                "position": 3, "instance": 1}
    for name, count in channels.items():
        assert out[name].dtype == np.float32 and out[name].shape == (30, 40, count), name
        assert out[name].flags["C_CONTIGUOUS"]


def test_aovs_hold_what_they_name():
    out = covariant.render(arrays_scene(), spp=1, aovs="normal, depth ,instance")
    hit = out["alpha"][..., 0] == 1.0
    instance = out["instance"][..., 0]
    assert set(np.unique(instance[hit])) == {0.0, 1.0, 2.0}
    assert np.all(instance[~hit] == -1.0)
    lengths = np.linalg.norm(out["normal"][hit], axis=1)
    assert np.allclose(lengths, 1.0, atol=1e-5)
    assert np.all(out["depth"][hit] > 0)
    # Row 0 is the top: the camera looks slightly down at instances around the origin, whose
    # hits are in the middle rows, none in the first or last.
    assert not hit[0].any() and not hit[-1].any()


def test_four_by_four_matrices_are_the_three_by_four_ones():
    square = np.zeros((3, 4, 4))
    square[:, :3, :] = MATRICES
    square[:, 3, 3] = 1.0
    scene = arrays_scene()
    scene.add_instances("octahedron", matrices=square)
    assert scene.instance_count == 6
    info = covariant.info(scene, instances=True)
    rows = info["instance_list"]
    for k in range(3):
        assert rows[k]["determinant"] == rows[k + 3]["determinant"]


def test_camera_and_background_read_back():
    scene = covariant.Scene()
    scene.camera = CAMERA
    assert scene.camera == {**CAMERA, "up": [0.0, 1.0, 0.0]}
    assert scene.background is None
    scene.background = [0.5, 0.25, 0]
    assert scene.background == [0.5, 0.25, 0.0]
    scene.background = None
    assert scene.background is None


def test_names_materials_and_meshes_are_reported():
    scene = arrays_scene()
    vertices, normals, indices = read_obj(OCTAHEDRON)
    scene.add_mesh("flat", vertices=vertices.astype(np.float64), indices=indices.astype(np.int64))
    first, end = scene.add_instances(1, matrices=MATRICES[:2].copy(), names=["left", "right"])
    assert (first, end) == (3, 5)
    assert scene.meshes == ["octahedron", "flat"]
    assert scene.materials == ["clay", "gloss", "default"]  # "default" added when first used
    assert scene.mesh_count == 2 and scene.instance_count == 5 and scene.light_count == 2
    rows = covariant.info(scene, instances=True)["instance_list"]
    assert [row.get("name") for row in rows[3:5]] == ["left", "right"]
    assert rows[4]["pointer"] == "add_instances#1 matrices[1]"


def test_a_million_instances_from_one_array():
    count = 10**6
    angles = np.linspace(0, 2 * np.pi, count)
    matrices = np.zeros((count, 3, 4))
    matrices[:, 0, 0] = np.cos(angles)
    matrices[:, 0, 2] = np.sin(angles)
    matrices[:, 2, 0] = -np.sin(angles)
    matrices[:, 2, 2] = np.cos(angles)
    matrices[:, 1, 1] = 1.0 + angles  # anisotropic
    matrices[:, 0, 3] = np.arange(count) % 1000 - 500
    matrices[:, 2, 3] = np.arange(count) // 1000
    scene = covariant.Scene()
    vertices, normals, indices = read_obj(OCTAHEDRON)
    scene.add_mesh("octahedron", vertices=vertices, indices=indices, normals=normals)
    assert scene.add_instances("octahedron", matrices=matrices) == (0, count)
    assert scene.instance_count == count
    assert covariant.info(scene)["instances"] == count


def test_textures_and_vertex_colours_from_arrays(tmp_path, monkeypatch):
    # A quad with texture coordinates under the checker texture, then the same quad tinted red
    # by its vertex colours: the texture varies the image, the colours remove green and blue.
    vertices = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
    indices = np.array([[0, 2, 1], [0, 3, 2]], np.int32)  # facing -z, towards the camera
    uvs = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], np.float32)
    monkeypatch.chdir(EXAMPLES)  # relative texture paths resolve against the current folder
    scene = covariant.Scene()
    scene.add_mesh("quad", vertices=vertices, indices=indices, uvs=uvs)
    scene.add_material("checker", {"albedo": [1, 1, 1], "albedo_texture": "textures/checker.png"})
    scene.add_light({"type": "ambient", "intensity": 1})
    scene.camera = {"eye": [0, 0, -3], "look_at": [0, 0, 0], "resolution": [32, 32]}
    scene.add_instances("quad", matrices=np.eye(3, 4)[None], material="checker")
    textured = covariant.render(scene, spp=1)["color"]
    assert textured[12:20, 12:20].std() > 0.1
    tinted = covariant.Scene()
    tinted.add_mesh("red", vertices=vertices, indices=indices,
                    colors=np.tile([1.0, 0.0, 0.0], (4, 1)))
    tinted.add_light({"type": "ambient", "intensity": 1})
    tinted.camera = scene.camera
    tinted.add_instances("red", matrices=np.eye(3, 4)[None])
    red = covariant.render(tinted, spp=1)["color"][16, 16]
    assert red[0] > 0.5 and red[1] == 0 and red[2] == 0
