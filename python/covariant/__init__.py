"""covariant: load scenes of instanced meshes or build them from numpy arrays, render them to
numpy arrays, validate the shading variants against each other, classify back faces, describe
the scene and run the benchmarks. The functions live in the compiled module covariant._covariant;
their documentation is help(covariant.render) and docs/python.md.
"""

from ._covariant import (
    Cancelled,
    InputError,
    ResourceError,
    Scene,
    __version__,
    bench,
    cull,
    info,
    load,
    render,
    validate,
)

__all__ = [
    "Cancelled",
    "InputError",
    "ResourceError",
    "Scene",
    "bench",
    "cull",
    "info",
    "load",
    "render",
    "validate",
]
