# `cmake --install` puts the package where python3 finds it for the prefix: for a scratch prefix,
# PREFIX/lib/python3.X/dist-packages on PYTHONPATH imports the installed copy, not the build's.
import os
import subprocess
import sys

import pytest

BUILD = os.environ.get("COVARIANT_BUILD_DIR")
CMAKE = os.environ.get("COVARIANT_CMAKE", "cmake")


@pytest.mark.skipif(not BUILD, reason="COVARIANT_BUILD_DIR (the build tree) is not set")
def test_the_installed_package_imports_and_renders(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run([CMAKE, "--install", BUILD, "--prefix", str(prefix)], check=True,
                   capture_output=True, timeout=300)
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    packages = prefix / "lib" / version / "dist-packages"
    assert sorted(p.name.split(".")[0] for p in (packages / "covariant").iterdir()) == \
        ["__init__", "__init__", "_covariant", "py"]
    script = ("import covariant, numpy as np\n"
              "s = covariant.Scene()\n"
              "s.add_mesh('t', vertices=np.eye(3), indices=np.array([[0, 1, 2]]))\n"
              "s.add_instances('t', matrices=np.eye(3, 4)[None])\n"
              "s.camera = {'eye': [3, 3, 3], 'look_at': [0.3, 0.3, 0.3], 'resolution': [8, 8]}\n"
              "print(covariant.__file__, covariant.render(s, spp=1)['alpha'].max())\n")
    environment = {**os.environ, "PYTHONPATH": str(packages)}
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            env=environment, cwd=tmp_path, timeout=120)
    assert result.returncode == 0, result.stderr
    path, alpha = result.stdout.split()
    assert path.startswith(str(packages)) and float(alpha) == 1.0
