"""Check: which 3D contact scenes MJWarp runs as MuJoCo does (for the Warp engine).

Run from the repository root (one to three minutes a scene on the CPU; ``--device cuda``
on a GPU; ``--scenes`` for some of them)::

    python analysis/warp_3d_check.py [--device cpu] [--every 50] [--scenes NAME ...]

Every built-in 3D scene is converted as the Warp engine converts 1-D models (the crush
laws as USER actuators and Warp kernels, :func:`mjcrash.engine.warp.user_model` with
``constraints=True``) and stepped in MJWarp (float32, one world) beside MuJoCo's C
engine (float64, the C plugin) for the scene's whole duration, twice: as built
(the cells' capsules against the partner's by contype/conaffinity, condim 3 with the
scene's friction), and with every geom made frictionless (condim 1) in both engines.
Printed per scene: the largest difference of each vehicle's planar pose (x, y, yaw)
over the run, as a percentage of that coordinate's range in the C run, and the largest
over the other coordinates (cells, riders, barrier face strips). Writes
``analysis/report/warp_3d_check.md``.
"""

from __future__ import annotations

import argparse
import datetime
from pathlib import Path

import mujoco
import numpy as np

from mjcrash import scenes
from mjcrash.engine import build, nsteps
from mjcrash.engine.warp import Worlds, init, user_model
from mjcrash.model import SCENARIO_TYPES_3D

REPORT = Path(__file__).resolve().parent / "report" / "warp_3d_check.md"
TOLERANCE = 1.0  # %, of a coordinate's range, for "agrees"


def c_run(model: mujoco.MjModel, nstep: int, every: int) -> tuple[np.ndarray, int, int]:
    """qpos every ``every`` steps of the C engine, and the largest ncon and nefc."""
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    out, ncon, nefc = [], 0, 0
    for k in range(nstep):
        mujoco.mj_step(model, d)
        ncon, nefc = max(ncon, d.ncon), max(nefc, d.nefc)
        if (k + 1) % every == 0:
            out.append(d.qpos.copy())
    return np.array(out), ncon, nefc


def warp_run(user, nstep: int, every: int, ncon: int, nefc: int, device: str) -> np.ndarray:
    worlds = Worlds([user], device=device, record=False,
                    contacts=(max(4 * ncon, 16), max(4 * nefc, 64)))
    worlds.prepare(every, record=False)
    out = []
    for _ in range(nstep // every):
        worlds.advance(every)
        out.append(worlds.data.qpos.numpy()[0].astype(float))
    if int(worlds.data.overflow.numpy()[0]):
        raise RuntimeError("MJWarp reported an overflow (contacts, constraint rows or qacc)")
    return np.array(out)


def compare(name: str, frictionless: bool, device: str, every: int) -> dict:
    built = build(scenes.load(name))
    user = user_model(built, constraints=True)
    c_model = built.model
    if frictionless:  # every geom (contype/conaffinity contact) and pair, if any
        for m in (c_model, user.model):
            m.geom_condim[:] = 1
            m.pair_dim[:] = 1
    n = nsteps(built) + 1
    ref, ncon, nefc = c_run(c_model, n, every)
    got = warp_run(user, n, every, ncon, nefc, device)
    span = np.maximum(ref.max(axis=0) - ref.min(axis=0), 1e-3)
    dev = 100 * np.abs(got - ref).max(axis=0) / span
    pose, other = {}, 0.0
    names = [mujoco.mj_id2name(c_model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(c_model.njnt)]
    for j, jname in enumerate(names):
        adr = int(c_model.jnt_qposadr[j])
        veh, _, coord = (jname or "").rpartition("/")
        if coord in ("x", "y", "yaw") and "/" not in veh:
            pose[f"{veh} {coord}"] = float(dev[adr])
        else:
            other = max(other, float(dev[adr]))
    return {"scene": name, "frictionless": frictionless, "pose": pose, "other": other,
            "ncon": ncon, "nefc": nefc, "steps": n}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--every", type=int, default=50, help="steps between compared samples")
    ap.add_argument("--scenes", nargs="*", default=None)
    args = ap.parse_args()
    device = init(args.device)
    names = args.scenes or [n for n in scenes.names()
                            if isinstance(scenes.load(n), tuple(SCENARIO_TYPES_3D.values()))]
    lines = [f"# MJWarp against MuJoCo on the 3D contact scenes ({datetime.date.today()})", "",
             f"`python analysis/warp_3d_check.py --device {args.device}"
             + (f" --scenes {' '.join(args.scenes)}" if args.scenes else "")
             + "`: largest difference "
             "over the run, % of the C run's range of that coordinate (MJWarp float32 "
             f"on {device}, MuJoCo C float64).", "",
             "| scene | contact | max ncon / nefc | vehicle pose x, y, yaw (%) | "
             "other coordinates (%) | agrees (pose within 1 %) |",
             "|---|---|---|---|---|---|"]
    for name in names:
        for frictionless in (False, True):
            r = compare(name, frictionless, device, args.every)
            pose = ", ".join(f"{k} {v:.2f}" for k, v in r["pose"].items())
            ok = max(r["pose"].values()) <= TOLERANCE
            line = (f"| {name} | {'frictionless (condim 1)' if frictionless else 'as built'} | "
                    f"{r['ncon']} / {r['nefc']} | {pose} | {r['other']:.1f} | "
                    f"{'yes' if ok else 'no'} |")
            lines.append(line)
            print(line, flush=True)
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    REPORT.write_text("\n".join(lines) + "\n")
    print(f"written {REPORT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
