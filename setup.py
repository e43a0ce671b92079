"""Builds the crush-actuator engine plugin against the mujoco wheel's C API.

The library is a plain shared object (no Python module init): mjcrash loads it with
``mujoco.mj_loadPluginLibrary``. It links to ``libmujoco.so.4.0.1`` by SONAME, which
the running process has already loaded through ``import mujoco``.
"""

import os

import mujoco
from setuptools import Extension, setup

MUJOCO_DIR = os.path.dirname(mujoco.__file__)
LIBMUJOCO = os.path.join(MUJOCO_DIR, f"libmujoco.so.{mujoco.__version__}")

setup(
    ext_modules=[
        Extension(
            "mjcrash._elements",
            sources=["mjcrash/plugin/elements.c"],
            include_dirs=[os.path.join(MUJOCO_DIR, "include")],
            extra_compile_args=["-O2", "-std=c11", "-ffp-contract=off", "-Wall", "-Wextra", "-Wno-unused-parameter", "-Werror"],
            extra_link_args=[LIBMUJOCO, "-Wl,-rpath,$ORIGIN/../mujoco"],
        )
    ]
)
