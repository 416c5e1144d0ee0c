# Shared scenes for the module's tests: the octahedron of scenes/examples read into arrays, and
# the same scene as a scene file and from arrays.
import json
import os
import pathlib

import numpy as np
import pytest

import covariant

SOURCE = pathlib.Path(os.environ.get("COVARIANT_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
EXAMPLES = SOURCE / "scenes" / "examples"
OCTAHEDRON = EXAMPLES / "models" / "octahedron.obj"

CAMERA = {"eye": [0, 1.5, -6], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40,
          "resolution": [64, 48]}
LIGHTS = [{"type": "point", "position": [2, 4, -3], "color": [1, 0.9, 0.8], "intensity": 25},
          {"type": "ambient", "intensity": 0.1}]
MATERIALS = {"clay": {"type": "diffuse", "albedo": [0.8, 0.5, 0.3]},
             "gloss": {"type": "phong", "albedo": [0.2, 0.4, 0.8], "specular": [0.5, 0.5, 0.5],
                       "shininess": 40}}
# Row-major [A t]: a rigid turn, a shear, a mirror.
MATRICES = np.array([
    [[0, 0, 1, -2], [0, 1, 0, 0], [-1, 0, 0, 0]],
    [[1, 0.4, 0, 0], [0, 1, 0, 0.2], [0, 0, 1, 0]],
    [[-0.8, 0, 0, 2], [0, 0.8, 0, 0], [0, 0, 0.8, 0.5]],
], dtype=np.float64)


def read_obj(path):
    """vertices, normals and 0-based indices of an OBJ whose faces are v//vn with v == vn."""
    vertices, normals, faces = [], [], []
    for line in pathlib.Path(path).read_text().splitlines():
        words = line.split()
        if words and words[0] == "v":
            vertices.append([float(w) for w in words[1:4]])
        elif words and words[0] == "vn":
            normals.append([float(w) for w in words[1:4]])
        elif words and words[0] == "f":
            faces.append([int(w.split("/")[0]) - 1 for w in words[1:4]])
    return (np.array(vertices, np.float32), np.array(normals, np.float32),
            np.array(faces, np.uint32))


def scene_file_text(lights=LIGHTS):
    """The test scene as a scene file: the octahedron under MATRICES, clay, gloss, clay."""
    instances = [{"mesh": "octahedron", "material": material,
                  "transform": {"matrix": matrix.reshape(-1).tolist()}}
                 for matrix, material in zip(MATRICES, ["clay", "gloss", "clay"])]
    return json.dumps({"camera": CAMERA, "background": [0.05, 0.1, 0.15], "lights": lights,
                       "materials": MATERIALS,
                       "meshes": {"octahedron": {"file": str(OCTAHEDRON)}},
                       "instances": instances})


def arrays_scene(lights=LIGHTS):
    """The same scene built from arrays."""
    scene = covariant.Scene()
    vertices, normals, indices = read_obj(OCTAHEDRON)
    scene.add_mesh("octahedron", vertices=vertices, indices=indices, normals=normals)
    for name, material in MATERIALS.items():
        scene.add_material(name, material)
    for light in lights:
        scene.add_light(light)
    scene.camera = CAMERA
    scene.background = [0.05, 0.1, 0.15]
    scene.add_instances("octahedron", matrices=MATRICES, material=np.array([0, 1, 0]))
    return scene


@pytest.fixture
def scene_file(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(scene_file_text())
    return path
