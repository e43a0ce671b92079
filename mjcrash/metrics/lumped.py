"""Crash-pulse metrics of a Result (pure functions; SI in, SI out).

Per vehicle, from its reference mass (the occupant compartment):
peak deceleration and its time (raw, and filtered CFC 60 as SAE J211 asks of vehicle
structure pulses); the occupant load criterion OLC of its velocity; dynamic crush C (largest displacement of the
reference mass toward the barrier, i.e. relative to the vehicle's front end) and its
time t_m; delta-V (impact speed minus final speed of the reference mass) and its
rebound velocity (its speed away from the barrier at the end), so that
impact speed + rebound = delta-V once it moves back; the same two of the vehicle's
centre of mass (``delta_v_cm``, ``rebound_velocity_cm``: the vehicle's momentum, what an
impulse-momentum reconstruction uses); the coefficient of restitution
e = rebound / impact speed of the reference mass (what a test's compartment
accelerometers give); ESW = V^2 / (2 C); the energy absorbed by each element. A vehicle-to-vehicle run adds the closing speed, the
mutual crush (largest approach of the two reference masses), its time and the
restitution of the relative motion (its vehicles' own restitution and ESW are None:
they are barrier-test notions). A sled test gives the occupant's peak ground-frame
deceleration, its time and the largest forward excursion relative to the sled.
Values are taken at the sample instants (times within one output sample).

Plausibility (:func:`plausibility`, ``Metrics.warnings``): results no real structure
can show. A mass whose displacement toward the barrier (or, in a vehicle-to-vehicle
run, toward its vehicle's front end) exceeds its station behind the front end has
gone through the structure in front of it (for masses with a station x > 0; sled
tests have no structure in front); a displacement beyond the vehicle's (or occupant
model's) length is impossible for any mass. (Masses are not checked
against each other: 1-D stations are along the length only, and load paths side by
side, an engine beside the rails, may pass.) ``Metrics.notes`` says what the run
changed on its own (an output rate raised for a short natural period).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from ..model import BARRIER, BarrierImpact, SledTest, Vehicle, VehicleImpact
from ..pulse import cfc_filter, cfc_filter_many, olc
from ..result import INTERFACE, Result

#: records of one length from which :func:`metrics_lumped_many` filters them together (the
#: vectorised filter pays from about ten)
MANY_FROM = 12


@dataclass(frozen=True)
class VehicleMetrics:
    """Metrics of one vehicle (SI: m, s, m/s, m/s^2, J)."""

    vehicle: str
    reference_mass: str
    impact_speed: float
    peak_deceleration: float
    peak_deceleration_time: float
    dynamic_crush: float
    dynamic_crush_time: float
    delta_v: float
    final_velocity: float
    rebound_velocity: float | None
    #: delta-V and rebound of the vehicle's centre of mass (m/s)
    delta_v_cm: float
    rebound_velocity_cm: float | None
    restitution: float | None
    esw: float | None
    separation_time: float | None
    absorbed_energy: dict[str, float] = field(default_factory=dict)
    #: peak of the reference mass's deceleration filtered SAE J211 CFC 60 (the class of
    #: vehicle structure pulses), and its time; None if the output rate is below 600 Hz
    peak_deceleration_cfc60: float | None = None
    peak_deceleration_cfc60_time: float | None = None
    #: occupant load criterion (m/s^2) of the reference mass's velocity: 65 mm free
    #: flight, then 235 mm of ideal restraint; None where the run does not complete it
    olc: float | None = None


@dataclass(frozen=True)
class Metrics:
    """Metrics of a run; ``vehicles`` in scenario order."""

    scenario: str
    vehicles: tuple[VehicleMetrics, ...]
    energy_balance_error: float  # fraction of the reference energy
    initial_kinetic_energy: float
    absorbed_energy: float
    closing_speed: float | None = None
    mutual_crush: float | None = None
    mutual_crush_time: float | None = None
    relative_restitution: float | None = None
    occupant_peak_deceleration: float | None = None
    occupant_peak_time: float | None = None
    occupant_excursion: float | None = None
    occupant_excursion_time: float | None = None
    sled_peak_deceleration: float | None = None
    #: physically impossible results of the run (see :func:`plausibility`)
    warnings: tuple[str, ...] = ()
    #: what the run changed on its own (Result.meta: an output rate raised)
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        return asdict(self)


def _separation(result: Result, vehicle: Vehicle, after: int) -> float | None:
    """First sample time after index ``after`` at which every element on the front
    end carries no force and stays so to the end; None if still in contact."""
    names = [f"{vehicle.name}/{e.name}/force" for e in vehicle.ends(BARRIER)]
    if not names:
        return None
    loaded = np.zeros(len(result.time), dtype=bool)
    for n in names:
        loaded |= np.abs(result[n]) > 0.0
    idx = np.nonzero(loaded)[0]
    if len(idx) == 0:
        return None
    last = int(idx[-1])
    if last >= len(result.time) - 1:
        return None
    return float(result.time[max(last + 1, after)])


def deceleration_channel(result: Result, vehicle: Vehicle) -> str:
    """The channel of the vehicle's reference acceleration (ground frame) its pulse
    metrics read."""
    base = f"{vehicle.name}/{vehicle.reference}"
    return f"{base}/a_abs" if f"{base}/a_abs" in result.channels else f"{base}/a"


def vehicle_metrics(result: Result, vehicle: Vehicle, impact_speed: float,
                    front: np.ndarray | None = None, *,
                    a60: np.ndarray | None = None) -> VehicleMetrics:
    """Metrics of one vehicle; ``front``: [n] displacement of its front end (m);
    ``a60``: [n] its reference acceleration already filtered CFC 60 (m/s^2; None: filter
    it here)."""
    t = result.time
    ref = vehicle.reference
    base = f"{vehicle.name}/{ref}"
    a = result[deceleration_channel(result, vehicle)]
    v = result[f"{base}/v"]
    x = result[f"{base}/x"]
    crush = x - (front if front is not None else 0.0)
    i_peak = int(np.argmax(-a))
    i_crush = int(np.argmax(crush))
    total = vehicle.total_mass
    v_cm = sum(result[f"{vehicle.name}/{m.name}/v"] * m.mass for m in vehicle.masses) / total
    rebound = max(0.0, -float(v[-1]))
    rebound_cm = max(0.0, -float(v_cm[-1]))
    c = float(crush[i_crush])
    absorbed = {e.name: float(result[f"{vehicle.name}/{e.name}/absorbed"][-1])
                for e in vehicle.elements}
    peak60 = time60 = None
    rate = result.scenario.output_rate
    if rate >= 600.0 and a60 is None:
        try:
            a60 = cfc_filter(a, rate, 60)
        except ValueError:  # a record too short for the filter's padding
            a60 = None
    if rate >= 600.0 and a60 is not None:
        j = int(np.argmax(-a60))
        peak60, time60 = float(-a60[j]), float(t[j])
    olc_value = None
    if impact_speed > 0:
        try:
            olc_value = float(olc(v, rate).value)
        except ValueError:  # the virtual occupant's 300 mm are not used up in the run
            olc_value = None
    return VehicleMetrics(
        vehicle=vehicle.name, reference_mass=ref, impact_speed=impact_speed,
        peak_deceleration=float(-a[i_peak]), peak_deceleration_time=float(t[i_peak]),
        dynamic_crush=c, dynamic_crush_time=float(t[i_crush]),
        delta_v=float(impact_speed - v[-1]), final_velocity=float(v[-1]),
        rebound_velocity=rebound, delta_v_cm=float(impact_speed - v_cm[-1]),
        rebound_velocity_cm=rebound_cm,
        restitution=rebound / impact_speed if impact_speed > 0 else None,
        esw=impact_speed ** 2 / (2.0 * c) if c > 0 and impact_speed > 0 else None,
        separation_time=_separation(result, vehicle, i_crush),
        absorbed_energy=absorbed,
        peak_deceleration_cfc60=peak60, peak_deceleration_cfc60_time=time60,
        olc=olc_value,
    )


def _front(result: Result, vehicle: Vehicle) -> np.ndarray | float:
    """[n] displacement (m) of the vehicle's front end: its interface in a
    vehicle-to-vehicle run, else the barrier's (0)."""
    name = f"{vehicle.name}/{INTERFACE}/x"
    return result[name] if name in result.channels else 0.0


