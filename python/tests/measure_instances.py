"""Times covariant's import path for many instances: Scene.add_instances from one (N, 3, 4)
float64 array, then a render of them. Prints figures (wall clock, and the CPU time of every thread for add_instances,
which a busy machine inflates less), asserts nothing (docs/design.md quotes it).

usage: PYTHONPATH=BUILD/python /usr/bin/python3 python/tests/measure_instances.py [COUNT] [REPEATS]
"""
import sys
import time

import numpy as np

import covariant

from conftest import OCTAHEDRON, read_obj

count = int(sys.argv[1]) if len(sys.argv) > 1 else 10**6
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
side = int(np.ceil(np.sqrt(count)))
rng = np.random.default_rng(1)
matrices = np.zeros((count, 3, 4))
matrices[:, 0, 0] = matrices[:, 1, 1] = matrices[:, 2, 2] = 0.3
matrices[:, 1, 1] *= rng.uniform(0.5, 2.0, count)  # anisotropic
matrices[:, 0, 1] = rng.uniform(-0.1, 0.1, count)  # sheared
matrices[:, 0, 3] = np.arange(count) % side - side / 2
matrices[:, 2, 3] = np.arange(count) // side
vertices, normals, indices = read_obj(OCTAHEDRON)
for _ in range(repeats):
    scene = covariant.Scene()
    scene.add_mesh("octahedron", vertices=vertices, indices=indices, normals=normals)
    scene.camera = {"eye": [0, side / 5, -side * 0.3], "look_at": [0, 0, side / 2],
                    "resolution": [640, 480]}
    scene.add_light({"type": "directional", "direction": [0.3, -1, 0.5]})
    start, cpu = time.perf_counter(), time.process_time()
    scene.add_instances("octahedron", matrices=matrices)
    built, built_cpu = time.perf_counter() - start, time.process_time() - cpu
    start = time.perf_counter()
    out = covariant.render(scene, spp=1)
    rendered = time.perf_counter() - start
    print(f"{count} instances: add_instances {built:.3f} s ({built_cpu:.3f} s of CPU), render 640x480 1 spp (Embree build "
          f"included) {rendered:.3f} s, {out['alpha'].mean():.0%} of the pixels hit")
