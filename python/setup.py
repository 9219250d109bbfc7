# SPDX-License-Identifier: MIT
"""The extension is built by the project's own CMake build (the one that
builds the command line), as a static library linked into _wardtone, so the
installed package needs no libwardtone beside it. Extra CMake arguments can
be given in the environment variable CMAKE_ARGS (for example
-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)."""

import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = Path(__file__).resolve().parent.parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = Path(self.build_temp).resolve() / "cmake"
        configure = ["cmake", "-S", str(SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     "-DBUILD_SHARED_LIBS=OFF", "-DCMAKE_POSITION_INDEPENDENT_CODE=ON", "-DWARDTONE_PYTHON=ON",
                     "-DWARDTONE_BUILD_TESTS=OFF", "-DWARDTONE_BUILD_TOOLS=OFF", "-DWARDTONE_BUILD_BENCH=OFF",
                     f"-DPython_EXECUTABLE={sys.executable}", *shlex.split(os.environ.get("CMAKE_ARGS", ""))]
        subprocess.check_call(configure)
        subprocess.check_call(["cmake", "--build", str(build), "--target", "_wardtone", "-j", str(os.cpu_count() or 1)])
        built = next((build / "python" / "wardtone").glob("_wardtone*"))
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(ext_modules=[Extension("wardtone._wardtone", sources=[])], cmdclass={"build_ext": CMakeBuild})
