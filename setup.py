"""Builds the extension lt3b._lt3b with the project's CMake (python/CMakeLists.txt), so that the
wheel holds the very module `cmake --build build` puts in build/python. Nothing is downloaded:
CMake finds the Debian packages scripts/bootstrap installs.

LT3B_BUILD_JOBS sets the parallel build jobs (default: all cores).
"""

import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE_DIR = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
        build_dir.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            ["cmake", "-S", str(SOURCE_DIR), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
             "-DLT3B_BUILD_TESTS=OFF", "-DLT3B_BUILD_BENCH=OFF", "-DLT3B_BUILD_PYTHON=ON",
             f"-DPython3_EXECUTABLE={sys.executable}"],
            check=True)
        jobs = os.environ.get("LT3B_BUILD_JOBS", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "lt3b_python",
                        "--parallel", jobs], check=True)
        built = next((build_dir / "python" / "lt3b").glob("_lt3b*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


setup(ext_modules=[Extension("lt3b._lt3b", sources=[])], cmdclass={"build_ext": CMakeBuild})
