# Type stub of the covariant package (the compiled covariant._covariant). Each docstring here is
# the compiled function's own: tests/test_stub.py checks that they agree.
from typing import Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class InputError(ValueError):
    """Bad input: a scene, an entry, an argument or an array. str() is 'LOCATION: message';
    .location is where (FILE:LINE:COL: /json/pointer, /materials/NAME/key, matrices[12],
    an argument's name), .pointer the JSON pointer in it or None."""

    location: Optional[str]
    pointer: Optional[str]

class ResourceError(RuntimeError):
    """The machine cannot do the work: out of memory, a scene too large, an Embree
    failure (the command's exit code 3)."""

class Cancelled(Exception):
    """The progress callback returned False: the work stopped, nothing was returned."""

Progress = Optional[Callable[[float], Optional[bool]]]

class Scene:
    """A scene: loaded by covariant.load(path) or built here from numpy arrays
    and dicts with the keys of the scene format (docs/scene-format.md)."""

    def __init__(self) -> None:
        """An empty scene with the scene format's default camera."""
    def add_mesh(
        self,
        name: str,
        *,
        vertices: npt.NDArray[Union[np.float32, np.float64]],
        indices: npt.NDArray[Union[np.int32, np.int64, np.uint32, np.uint64]],
        normals: Optional[npt.NDArray[Union[np.float32, np.float64]]] = None,
        uvs: Optional[npt.NDArray[Union[np.float32, np.float64]]] = None,
        colors: Optional[npt.NDArray[Union[np.float32, np.float64]]] = None,
    ) -> int:
        """Adds a triangle mesh and returns its index. vertices: (V, 3) float32 or float64;
        indices: (T, 3) int32, int64, uint32 or uint64, counter-clockwise seen from
        outside; normals: None (flat) or (V, 3) per-vertex normals; uvs: None or (V, 2)
        texture coordinates; colors: None or (V, 3) linear RGB that multiply the albedo.
        Zero-area triangles are dropped. Arrays must be C-contiguous."""
    def add_material(self, name: str, material: dict) -> int:
        """Adds a material from a dict with the keys of a scene file's "materials" entry
        ({'type': 'diffuse', 'albedo': [r, g, b]}, phong's 'specular' and 'shininess',
        'albedo_texture' relative to the current folder) and returns its index. Errors
        are InputError at /materials/NAME/KEY."""
    def add_light(self, light: dict) -> int:
        """Adds a light from a dict with the keys of a scene file's "lights" entry
        (directional, point, spot, ambient or environment, whose 'file' is relative to
        the current folder) and returns its index. A scene may hold one environment."""
    def add_instances(
        self,
        mesh: Union[str, int],
        *,
        matrices: npt.NDArray[np.float64],
        material: Union[None, str, int, npt.NDArray[np.integer]] = None,
        names: Optional[Sequence[str]] = None,
    ) -> Tuple[int, int]:
        """Adds one instance of the mesh (a name or an index) per matrix and returns the
        indices as (first, end). matrices: an (N, 3, 4) or (N, 4, 4) float64 C-contiguous
        array of row-major world_from_object maps [A t], checked as a scene file's
        (finite, not singular or nearly so); material: a name (None: 'default'), an index,
        or an (N,) integer array of indices; names: None or N strings, the instances'
        names in messages and reports."""
    camera: dict
    """The camera as a dict with the keys of a scene file's "camera": eye,
    look_at, up, fov_y_deg, resolution. Assigning checks it as the loader does."""
    background: Optional[List[float]]
    """The colour of rays that hit nothing, [r, g, b], or None (black, and the
    alpha channel alone says so)."""
    @property
    def instance_count(self) -> int:
        """The number of leaf instances."""
    @property
    def mesh_count(self) -> int:
        """The number of meshes (prototypes)."""
    @property
    def meshes(self) -> List[str]:
        """The meshes' names, by index."""
    @property
    def materials(self) -> List[str]:
        """The materials' names, by index."""
    @property
    def light_count(self) -> int:
        """The number of lights."""
    @property
    def path(self) -> str:
        """The file the scene was loaded from; empty for a scene built from arrays."""
    @property
    def warnings(self) -> List[str]:
        """What the loader accepted but does not render as written, one message each."""

