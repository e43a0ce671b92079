"""A 3D vehicle built against a wall and posed at its impact keyframe, for tests that
read its geoms in the vehicle frame."""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from mjcrash.engine import BuiltModel3D, build
from mjcrash.model import BarrierImpact3D, RigidWall, Vehicle3D


class RestPose(NamedTuple):
    built: BuiltModel3D
    data: mujoco.MjData
    origin: np.ndarray  # (3,) m, the body frame's origin in the world
    rot: np.ndarray  # (3, 3), the body frame's axes in the world

    def local(self, point: np.ndarray) -> np.ndarray:
        """(3,) m, a world point in the vehicle's body frame."""
        return self.rot.T @ (point - self.origin)

    def geom_axis(self, geom: int) -> np.ndarray:
        """(3,), a geom's z axis (a capsule's axis) in the vehicle's body frame."""
        return self.rot.T @ self.data.geom_xmat[geom].reshape(3, 3)[:, 2]


def at_rest(vehicle: Vehicle3D) -> RestPose:
    """The vehicle into a rigid wall at 10 m/s, forwarded at its impact keyframe."""
    built = build(BarrierImpact3D(vehicle=vehicle, speed=10.0, barrier=RigidWall()))
    m = built.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    body = built.vehicles[0].body
    return RestPose(built, d, d.xpos[body].copy(), d.xmat[body].reshape(3, 3).copy())
