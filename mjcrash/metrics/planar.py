"""Metrics of a 3D Result (pure functions; SI in, SI out; angles in rad).

**Axes: SAE J211 vehicle axes** (x forward, y right, z down), as the channels of
:mod:`mjcrash.engine.reduce_planar`: a yaw angle or rate is positive when the nose
turns right; the principal direction of force PDOF is measured clockwise from the
vehicle's front (0 = a frontal impact, +90 deg from the right, -90 deg from the left,
+-180 deg from behind), the direction from which the contact impulse on the vehicle
came (atan2(-I_y, -I_x) of the impulse I of the contact forces in vehicle axes).

Per vehicle, besides every 1-D metric of :func:`mjcrash.metrics.lumped.vehicle_metrics`
(peak deceleration, dynamic crush, delta-V, rebound, ESW, absorbed energies of the
1-D elements, summed over the front cells):

* ``delta_v_x``, ``delta_v_y``: the integrals of the vehicle-axis accelerations at the
  centre of mass (negative x when slowed, positive y when pushed to the right);
  ``delta_v_resultant``: magnitude of the centre of mass's world velocity change;
  ``pdof``; ``ees``: energy-equivalent speed sqrt(2 E / m) from the energy absorbed by
  the vehicle's structure (all its laws) and its mass;
* the peak lateral acceleration, the yaw at the end and the peak yaw rate;
* ``damage``: one :class:`SideDamage` per damaged row of the outline (front, left,
  right, rear): its crush profile C1..C6 (the NHTSA/CRASH3 convention: six residual
  crushes equally spaced over the damage width, along increasing J211 station: front
  and rear rows from the vehicle's left to its right, sides from the rear to the
  front), damage width and where it starts, the deepest dynamic and residual crush,
  the energy the row absorbed, its EES, the CRASH3 energy of its profile, and its
  intrusion (the deepest cell's crush and crush rate over time: for a side, the struck
  side's intrusion, peaks and times);
* the front row's crush profile per cell (``crush_profile``: the largest crush of
  each front cell, left to right; ``residual_crush_profile``: at the end) at stations
  ``front_y`` (J211 y of the cells' centres);
* the time of separation (the first sample after contact began from which no contact
  force acts on the vehicle for 10 ms, or to the end; None if none), and the pose at
  the end.

Residual crush is CRASH3's: a cell's permanent set (``<cell>/set``, the dent its law
holds) less A/B for the side and rear rows, whose cells follow CRASH3's line from zero
force (the first A/B of their set is CRASH3's no-residual-crush zone, see
:mod:`mjcrash.model.outline`); the front cells' set as it is. A row counts as damaged when a
cell's residual crush reaches :data:`DAMAGE_THRESHOLD`. The damage width is the extent
over which the residual crush, read as straight lines between the cells' centres (and
flat to the row's ends), is at least that threshold. The CRASH3 energy is the N-point
energy of that profile over the width where it is above zero, with the row's
coefficients: the side and rear rows' own, the front row's the class front medians (an
estimate of the kind a reconstruction makes: the front's law is the 1-D model's).

``Metrics3D.warnings`` lists the crush laws that ran past their loading table's last
point (:func:`mjcrash.metrics.extension.table_warnings`) and the rows whose cells were
pulled out past their undeformed place (:func:`mjcrash.metrics.rest_stop.stop_warnings`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from ..closedform.crash3 import (
    Crash3Stiffness,
    CrushProfile,
    class_stiffness,
    energy_equivalent_speed,
    resample_profile,
)
from ..model import BarrierImpact3D, DeformableBarrier, Vehicle3D, VehicleImpact3D
from ..model.outline import ROWS
from ..result import Result
from .extension import table_warnings
from .lumped import Metrics, VehicleMetrics, vehicle_metrics
from .rest_stop import stop_warnings

__all__ = ["DAMAGE_THRESHOLD", "Metrics3D", "SideDamage", "VehicleMetrics3D", "metrics3d",
           "residual_crush", "row_stiffness", "side_damage", "vehicle_metrics3d"]

#: m, residual crush from which a row counts as damaged (and the damage width's edge)
DAMAGE_THRESHOLD = 0.01
#: s, how long the contact force must stay zero for the vehicle to count as separated
SEPARATION_HOLD = 0.010


@dataclass(frozen=True, kw_only=True)
class SideDamage:
    """The damage of one row of a vehicle's outline (m, s, m/s, J; J211 stations).

    row: "front", "left", "right" or "rear". profile: C1..C6, the residual crush (in
    CRASH3's sense, see the module docstring) at six points equally spaced over the
    damage width (m). width: the damage width (m);
    start: the J211 station of C1 (m; front/rear: y, sides: x). max_crush: the largest
    crush any cell of the row reached (m); max_residual: the largest at the end.
    absorbed: J absorbed by the row's laws. ees: sqrt(2 absorbed / vehicle mass).
    crash3_energy: J, CRASH3's N-point energy of the profile (see the module doc).
    intrusion, intrusion_time: the deepest crush of the row and when; intrusion_velocity,
    intrusion_velocity_time: the largest crush rate of the deepest cell and when.
    """

    row: str
    profile: tuple[float, ...]
    width: float
    start: float
    max_crush: float
    max_residual: float
    absorbed: float
    ees: float
    crash3_energy: float
    intrusion: float
    intrusion_time: float
    intrusion_velocity: float
    intrusion_velocity_time: float


@dataclass(frozen=True)
class VehicleMetrics3D(VehicleMetrics):
    """Metrics of one vehicle in a 3D run (m, s, m/s, m/s^2, rad, rad/s, J; J211 axes).

    Positions: ``final_x``/``final_y`` in the vehicle's initial J211 frame (m, from its
    start), ``final_px``/``final_py``/``final_heading`` in the scene frame (the inputs'
    frame: y left, counter-clockwise). See the module docstring for the rest.
    """

    delta_v_x: float = 0.0
    delta_v_y: float = 0.0
    delta_v_resultant: float = 0.0
    pdof: float | None = None
    ees: float = 0.0
    peak_lateral_acceleration: float = 0.0
    peak_lateral_acceleration_time: float = 0.0
    yaw_end: float = 0.0
    peak_yaw_rate: float = 0.0
    peak_yaw_rate_time: float = 0.0
    front_y: tuple[float, ...] = ()
    crush_profile: tuple[float, ...] = ()
    residual_crush_profile: tuple[float, ...] = ()
    max_cell_crush: float = 0.0
    damage: tuple[SideDamage, ...] = ()
    final_x: float = 0.0
    final_y: float = 0.0
    final_px: float = 0.0
    final_py: float = 0.0
    final_heading: float = 0.0

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class Metrics3D(Metrics):
    """Metrics of a 3D run. contact_energy, tyre_energy: J taken by the contacts and
    the tyres (the ledger's terms at the end); barrier_absorbed: J absorbed by the
    deformable barrier's face (None for other partners); warnings: crush laws driven
    past their loading tables (:func:`mjcrash.metrics.extension.table_warnings`) and
    cells pulled out past their places (:func:`mjcrash.metrics.rest_stop.stop_warnings`)."""

    contact_energy: float = 0.0
    tyre_energy: float = 0.0
    barrier_absorbed: float | None = None
    warnings: tuple[str, ...] = field(default_factory=tuple)


def _separation(result: Result, name: str) -> float | None:
    """The first sample, after contact began, from which no contact force acts on the
    vehicle for SEPARATION_HOLD (or to the end); None if none."""
    f = result[f"{name}/contact/force"] > 0.0
    idx = np.nonzero(f)[0]
    if len(idx) == 0:
        return None
    hold = max(1, int(round(SEPARATION_HOLD * result.scenario.output_rate)))
    n = len(f)
    csum = np.concatenate([[0], np.cumsum(f)])
    for i in range(int(idx[0]) + 1, n):
        j = min(i + hold, n)
        if csum[j] - csum[i] == 0 and (j - i == hold or j == n):
            return float(result.time[i])
    return None


def row_stiffness(veh: Vehicle3D, row: str) -> tuple[Crash3Stiffness, bool]:
    """(CRASH3 A, B of a row, whether its cells follow that line): sides and rear their
    own, the front the class front medians (its cells follow the 1-D front law)."""
    o = veh.outline
    if row == "front":
        return class_stiffness(o.vehicle_class, "front"), False
    return (o.rear_stiffness() if row == "rear" else o.side_stiffness()), True


def residual_crush(result: Result, veh: Vehicle3D, cells) -> np.ndarray:
    """[cells] m, each cell's residual crush at the end: the permanent set of its law to
    the body (``<cell>/set``), or its crush where it has none."""
    n = veh.name
    return np.array([float(result[f"{n}/{c.name}/set"][-1])
                     if f"{n}/{c.name}/set" in result.channels
                     else max(float(result[f"{n}/{c.name}/crush"][-1]), 0.0) for c in cells])


def side_damage(result: Result, veh: Vehicle3D, row: str) -> SideDamage | None:
    """The damage of one row of a vehicle's outline (None if it is not damaged)."""
    cells = veh.row(row)
    n = veh.name
    crush = np.stack([result[f"{n}/{c.name}/crush"] for c in cells], axis=1)
    stiffness, crash3 = row_stiffness(veh, row)
    offset = stiffness.a / stiffness.b if crash3 else 0.0
    residual = np.maximum(residual_crush(result, veh, cells) - offset, 0.0)
    if residual.max() < DAMAGE_THRESHOLD:
        return None
    stations = np.array([c.station for c in cells])
    order = np.argsort(stations)
    stations, residual = stations[order], residual[order]
    half = 0.5 * cells[0].width
    ys = np.concatenate([[stations[0] - half], stations, [stations[-1] + half]])
    cs = np.concatenate([[residual[0]], residual, [residual[-1]]])
    lo, hi = _extent(ys, cs, DAMAGE_THRESHOLD)
    prof = resample_profile(ys.tolist(), cs.tolist(), 6, start=lo, end=hi)
    lo3, hi3 = _extent(ys, cs, 1e-12)
    p3 = resample_profile(ys.tolist(), cs.tolist(), 6, start=lo3, end=hi3)
    energy = CrushProfile(width=p3.width, crush=p3.crush).energy(stiffness)
    absorbed = 0.0
    for key, value in result.channels.items():
        if key.startswith(f"{n}/{row}") and key.endswith("/absorbed") and \
                key[len(n) + 1 + len(row):].split("/")[0].isdigit():
            absorbed += float(value[-1])
    deepest = result[f"{n}/{row}/intrusion"]
    rate = result[f"{n}/{row}/intrusion_velocity"]
    i_d, i_r = int(np.argmax(deepest)), int(np.argmax(rate))
    return SideDamage(
        row=row, profile=tuple(float(c) for c in prof.crush), width=float(prof.width),
        start=float(prof.start), max_crush=float(crush.max()),
        max_residual=float(residual.max()), absorbed=absorbed,
        ees=energy_equivalent_speed(max(absorbed, 0.0), veh.total_mass),
        crash3_energy=float(energy), intrusion=float(deepest[i_d]),
        intrusion_time=float(result.time[i_d]), intrusion_velocity=float(rate[i_r]),
        intrusion_velocity_time=float(result.time[i_r]))


def _extent(ys: np.ndarray, cs: np.ndarray, level: float) -> tuple[float, float]:
    """Where the piecewise-linear profile (ys, cs) is at least ``level``: the lowest and
    highest crossing (m), by linear interpolation."""
    above = np.nonzero(cs >= level)[0]
    i, j = int(above[0]), int(above[-1])

    def cross(a: int, b: int) -> float:
        if cs[a] == cs[b]:
            return float(ys[b])
        return float(ys[a] + (level - cs[a]) * (ys[b] - ys[a]) / (cs[b] - cs[a]))

    lo = float(ys[0]) if i == 0 else cross(i - 1, i)
    hi = float(ys[-1]) if j == len(ys) - 1 else cross(j + 1, j)
    if hi - lo < 1e-9:  # a single point at the level: give it its cell's width
        lo, hi = float(ys[max(i - 1, 0)]), float(ys[min(j + 1, len(ys) - 1)])
    return lo, hi


def _absorbed(result: Result, veh: Vehicle3D) -> float:
    """J absorbed at the end by all of a vehicle's laws: its riders' elements, its
    cells' laws, its bumper beams and its wheels' stops."""
    n = veh.name
    front = {e.name for e in veh.front_elements()}
    keys = [f"{n}/{e.name}/absorbed" for e in veh.v.elements if e.name not in front]
    for cell in veh.cells:
        for e in veh.cell_elements(cell):
            law = e.name if cell.row == "front" else "structure"
            keys.append(f"{n}/{cell.name}/{law}/absorbed")
    keys += [k for k in result.channels
             if k.startswith(f"{n}/beam") and k.endswith("/absorbed")]
    keys += [f"{n}/{w.name}/{e.name}/absorbed" for w in veh.wheels
             for e in veh.wheel_elements(w)]
    return float(sum(result[k][-1] for k in keys))


def vehicle_metrics3d(result: Result, veh: Vehicle3D, impact_speed: float,
                      front: np.ndarray | None = None) -> VehicleMetrics3D:
    """Metrics of one vehicle of a 3D run (``front``: as in 1-D, the displacement of its
    front along its axis, m, for the dynamic crush; None: the barrier's, zero)."""
    one = vehicle_metrics(result, veh.v, impact_speed, front=front)
    n = veh.name
    t = result.time
    b = f"{n}/body"
    dvx = float(result[f"{b}/delta_v_x"][-1])
    dvy = float(result[f"{b}/delta_v_y"][-1])
    vx, vy, psi = result[f"{b}/v_x"], result[f"{b}/v_y"], result[f"{b}/heading"]

    def world(k: int) -> tuple[float, float]:  # J211 vehicle axes -> scene frame
        c, s = math.cos(psi[k]), math.sin(psi[k])
        return vx[k] * c + vy[k] * s, vx[k] * s - vy[k] * c

    (wx0, wy0), (wx1, wy1) = world(0), world(-1)
    dv_res = math.hypot(wx1 - wx0, wy1 - wy0)
    dt = np.diff(t)
    fx, fy = result[f"{n}/contact/f_x"], result[f"{n}/contact/f_y"]
    ix = float(np.sum(0.5 * (fx[1:] + fx[:-1]) * dt))
    iy = float(np.sum(0.5 * (fy[1:] + fy[:-1]) * dt))
    pdof = math.atan2(-iy, -ix) if math.hypot(ix, iy) > 0.0 else None
    ay = result[f"{b}/a_y"]
    i_ay = int(np.argmax(np.abs(ay)))
    rate = result[f"{b}/yaw_rate"]
    i_r = int(np.argmax(np.abs(rate)))
    fronts = veh.row("front")
    crush = [result[f"{n}/{c.name}/crush"] for c in fronts]
    profile = tuple(float(c.max()) for c in crush)
    everything = max(float(result[f"{n}/{r}/intrusion"].max()) for r in ROWS)
    structure = _absorbed(result, veh)
    base = {k: getattr(one, k) for k in VehicleMetrics.__dataclass_fields__}
    base["separation_time"] = _separation(result, n)  # contact-based in 3D
    damage = tuple(d for d in (side_damage(result, veh, r) for r in ROWS) if d is not None)
    return VehicleMetrics3D(
        **base,
        delta_v_x=dvx, delta_v_y=dvy, delta_v_resultant=dv_res, pdof=pdof,
        ees=energy_equivalent_speed(max(structure, 0.0), veh.total_mass),
        peak_lateral_acceleration=float(ay[i_ay]), peak_lateral_acceleration_time=float(t[i_ay]),
        yaw_end=float(result[f"{b}/yaw"][-1]), peak_yaw_rate=float(rate[i_r]),
        peak_yaw_rate_time=float(t[i_r]), front_y=tuple(c.station for c in fronts),
        crush_profile=profile,
        residual_crush_profile=tuple(float(c) for c in residual_crush(result, veh, fronts)),
        max_cell_crush=everything, damage=damage, final_x=float(result[f"{b}/x"][-1]),
        final_y=float(result[f"{b}/y"][-1]), final_px=float(result[f"{b}/px"][-1]),
        final_py=float(result[f"{b}/py"][-1]), final_heading=float(psi[-1]),
    )


def metrics3d(result: Result) -> Metrics3D:
    """All metrics of a 3D Result (see the module docstring)."""
    sc = result.scenario
    e0 = float(result["energy/kinetic"][0])
    common = dict(
        scenario=sc.kind, energy_balance_error=result.energy_error, initial_kinetic_energy=e0,
        absorbed_energy=float(result["energy/absorbed"][-1]),
        contact_energy=float(result["energy/contact"][-1]),
        tyre_energy=float(result["energy/tyres"][-1]),
        warnings=table_warnings(result) + stop_warnings(result))
    if isinstance(sc, BarrierImpact3D):
        face = (float(result["barrier/face/absorbed"][-1])
                if isinstance(sc.barrier, DeformableBarrier) else None)
        return Metrics3D(vehicles=(vehicle_metrics3d(result, sc.vehicle, sc.speed),),
                         barrier_absorbed=face, **common)  # type: ignore[arg-type]
    if isinstance(sc, VehicleImpact3D):
        vms = []
        for veh, speed in zip(sc.vehicles3d, (sc.speed_a, sc.speed_b), strict=False):
            crush = np.mean([result[f"{veh.name}/{c.name}/crush"] for c in veh.row("front")],
                            axis=0)
            front = result[f"{veh.name}/body/x"] - crush
            vms.append(vehicle_metrics3d(result, veh, speed, front=front))
        (vax, vay), (vbx, vby) = sc.velocity_a, sc.velocity_b
        return Metrics3D(vehicles=tuple(vms),
                         closing_speed=math.hypot(vax - vbx, vay - vby),
                         **common)  # type: ignore[arg-type]
    raise ValueError(f"metrics3d: {sc.kind!r} is not a 3D scenario")
