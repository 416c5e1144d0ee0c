# Bad arrays are InputErrors naming the argument and the element, and add nothing.
import numpy as np
import pytest

import covariant
from conftest import MATRICES, OCTAHEDRON, arrays_scene, read_obj

VERTICES, NORMALS, INDICES = read_obj(OCTAHEDRON)


def mesh_error(**arrays):
    scene = covariant.Scene()
    kwargs = {"vertices": VERTICES, "indices": INDICES, **arrays}
    with pytest.raises(covariant.InputError) as caught:
        scene.add_mesh("m", **kwargs)
    assert scene.mesh_count == 0
    return caught.value


def with_nan(array, row):
    out = array.copy()
    out[row, 1] = np.nan
    return out


@pytest.mark.parametrize("arrays, location, words", [
    ({"vertices": VERTICES[:, :2].copy()}, "vertices", "shape (V, 3)"),
    ({"vertices": VERTICES.astype(np.int32)}, "vertices", "float32 or float64"),
    ({"vertices": VERTICES.tolist()}, "vertices", "numpy array"),
    ({"vertices": with_nan(VERTICES, 2)}, "vertices[2]", "finite"),
    ({"vertices": VERTICES.astype(np.float64) * 1e300}, "vertices[0]", "single-precision"),
    ({"vertices": np.repeat(VERTICES, 2, axis=1)[:, ::2]}, "vertices", "C-contiguous"),
    ({"indices": INDICES.astype(np.float32)}, "indices", "int32"),
    ({"indices": np.where(INDICES == 5, 6, INDICES)}, "indices[1]", "out of range"),
    ({"indices": INDICES.astype(np.int64) - 1}, "indices[0]", "out of range"),
    ({"normals": NORMALS[:3].copy()}, "normals", "rows"),
    ({"normals": np.zeros_like(NORMALS)}, "normals[0]", "zero"),
    ({"uvs": np.zeros((len(VERTICES), 3))}, "uvs", "shape (V, 2)"),
    ({"indices": np.zeros((4, 3), np.uint32)}, "indices", "no triangles"),
])
def test_bad_mesh_arrays(arrays, location, words):
    error = mesh_error(**arrays)
    assert error.location == location and words in str(error), str(error)


def instances_error(**arguments):
    scene = arrays_scene()
    kwargs = {"matrices": MATRICES, **arguments}
    with pytest.raises(covariant.InputError) as caught:
        scene.add_instances("octahedron", **kwargs)
    assert scene.instance_count == 3  # nothing added
    return caught.value


def singular_at(index, count=10):
    matrices = np.tile(np.eye(3, 4), (count, 1, 1))
    matrices[index, 1, :3] = matrices[index, 0, :3]  # two equal rows
    return matrices


def test_bad_matrices():
    cases = [
        ({"matrices": np.zeros((2, 3, 3))}, "matrices", "(N, 3, 4) or (N, 4, 4)"),
        ({"matrices": MATRICES.astype(np.float32)}, "matrices", "float64"),
        ({"matrices": np.tile(np.eye(3, 4), (8, 1, 1))[::2]}, "matrices", "C-contiguous"),
        ({"matrices": singular_at(7)}, "matrices[7]", "singular"),
        ({"matrices": with_nan(np.tile(np.eye(3, 4), (5, 1, 1)), 3)}, "matrices[3]", "finite"),
        ({"matrices": np.tile(np.eye(4), (4, 1, 1)) * 2}, "matrices[0]", "0 0 0 1"),
        ({"material": np.array([0, 1])}, "material", "2 entries for 3"),
        ({"material": np.array([0, 1, 5])}, "material[2]", "out of range"),
        ({"material": np.array([0.0, 1.0, 0.0])}, "material", "integer"),
        ({"names": ["a", "b"]}, "names", "2 names for 3"),
        ({"names": ["a", "", "c"]}, "names[1]", "empty"),
    ]
    for arguments, location, words in cases:
        error = instances_error(**arguments)
        assert error.location == location and words in str(error), (location, str(error))


def test_the_first_bad_matrix_is_reported_of_many():
    matrices = singular_at(123456, count=200000)
    matrices[150000, 0, 0] = np.inf
    error = instances_error(matrices=matrices)
    assert error.location == "matrices[123456]"
