"""pip's way into the CMake build (pyproject.toml): `pip install --no-build-isolation .` configures
and builds the module and the render module with the project's CMake (Release, no tests or
benchmarks) in build-pip/, or takes them from the build tree named by TACKSIM_BUILD_DIR (what the
test suite does), and lays out the package: the Python files, _core, libtacksim_render.so beside
it and the scenes as package data, so that the installed package finds everything relative to
itself."""

import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("TACKSIM_BUILD_DIR")
        if not build:
            build = os.path.join(HERE, "build-pip")
            subprocess.check_call(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DTACKSIM_BUILD_TESTS=OFF", "-DTACKSIM_BUILD_BENCHMARKS=OFF",
                                   f"-DPython3_EXECUTABLE={sys.executable}"])
            subprocess.check_call(["cmake", "--build", build, "-j", str(os.cpu_count() or 1),
                                   "--target", "tacksim_python", "tacksim_render"])
        built = os.path.join(build, "python", "tacksim")
        core = [f for f in os.listdir(built) if f.startswith("_core") and f.endswith(".so")]
        if len(core) != 1:
            raise RuntimeError(f"{built}: expected one _core*.so, found {core}")
        target = os.path.dirname(self.get_ext_fullpath(ext.name))
        os.makedirs(target, exist_ok=True)
        shutil.copy2(os.path.join(built, core[0]), self.get_ext_fullpath(ext.name))
        render = [os.path.join(d, "libtacksim_render.so") for d, _, files in os.walk(build)
                  if "libtacksim_render.so" in files and "CMakeFiles" not in d]
        if not render:
            raise RuntimeError(f"{build}: no libtacksim_render.so")
        shutil.copy2(render[0], target)
        scenes = os.path.join(target, "scenes")
        shutil.rmtree(scenes, ignore_errors=True)
        shutil.copytree(os.path.join(HERE, "scenes"), scenes)


# setuptools' own build and egg-info folders away from CMake's build/.
os.makedirs(os.path.join(HERE, "build-pip"), exist_ok=True)

setup(
    options={"build": {"build_base": "build-pip/setuptools"}, "egg_info": {"egg_base": "build-pip"}},
    packages=["tacksim"],
    package_dir={"tacksim": "python/tacksim"},
    ext_modules=[Extension("tacksim._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
