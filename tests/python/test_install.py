"""pip install . and cmake --install: the installed package works with the source and build trees
out of its reach (it finds its render module and scenes beside itself) and says its version."""

import os
import re
import shutil
import subprocess
import sys

import pytest

from conftest import SOURCE

BUILD = os.environ.get("TACKSIM_BUILD_DIR", os.path.join(SOURCE, "build"))
CHECK = ("import os, tacksim; e = tacksim.Env(tacksim.scenes_dir() + '/testbed.yaml', action='heading', "
         "render_mode='rgb_array'); e.reset(seed=0); e.step(0.785); "
         "print(e.render().shape, tacksim.__version__, tacksim.__file__, tacksim.scenes_dir(), "
         "os.environ['TACKSIM_RENDER_MODULE'])")


def cmake_version():
    text = open(os.path.join(SOURCE, "CMakeLists.txt")).read()
    return re.search(r"project\(tacksim VERSION ([0-9.]+)", text).group(1)


def clean_env():
    # nothing of the source or build trees: no PYTHONPATH, no module or plot overrides.
    return {k: v for k, v in os.environ.items()
            if k not in ("PYTHONPATH", "TACKSIM_RENDER_MODULE", "TACKSIM_PLOT", "TACKSIM_SOURCE_DIR")}


def check_installed(python, home, env):
    out = subprocess.run([python, "-c", CHECK], cwd=home, env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    shape, version, init, scenes, render = out.stdout.split(") ")[0] + ")", *out.stdout.split(") ")[1].split()
    assert shape == "(720, 960, 3)"
    assert version == cmake_version()
    for path in (init, scenes, render):
        assert path.startswith(home), path  # the installed copy, never the trees it came from


@pytest.mark.skipif(not shutil.which("cmake"), reason="no cmake")
def test_pip_installs_a_package_that_needs_neither_tree(tmp_path):
    # a copy of what pip reads, removed once installed.
    src = tmp_path / "src"
    src.mkdir()
    for f in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy(os.path.join(SOURCE, f), src / f)
    for d in ("python", "scenes"):
        shutil.copytree(os.path.join(SOURCE, d), src / d, ignore=shutil.ignore_patterns("__pycache__"))
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", str(venv)], check=True)
    env = dict(clean_env(), TACKSIM_BUILD_DIR=BUILD)  # the suite's build, not a second one
    p = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-build-isolation", "--no-index", "-q", str(src)],
                       env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    shutil.rmtree(src)
    check_installed(str(venv / "bin" / "python"), str(venv), clean_env())


def test_cmake_install_puts_the_package_under_the_prefix(tmp_path):
    prefix = tmp_path / "prefix"
    p = subprocess.run(["cmake", "--install", BUILD, "--prefix", str(prefix)], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    site = prefix / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages"
    assert (site / "tacksim" / "scenes" / "testbed.yaml").exists()
    check_installed("/usr/bin/python3", str(prefix), dict(clean_env(), PYTHONPATH=str(site)))
