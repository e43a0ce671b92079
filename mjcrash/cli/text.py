"""Text the command line prints: the one-screen summary of a run (units via units.show)."""

from __future__ import annotations

import math

from .. import __version__
from ..metrics import Metrics, OccupantInjury, VehicleMetrics3D
from ..metrics.occupant_door import DoorLoads, door_loads
from ..metrics.planar import SideDamage
from ..result import Result
from ..units import show, to_display


def _restitution(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"


def _vehicle_lines(v) -> list[str]:
    lines = [
        f"  {v.vehicle} (reference mass '{v.reference_mass}'), impact "
        f"{show(v.impact_speed, 'velocity')}",
        f"    peak deceleration {show(v.peak_deceleration, 'acceleration')} at "
        f"{show(v.peak_deceleration_time, 'time')} (CFC 60: "
        f"{show(v.peak_deceleration_cfc60, 'acceleration')} at "
        f"{show(v.peak_deceleration_cfc60_time, 'time')})",
        f"    dynamic crush     {show(v.dynamic_crush, 'length')} at "
        f"{show(v.dynamic_crush_time, 'time')}",
        f"    delta-V {show(v.delta_v, 'velocity')}"
        + (f", rebound {show(v.rebound_velocity, 'velocity')}, restitution "
           f"{_restitution(v.restitution)}" if v.rebound_velocity is not None else "")
        + f" ({v.reference_mass}); centre of mass: delta-V {show(v.delta_v_cm, 'velocity')}"
        + (f", rebound {show(v.rebound_velocity_cm, 'velocity')}"
           if v.rebound_velocity_cm is not None else ""),
        (f"    ESW {show(v.esw, 'acceleration')}, " if v.esw is not None else "    ")
        + f"OLC {show(v.olc, 'acceleration')}",
        "    separation " + (show(v.separation_time, "time") if v.separation_time is not None
                             else "not reached (still in contact at the end)"),
    ]
    if isinstance(v, VehicleMetrics3D):  # planar motion and the crush across the front
        profile = ", ".join(f"{to_display(c, 'length'):.0f}" for c in v.crush_profile)
        residual = ", ".join(f"{to_display(c, 'length'):.0f}" for c in v.residual_crush_profile)
        pdof = "-" if v.pdof is None else f"{math.degrees(v.pdof):.1f} deg"
        lines += [
            f"    delta-V along {show(v.delta_v_x, 'velocity')}, across "
            f"{show(v.delta_v_y, 'velocity')}, PDOF {pdof}",
            f"    yaw at the end {show(v.yaw_end, 'angle')}, peak yaw rate "
            f"{show(v.peak_yaw_rate, 'angular_velocity')} at {show(v.peak_yaw_rate_time, 'time')}",
            f"    crush profile (left to right) {profile} mm; residual {residual} mm",
            f"    end: x {show(v.final_x, 'position')}, y {show(v.final_y, 'position')}, "
            f"heading {show(v.final_heading, 'angle')}",
        ]
        lines += [damage_line(d) for d in v.damage]
    top = sorted(v.absorbed_energy.items(), key=lambda kv: -abs(kv[1]))
    lines.append("    absorbed " + ", ".join(f"{k} {show(e, 'energy')}" for k, e in top))
    return lines


def damage_line(d: SideDamage) -> str:
    """One damaged row of a 3D vehicle: CRASH3's C1..C6 (residual crush, mm) over the
    damage width from its first station (J211: y across the front and rear, x along a
    side), the energy-equivalent speed, the energy the row absorbed and CRASH3's energy
    of the profile, and the row's intrusion (deepest crush, fastest crush rate)."""
    profile = ", ".join(f"{to_display(c, 'length'):.0f}" for c in d.profile)
    axis = "y" if d.row in ("front", "rear") else "x"
    return (f"    damage {d.row}: C1..C6 {profile} mm over {show(d.width, 'length')} from "
            f"{axis} {show(d.start, 'position')}; EES {show(d.ees, 'velocity')}, absorbed "
            f"{show(d.absorbed, 'energy')} (CRASH3 {show(d.crash3_energy, 'energy')}); "
            f"intrusion {show(d.intrusion, 'length')} at {show(d.intrusion_time, 'time')}, "
            f"{show(d.intrusion_velocity, 'velocity')} at "
            f"{show(d.intrusion_velocity_time, 'time')}")


def occupant_lines(m: OccupantInjury) -> list[str]:
    """The injury criteria of a multibody occupant run."""
    hic = "-" if m.hic15 is None else f"{m.hic15:.0f}"
    hic36 = "-" if m.hic36 is None else f"{m.hic36:.0f}"
    lines = [
        f"  head: peak {show(m.head_peak, 'acceleration')}, HIC15 {hic}, HIC36 {hic36}",
        f"  chest: X peak {show(m.chest_peak_x, 'acceleration')}, 3 ms clip "
        f"{show(m.chest_3ms, 'acceleration')}, deflection {show(m.chest_deflection, 'length')}",
        f"  pelvis: peak {show(m.pelvis_peak, 'acceleration')}, 3 ms clip "
        f"{show(m.pelvis_3ms, 'acceleration')}",
        "  femur: " + (", ".join(f"{k} {show(v, 'force')}" for k, v in m.femur.items()) or "-"),
        "  belts: " + (", ".join(f"{k} {show(v, 'force')}" for k, v in m.belts.items()) or "-"),
        f"  excursion: head {show(m.head_excursion, 'length')}, knee "
        f"{show(m.knee_excursion, 'length')}",
    ]
    return lines


def door_lines(d: DoorLoads | None) -> list[str]:
    """The door loads of an occupant run with a door (none without)."""
    if d is None:
        return []
    forces = ", ".join(f"{k} {show(v, 'force')} at {show(d.force_times[k], 'time')}"
                       for k, v in d.forces.items())
    return [
        f"  door ({d.side}): intrusion {show(d.intrusion, 'length')}, speed "
        f"{show(d.intrusion_velocity, 'velocity')}; force {show(d.total, 'force')} ({forces})",
        f"  lateral: pelvis {show(d.pelvis_lateral, 'acceleration')} at "
        f"{show(d.pelvis_lateral_time, 'time')}, thorax "
        f"{show(d.thorax_lateral, 'acceleration')} at {show(d.thorax_lateral_time, 'time')}",
    ]


def summary_text(result: Result, m: Metrics | OccupantInjury) -> str:
    """The one-screen summary of a run (units of the field)."""
    sc = result.scenario
    lines = [f"mjcrash {__version__}  {sc.kind}  {sc.title}".rstrip(),
             f"  duration {show(sc.duration, 'duration')}, timestep {result.timestep:.3g} s, "
             f"output {sc.output_rate / 1e3:g} kHz"]
    if isinstance(m, OccupantInjury):
        return "\n".join(lines + occupant_lines(m) + door_lines(door_loads(result)))
    for v in m.vehicles:
        lines += _vehicle_lines(v)
    if m.mutual_crush is not None:
        lines.append(f"  closing {show(m.closing_speed, 'velocity')}, mutual crush "
                     f"{show(m.mutual_crush, 'length')} at {show(m.mutual_crush_time, 'time')}"
                     f", restitution {_restitution(m.relative_restitution)}")
    if m.occupant_peak_deceleration is not None:
        lines.append(f"  occupant peak {show(m.occupant_peak_deceleration, 'acceleration')} at "
                     f"{show(m.occupant_peak_time, 'time')}, excursion "
                     f"{show(m.occupant_excursion, 'length')} at "
                     f"{show(m.occupant_excursion_time, 'time')} (sled peak "
                     f"{show(m.sled_peak_deceleration, 'acceleration')})")
    lines.append(f"  energy: initial {show(m.initial_kinetic_energy, 'energy')}, absorbed "
                 f"{show(m.absorbed_energy, 'energy')}, balance error "
                 f"{100 * m.energy_balance_error:.3f} %")
    lines += [f"  WARNING: {w}" for w in getattr(m, "warnings", ())]
    lines += [f"  note: {n}" for n in getattr(m, "notes", ())]
    return "\n".join(lines)