def plausibility(result: Result) -> tuple[str, ...]:
    """Warnings for results no real structure can show (see the module docstring); each
    names the vehicle, the mass and the numbers (m)."""
    sc = result.scenario
    out: list[str] = []
    sled = isinstance(sc, SledTest)
    for veh in (sc.occupant,) if sled else sc.vehicles:
        front = 0.0 if sled else _front(result, veh)
        ahead = "the barrier" if isinstance(sc, BarrierImpact) else "its front end"
        for m in veh.masses:
            reach = float(np.max(result[f"{veh.name}/{m.name}/x"] - front))
            if not sled and m.x > 0.0 and reach > m.x:
                out.append(f"{veh.name}/{m.name}: moved {reach:.4g} m forward, beyond its "
                           f"station {m.x:.4g} m behind the front: through {ahead} "
                           f"(physically impossible)")
            elif reach > veh.length:
                out.append(f"{veh.name}/{m.name}: moved {reach:.4g} m forward, beyond the "
                           f"length {veh.length:.4g} m of {veh.name} (physically impossible)")
    return tuple(out)


def _vehicles(result: Result) -> tuple[Vehicle, ...]:
    """The vehicles of a 1-D Result that have pulse metrics (none for a sled test)."""
    sc = result.scenario
    if isinstance(sc, BarrierImpact):
        return (sc.vehicle,)
    if isinstance(sc, VehicleImpact):
        return tuple(sc.vehicles)
    return ()


