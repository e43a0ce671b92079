"""One energy ledger: element forces and energies, the stability and the energy checks.

For every element: force as MuJoCo evaluated it at the start of each step (a
compensated tendon damper, :mod:`.timestep`, at the centred velocity), work
W = integral of F d(deflection) by the trapezoid rule on the power F * v at every step
(v the centred velocity), elastic energy from the law's state, absorbed = W - elastic
for dissipative elements (zero for purely elastic ones).

The balance starts from the exact initial energy E0 (1/2 m v0^2 of every mass from its
initial speed, plus the elastic energy of the initial state):
balance = E0 + external work - (kinetic + elastic + absorbed). It measures how far the
run's own accounting fails to close. A run that closes its accounting can still be off:
a damper evaluated at the start of the step acts on a velocity half a step old, and the
energy that lag moves between the damper and the motion is booked on both sides alike.
:func:`damper_lag` computes it, L = integral of c (v_n - vbar) vbar dt over the steps
the damper acts; the reported error is max over the steps of |balance| + |L|, as a
fraction of the reference energy. Beyond the tolerance the run fails with what to
change.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .. import laws
from ..errors import SimulationError
from .record import Steps
from .slots import Built, ElementSlot

#: the largest |balance| a run may have, as a fraction of its reference energy
ENERGY_TOLERANCE = 0.005
#: the laws whose loading damper c (params[4]) acts while loading beyond the largest
#: crush (x - gap >= d_m, rate > 0): crush, contact and the held crush of 3D cells
LOADING_DAMPED = (laws.CRUSH, laws.CONTACT, laws.HELD_CRUSH)


def trapezoid_cumulative(power: np.ndarray, h: float) -> np.ndarray:
    """[..., n] integral of power [..., n] sampled every h along its last axis, from 0
    (trapezoid rule)."""
    out = np.zeros(np.shape(power))
    out[..., 1:] = np.cumsum(0.5 * h * (power[..., 1:] + power[..., :-1]), axis=-1)
    return out


def columns_as_rows(a: np.ndarray, columns: Sequence[int], *, chunk: int = 128
                    ) -> np.ndarray:
    """[L, n] the given columns of a [n, m] record, each as a contiguous row (copied
    ``chunk`` records at a time, so that each chunk is read from cache)."""
    columns = np.asarray(columns, dtype=np.intp)
    out = np.empty((len(columns), len(a)))
    for k in range(0, len(a), chunk):
        out[:, k:k + chunk] = np.take(a[k:k + chunk], columns, axis=1).T
    return out


class TendonRates:
    """The sparse terms of L tendons' rates coef_j @ v (a tendon spans a dof or two).

    dofs: [k] the dofs they span; at, cf: [K, L] the row of ``dofs`` and the coefficient
    of each row's K terms, in the order of its dofs (a row with fewer terms adds
    0 * v[:, dofs[0]], which changes nothing)."""

    def __init__(self, coefs: Sequence[np.ndarray]) -> None:
        c = np.array(coefs, dtype=float).reshape(len(coefs), -1) if len(coefs) else \
            np.zeros((0, 0))
        row, dof = np.nonzero(c)  # by row, then by dof
        term = np.arange(len(row)) - np.searchsorted(row, row)  # k-th term of its row
        width = int(term.max()) + 1 if len(term) else 0
        self.dofs = np.unique(np.concatenate([np.zeros(1, np.intp), dof]))
        self.at = np.zeros((width, len(coefs)), dtype=np.intp)
        self.cf = np.zeros((width, len(coefs)))
        self.at[term, row] = np.searchsorted(self.dofs, dof)
        self.cf[term, row] = c[row, dof]

    def of(self, vt: np.ndarray, rows: slice | np.ndarray = slice(None)) -> np.ndarray:
        """[L', n] the rates of the tendons ``rows`` from vt [k, n], the velocities of
        ``dofs`` as rows: each the sum, from zero, of its terms coef[d] * v[d]."""
        at, cf = self.at[:, rows], self.cf[:, rows]
        out = np.zeros((at.shape[1], vt.shape[1]))
        for k in range(len(at)):
            out += vt[at[k]] * cf[k][:, None]
        return out


def tendon_rates(coefs: Sequence[np.ndarray], v: np.ndarray) -> np.ndarray:
    """[L, n] the rates coef_j @ v[k] (m/s) of L tendons (coefficients [nv] each) at the
    velocities v [n, nv], summed term by term (:class:`TendonRates`)."""
    terms = TendonRates(coefs)
    return terms.of(columns_as_rows(v, terms.dofs))


def element_force(slot: ElementSlot, steps: Steps, vbar: np.ndarray | None = None
                  ) -> np.ndarray:
    """[N+1] force of an element (N, >= 0 resists engagement) at the start of each step.

    vbar: [N+1, nv] centred velocities, given where the tendon's damper is compensated
    by its armature (:func:`.timestep.compensate_dampers`): the damper then acts on
    them; else it acts on the velocity each step starts with."""
    if slot.actuator >= 0:
        return -steps.actuator_force[:, slot.actuator]
    x = steps.ten_length[:, slot.tendon]
    v = (steps.qvel[: len(x)] if vbar is None else vbar) @ slot.coef
    lo, hi = slot.deadband
    spring = slot.stiffness * (np.where(x > hi, x - hi, 0.0) + np.where(x < lo, x - lo, 0.0))
    return spring + slot.damping * v


def element_elastic(slot: ElementSlot, x: np.ndarray, state: np.ndarray) -> np.ndarray:
    """Recoverable energy (J) of an element at deflections x [n] with law states
    ``state``: [n, NSTATE] (or [n], the first state only, for one-state laws)."""
    if slot.params is not None:
        state = np.asarray(state)
        if int(slot.params[0]) == laws.SERIES_SOLID:
            return laws.series_elastic_energy(slot.params, x, state[:, 0], state[:, 1])
        return laws.elastic_energy(slot.params, x, state[:, 0] if state.ndim == 2 else state)
    lo, hi = slot.deadband
    excess = np.where(x > hi, x - hi, 0.0) + np.where(x < lo, x - lo, 0.0)
    return 0.5 * slot.stiffness * excess ** 2


def beam_force(slot: ElementSlot, steps: Steps) -> tuple[np.ndarray, np.ndarray]:
    """(force N, excess m) [N+1] of a bumper-beam tendon: spring outside its plastic range."""
    x = steps.ten_length[:, slot.tendon]
    if slot.plastic_adr >= 0 and steps.plastic is not None:
        lo = steps.plastic[:, slot.plastic_adr]
        hi = steps.plastic[:, slot.plastic_adr + 1]
    else:
        lo = hi = np.zeros_like(x)
    excess = np.where(x > hi, x - hi, 0.0) + np.where(x < lo, x - lo, 0.0)
    v = steps.qvel[: len(x)] @ slot.coef
    return slot.stiffness * excess + slot.damping * v, excess


def law_state(slot: ElementSlot, steps: Steps) -> np.ndarray:
    """[N+1, NSTATE] the law states of a plugin element (zeros for tendon elements)."""
    if slot.state_adr >= 0:
        return steps.plugin_state[:, slot.state_adr:slot.state_adr + laws.NSTATE]
    return np.zeros((len(steps.ten_length), laws.NSTATE))


@dataclass(frozen=True)
class ElementTerms:
    """One element's ledger over the steps [N+1]: deflection (m), force (N), elastic
    and absorbed energy (J)."""

    deflection: np.ndarray
    force: np.ndarray
    elastic: np.ndarray
    absorbed: np.ndarray


def element_terms(slot: ElementSlot, steps: Steps, vbar: np.ndarray, h: float, *,
                  compensated: bool = False) -> ElementTerms:
    """The ledger of a tendon-borne element (beam, plugin law or plain tendon) from the
    recorded steps and the centred velocities vbar [N+1, nv]; ``compensated``: its
    tendon damper acts on vbar (see :func:`element_force`)."""
    x = steps.ten_length[:, slot.tendon]
    if slot.beam:
        f, excess = beam_force(slot, steps)
        elastic = 0.5 * slot.stiffness * excess ** 2
    else:
        f = element_force(slot, steps, vbar if compensated else None)
        elastic = element_elastic(slot, x, law_state(slot, steps))
    work = trapezoid_cumulative(f * (vbar @ slot.coef), h)
    absorbed = work - elastic if slot.dissipative else np.zeros_like(work)
    return ElementTerms(deflection=x, force=f, elastic=elastic, absorbed=absorbed)


def damper_lag(slot: ElementSlot, steps: Steps, vbar: np.ndarray, h: float, *,
               compensated: bool = False) -> np.ndarray:
    """[N+1] the signed work (J) of the half-step lag of the element's start-of-step
    damper: integral of c (v_n - vbar) vbar dt (v_n the deflection rate each step starts
    with, vbar the centred one) over the steps the damper acts. Zero for compensated
    tendon dampers and for laws without a damper (springs, Maxwell and standard solids,
    whose inner nodes are integrated exactly, belts, beams)."""
    x = steps.ten_length[:, slot.tendon]
    kind = None if slot.params is None else int(slot.params[0])
    if kind == laws.KELVIN_CONTACT:
        c = float(slot.params[2])
    elif kind in LOADING_DAMPED:
        c = float(slot.params[4])
    elif kind is None and not (compensated or slot.beam):
        c = slot.damping
    else:
        c = 0.0
    if c == 0.0:  # no damper: nothing to integrate (the common case, kept cheap)
        return np.zeros(len(x))
    v_start = steps.qvel[: len(x)] @ slot.coef
    v_mid = vbar @ slot.coef
    if kind in LOADING_DAMPED:
        return loading_lag(c, x - slot.params[3], law_state(slot, steps)[:, 0], v_start,
                           v_mid, h)
    power = c * (v_start - v_mid) * v_mid
    if kind == laws.KELVIN_CONTACT:
        power = np.where(element_force(slot, steps) > 0.0, power, 0.0)
    return trapezoid_cumulative(power, h)


def loading_lag(c: float | np.ndarray, beyond: np.ndarray, dm: np.ndarray,
                v_start: np.ndarray, v_mid: np.ndarray, h: float) -> np.ndarray:
    """[..., N+1] :func:`damper_lag` (J) of loading-damped laws (``LOADING_DAMPED``)
    from their rows [..., N+1]: deflection beyond the gap ``beyond`` (m), largest crush
    dm (m), start-of-step and centred rates (m/s); c (N s/m): scalar or [..., 1]."""
    power = c * (v_start - v_mid) * v_mid
    acts = (beyond >= np.maximum(dm, 0.0)) & (v_start > 0.0)
    return trapezoid_cumulative(np.where(acts, power, 0.0), h)


def check_stable(built: Built, steps: Steps) -> None:
    """Raise SimulationError, with what to change, for a non-finite state or a MuJoCo
    warning during the run."""
    finite = np.isfinite(steps.qvel).all(axis=1)
    if np.isfinite(steps.qpos).all() and finite.all() and not (
            steps.warnings.size and steps.warnings.any()):
        return
    h = built.timestep
    bad = int(np.argmax(~finite)) if not finite.all() else built.nsteps
    warned = f" {steps.warnings.tolist()}" if steps.warnings.any() else ""
    raise SimulationError(
        f"{built.scenario.kind}: the simulation went unstable (non-finite state or MuJoCo "
        f"warning{warned} near t = {bad * h:.6g} s with timestep {h:.3g} s); reduce the "
        f"timestep or check the stiffness and mass values (omega_max = "
        f"{built.omega_max:.4g} rad/s)")


def check_energy(kind: str, balance: np.ndarray, reference: float, h: float,
                 omega_max: float, tolerance: float, *, what: str,
                 detail: Callable[[int], str] | None = None) -> float:
    """The largest |balance| [N+1] (J) as a fraction of ``reference`` (J); raises
    SimulationError, saying where and what to change, above ``tolerance``. (The 1-D
    reducer passes |balance| + |damper lag|, see the module docstring.)

    what: names the reference energy; detail(k): the ledger terms at step k, if given.
    """
    error = float(np.max(np.abs(balance)) / reference) if reference > 0 else 0.0
    if error > tolerance:
        k = int(np.argmax(np.abs(balance)))
        terms = f": {detail(k)}" if detail is not None else ""
        raise SimulationError(
            f"{kind}: energy balance error {100 * error:.3g} % of {what} {reference:.6g} J "
            f"(at t = {k * h:.6g} s{terms}) exceeds {100 * tolerance:g} %; reduce the "
            f"timestep (now {h:.3g} s, h*omega_max = {h * omega_max:.3g}), or look for an "
            f"element far stiffer, or a mass far lighter, than the rest")
    return error
