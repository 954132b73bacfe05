"""Builds the egompc Python module with CMake for `pip install .` (pyproject.toml has the metadata).

The module is CMake's own `_egompc` target, so pip and `cmake --build` make the same file. The
CMake build folder is build/pip, or EGOMPC_CMAKE_BUILD_DIR (an existing release build is reused,
and only what changed is rebuilt). Nothing is downloaded: CMake finds Debian's pybind11, Eigen,
nlohmann-json and the rest, as the C++ build does.
"""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("EGOMPC_CMAKE_BUILD_DIR", os.path.join(HERE, "build", "pip"))
        os.makedirs(build, exist_ok=True)
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.run(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DEGOMPC_BUILD_TESTS=OFF",
                            f"-DPython3_EXECUTABLE={sys.executable}"], check=True)
        jobs = str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", build, "--target", "_egompc", "-j", jobs], check=True)
        built = os.path.join(build, "python", "egompc")
        module = next(f for f in os.listdir(built) if f.startswith("_egompc") and f.endswith(".so"))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(built, module), target)


setup(ext_modules=[CMakeExtension("egompc._egompc")], cmdclass={"build_ext": CMakeBuild})
