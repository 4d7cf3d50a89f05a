"""Builds the `choreo` Python module with CMake (python/, docs/python.md) for pip.

The module is the CMake target choreo_python. Without CHOREO_BUILD_DIR, a new tree under
build/pip is configured (module and libraries only: no tests, no benchmarks) and built; with
CHOREO_BUILD_DIR naming an existing CMake build tree, that tree's module is built and taken as
it is configured. CMAKE_BUILD_PARALLEL_LEVEL sets the compile jobs (default: all cores).
"""
import glob
import os
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = pathlib.Path(__file__).parent.resolve()


def project_version():
    text = (SOURCE / "CMakeLists.txt").read_text()
    return re.search(r"project\(choreo VERSION ([0-9.]+)", text).group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        given = os.environ.get("CHOREO_BUILD_DIR")
        build = pathlib.Path(given).resolve() if given else SOURCE / "build" / "pip"
        if not (build / "CMakeCache.txt").exists():
            if given:
                raise RuntimeError(f"CHOREO_BUILD_DIR={given} is not a configured CMake build tree")
            subprocess.run(["cmake", "-S", str(SOURCE), "-B", str(build),
                            "-DCMAKE_BUILD_TYPE=Release", "-DCHOREO_PYTHON=ON",
                            "-DCHOREO_BUILD_TESTS=OFF", "-DCHOREO_BUILD_BENCH=OFF",
                            f"-DPython3_EXECUTABLE={sys.executable}"], check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build), "--target", "choreo_python", "-j", jobs],
                       check=True)
        built = glob.glob(str(build / "python" / "choreo*.so"))
        if len(built) != 1:
            raise RuntimeError(f"expected one choreo*.so in {build / 'python'}, found {built}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(version=project_version(), ext_modules=[CMakeExtension("choreo")],
      cmdclass={"build_ext": CMakeBuild}, zip_safe=False)
