"""Evaluated Blender meshes as the arrays of covariant.Scene.add_mesh.

A mesh becomes one array set per material slot that its triangles use: covariant gives a whole
instance one material, so a mesh with several slots is split into sub-meshes that share the
instances' matrices.
"""
import numpy as np


class Submesh:
    """One material slot's triangles: vertices, indices, normals, uvs (numpy) and the slot."""

    def __init__(self, slot, vertices, indices, normals, uvs):
        self.slot, self.vertices, self.indices = slot, vertices, indices
        self.normals, self.uvs = normals, uvs


def _read(collection, attribute, count, width, dtype):
    out = np.empty(count * width, dtype)
    collection.foreach_get(attribute, out)
    return out.reshape(count, width) if width > 1 else out


def _corner_arrays(mesh):
    """Per face corner (loop): position, split normal and uv (None without a uv map).

    Split normals are what Blender and Cycles shade with: a smooth face's corner has the vertex
    normal (or the auto-smooth / custom normal), a flat face's corner has the face normal."""
    mesh.calc_normals_split()
    loops = len(mesh.loops)
    vertex_of_loop = _read(mesh.loops, "vertex_index", loops, 1, np.int32)
    positions = _read(mesh.vertices, "co", len(mesh.vertices), 3, np.float32)[vertex_of_loop]
    normals = _read(mesh.loops, "normal", loops, 3, np.float32)
    uvs = None
    if mesh.uv_layers.active is not None:
        uvs = _read(mesh.uv_layers.active.data, "uv", loops, 2, np.float32)
        # Blender's v runs up from the image's bottom row; covariant's (glTF's) from its top row.
        uvs[:, 1] = 1.0 - uvs[:, 1]
    return positions, normals, uvs


def _weld(corners, triangles):
    """Merges corners with equal position, normal and uv: the vertex arrays and the triangles'
    indices into them."""
    stacked = np.ascontiguousarray(np.concatenate([a for a in corners if a is not None], axis=1))
    rows = stacked.view(np.dtype((np.void, stacked.dtype.itemsize * stacked.shape[1]))).ravel()
    _, first, inverse = np.unique(rows, return_index=True, return_inverse=True)
    welded = [None if a is None else a[first] for a in corners]
    return welded, inverse.astype(np.uint32)[triangles]


def submeshes(mesh):
    """The triangles of an evaluated mesh (modifiers applied) split by material slot."""
    mesh.calc_loop_triangles()
    count = len(mesh.loop_triangles)
    if count == 0:
        return []
    triangle_loops = _read(mesh.loop_triangles, "loops", count, 3, np.int32)
    slot_of_triangle = _read(mesh.loop_triangles, "material_index", count, 1, np.int32)
    corners = _corner_arrays(mesh)
    out = []
    for slot in np.unique(slot_of_triangle):
        picked = triangle_loops[slot_of_triangle == slot]
        used = np.unique(picked)
        local = np.searchsorted(used, picked)
        (vertices, normals, uvs), indices = _weld([None if a is None else a[used] for a in corners],
                                                  local)
        out.append(Submesh(int(slot), vertices, indices, normals, uvs))
    return out


def from_object(obj):
    """The sub-meshes of an evaluated object of any type Blender turns into a mesh (mesh,
    curve, surface, text, metaball); [] for one with no faces."""
    mesh = obj.to_mesh()
    try:
        return [] if mesh is None else submeshes(mesh)
    finally:
        obj.to_mesh_clear()