def load(path: str, gltf_scene: Optional[int] = None) -> Scene:
    """Loads a scene file (.json, docs/scene-format.md) or a glTF 2.0 file (.gltf, .glb) into a
    Scene. gltf_scene picks a glTF file's scene (None: its default). Errors raise InputError
    with the place (FILE:LINE:COL: /json/pointer) or ResourceError (too large for memory)."""

def render(
    scene: Scene,
    *,
    spp: int = 16,
    resolution: Optional[Tuple[int, int]] = None,
    shading: str = "world",
    aovs: Union[str, Sequence[str]] = (),
    threads: int = 0,
    seed: int = 0,
    one_sided: bool = False,
    cull: Optional[str] = None,
    noise_threshold: float = 0.0,
    min_spp: int = 0,
    time_limit: Optional[float] = None,
    integrator: str = "path",
    max_bounces: int = 12,
    progress: Progress = None,
) -> Dict[str, npt.NDArray[np.float32]]:
    """Renders the scene and returns a dict of float32 (H, W, C) arrays, row 0 at the top:
    'color' (H, W, 3) linear RGB, 'alpha' (H, W, 1), and each AOV asked for by name:
    'normal', 'geometric_normal', 'position', 'albedo', 'variance' (H, W, 3), 'depth',
    'instance' (H, W, 1; the instance index, -1 where nothing was hit), 'samples'
    (H, W, 1). spp: samples per pixel, the cap under a noise threshold (AOVs but
    variance and samples are point-sampled at pixel centres); noise_threshold: adaptive
    sampling, a pixel stops once its error estimate and its neighbours' are below it
    (Cycles' Noise Threshold; 0: off); min_spp: samples before the first test (0:
    Cycles' rule from the threshold); time_limit: seconds of tracing after which no new
    round of samples starts (None: none; the image is then not reproducible);
    integrator: 'path' (path tracing, global illumination) or 'direct' (direct light
    only); max_bounces: bounces of a path after the camera's hit (0: direct light alone;
    12, Cycles' default); resolution: (width, height), None for the camera's; shading: a
    shading variant by name; threads: 0 for every core; one_sided: shade back faces with their outward
    normal; cull: a space by name, as `render --cull` takes, in which primary rays skip
    back faces. The GIL is released while rendering; Ctrl-C raises KeyboardInterrupt
    within a tile. progress(fraction) is called on this thread; returning False stops
    the render and raises Cancelled."""

def validate(
    scene: Scene,
    *,
    resolution: Optional[Tuple[int, int]] = None,
    spp: int = 1,
    threads: int = 0,
    seed: int = 0,
    tolerance: Optional[float] = None,
    report: Optional[str] = None,
    progress: Progress = None,
    integrator: str = "direct",
    max_bounces: int = 12,
) -> dict:
    """Renders the scene with every shading variant over the same rays, compares each to
    'world' and returns the report as a dict, the same as `covariant validate --json`
    (its 'pass' is the verdict). tolerance: the largest difference per channel that
    counts as equal (None: 1e-4 of the brightest value). report: a path to write the
    self-contained HTML page to, checked before rendering. integrator: 'direct', or
    'path': every variant traces its own paths, up to max_bounces, and each variant's
    'forks' count where they leave world's. Interrupts and progress as in render()."""

def info(scene: Scene, *, instances: bool = False) -> dict:
    """The scene's description as a dict, the same as `covariant info --json`: counts,
    transform classes, bounds, camera; with instances=True one entry per instance too."""

def cull(scene: Scene) -> dict:
    """Classifies every triangle of every instance as back- or front-facing from the camera
    eye in the four spaces and returns the dict of `covariant cull --json` (its
    'disagreements' is the check)."""

def bench(
    quick: bool = True,
    sections: Union[str, Sequence[str], None] = None,
    threads: int = 0,
    scaling_counts: Optional[Sequence[int]] = None,
) -> dict:
    """Runs the benchmark sections and returns the report as a dict, the same as
    `covariant bench --json`; nothing is printed. quick: small sizes and few repetitions
    (the command's default is the full run); sections: names to run (None: all, as
    `bench --sections` lists them); threads: 0 for every core; scaling_counts: the
    scaling section's instance counts (None: its defaults). The traversal section times
    the 10,000-instance anisotropic grid. The GIL is released; Ctrl-C raises
    KeyboardInterrupt once the running section ends."""