def metrics_lumped_many(results: Sequence[Result]) -> list[Metrics]:
    """:func:`metrics_lumped` of each Result, the CFC 60 filter of the reference
    decelerations vectorised across the Results (:func:`mjcrash.pulse.cfc_filter_many`
    over those of one length and output rate): equal to the one-by-one metrics. A group
    the filter refuses (too short) is filtered one by one, as :func:`vehicle_metrics`
    does."""
    groups: dict[tuple[int, float], list[tuple[int, Vehicle]]] = {}
    for k, r in enumerate(results):
        if r.scenario.output_rate >= 600.0:
            for veh in _vehicles(r):
                groups.setdefault((len(r.time), r.scenario.output_rate), []).append((k, veh))
    filtered: list[dict[str, np.ndarray]] = [{} for _ in results]
    for (_n, rate), members in groups.items():
        if len(members) < MANY_FROM:
            continue
        signals = np.array([results[k][deceleration_channel(results[k], veh)]
                            for k, veh in members])
        try:
            a60 = cfc_filter_many(signals, rate, 60)
        except ValueError:  # too short, or not finite: vehicle_metrics says so, one by one
            continue
        for (k, veh), row in zip(members, a60, strict=True):
            filtered[k][veh.name] = row
    return [metrics_lumped(r, cfc60=f) for r, f in zip(results, filtered, strict=True)]


def metrics_lumped(result: Result, *, cfc60: Mapping[str, np.ndarray] | None = None
                   ) -> Metrics:
    """All metrics of a 1-D Result (see the module docstring); ``cfc60``: vehicle name
    -> its reference acceleration filtered CFC 60 (:func:`metrics_lumped_many`), where
    already computed."""
    cfc60 = cfc60 or {}
    sc = result.scenario
    e0 = float(result["energy/kinetic"][0])
    absorbed = float(result["energy/absorbed"][-1])
    notes = tuple(result.meta[k] for k in ("output_rate",) if k in result.meta)
    common = dict(scenario=sc.kind, energy_balance_error=result.energy_error,
                  initial_kinetic_energy=e0, absorbed_energy=absorbed,
                  warnings=plausibility(result), notes=notes)
    if isinstance(sc, BarrierImpact):
        return Metrics(vehicles=(vehicle_metrics(result, sc.vehicle, sc.speed,
                                                 a60=cfc60.get(sc.vehicle.name)),), **common)
    if isinstance(sc, VehicleImpact):
        va, vb = sc.vehicles
        # a vehicle's own restitution and ESW are barrier-test notions: in a collision
        # the relative restitution and the mutual crush below are the meaningful ones
        vms = tuple(
            replace(vehicle_metrics(result, veh, speed,
                                    front=result[f"{veh.name}/{INTERFACE}/x"],
                                    a60=cfc60.get(veh.name)),
                    restitution=None, esw=None, rebound_velocity=None, rebound_velocity_cm=None)
            for veh, speed in ((va, sc.speed_a), (vb, sc.speed_b)))
        approach = result[f"{va.name}/{va.reference}/x"] + result[f"{vb.name}/{vb.reference}/x"]
        i = int(np.argmax(approach))
        m_a, m_b = va.total_mass, vb.total_mass
        vcm_a = sum(result[f"{va.name}/{m.name}/v"] * m.mass for m in va.masses) / m_a
        vcm_b = sum(result[f"{vb.name}/{m.name}/v"] * m.mass for m in vb.masses) / m_b
        separating = -(float(vcm_a[-1]) + float(vcm_b[-1]))
        return Metrics(
            vehicles=vms, closing_speed=sc.closing_speed, mutual_crush=float(approach[i]),
            mutual_crush_time=float(result.time[i]),
            relative_restitution=max(0.0, separating) / sc.closing_speed, **common)
    if isinstance(sc, SledTest):
        occ = sc.occupant
        base = f"{occ.name}/{occ.reference}"
        a = result[f"{base}/a_abs"]
        x = result[f"{base}/x"]
        i_a = int(np.argmax(-a))
        i_x = int(np.argmax(x))
        return Metrics(
            vehicles=(),
            occupant_peak_deceleration=float(-a[i_a]), occupant_peak_time=float(result.time[i_a]),
            occupant_excursion=float(x[i_x]), occupant_excursion_time=float(result.time[i_x]),
            sled_peak_deceleration=float(np.max(-result["sled/a"])), **common)
    raise ValueError(f"metrics_lumped: {sc.kind!r} is not a 1-D scenario")
