"""`pip install --no-build-isolation .` (pyproject.toml, setup.py): the packaging path, on the
module of this build tree (CHOREO_BUILD_DIR), into a target folder, without a network. (A fresh
build from the source tree takes the same path after configuring build/pip, which takes minutes.)
"""
import os
import pathlib
import shutil
import subprocess
import sys

import choreo

REPO = pathlib.Path(__file__).resolve().parents[2]


def test_pip_installs_an_importable_module(tmp_path):
    build = pathlib.Path(choreo.__file__).resolve().parents[1]  # build/python/choreo*.so
    assert (build / "CMakeCache.txt").exists(), build
    # A copy of the packaging files, so setuptools' build/ and egg-info stay out of the tree.
    source = tmp_path / "source"
    for name in ("pyproject.toml", "setup.py", "CMakeLists.txt", "docs/python.md"):
        (source / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO / name, source / name)
    target = tmp_path / "site"
    env = dict(os.environ, CHOREO_BUILD_DIR=str(build), PIP_NO_INDEX="1")
    env.pop("PYTHONPATH", None)
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation",
                           "--no-deps", "--no-index", "--target", str(target), str(source)],
                          env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    installed = list(target.glob("choreo*.so"))
    assert len(installed) == 1, list(target.iterdir())
    check = subprocess.run(
        [sys.executable, "-c",
         "import choreo, numpy as np; "
         "f, b = choreo.music_features(np.zeros(30720, np.float32), sr=30720); "
         "print(choreo.__file__, choreo.__version__, f.shape)"],
        env=dict(env, PYTHONPATH=str(target)), capture_output=True, text=True, timeout=60)
    assert check.returncode == 0, check.stderr
    path, version, shape = check.stdout.split(maxsplit=2)
    assert pathlib.Path(path).parent == target and version == choreo.__version__
    assert shape.strip() == "(61, 34)"
