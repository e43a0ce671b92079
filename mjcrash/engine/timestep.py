"""The timestep rule: one place for the model's rates and the integration step.

The integrator is MuJoCo's semi-implicit Euler with every force evaluated at the start
of the step (``eulerdamp`` off): ``v+ = v + h M^-1 f(x, v)``, ``x+ = x + h v+``. Read
with positions at the steps and velocities at the half steps (``qvel`` of step n is
v(t_n - h/2)), it is the leapfrog, and its errors are:

* springs (position forces): second order; the frequency of a mode comes out
  (h omega)^2 / 24 high, 0.04 % at h omega = 0.1;
* a damper whose force is evaluated at the start of the step acts on a velocity half a
  step old: c v(t - h/2) = c v - (h c / 2) a. That is a mass defect M -> M - h C / 2, a
  first-order error of h r / 2 in the kinematics (r = c / m, the damping rate); a
  damper force that starts with a jump (an impact on a damper) adds another h r / 2.
  Measured on a Kelvin barrier impact: the crush comes out h r short (0.77..0.99 h r).

So there are three rates, and three rules:

* omega, the highest natural frequency (K x = omega^2 M x): h * omega <= H_OMEGA_MAX.
* rate, the highest damping rate of the *compensated* dampers (C x = r M x over the
  plain tendon dampers of the 1-D family that act on one mass, anchored to the
  barrier or the sled; :func:`is_compensated`): their tendons carry an armature h c / 2
  (:func:`compensate_dampers`), which cancels the mass defect exactly, so the damper
  acts on the centred velocity (the trapezoidal rule, second order, A-stable); the
  builder starts the run with a half kick (qvel = v0 - h a0 / 2), which removes the
  jump error at t = 0. Rule: h * rate <= H_OMEGA_MAX (error about (h r)^2 / 4 <= 0.25 %).
* explicit, the highest damping rate of dampers evaluated at the start of the step
  (plugin laws whose damping switches: contact Kelvin, crush loading damping; dampers
  between two masses; in the 3D family every damper, tyres included): first order, so
  h * explicit <= H_RATE_EXPLICIT (h r / 2 <= 0.25 %) in the 1-D family. The 3D family
  holds h * explicit <= H_RATE_EXPLICIT_PLANAR (0.05, still 40 times inside the
  explicit damper's stability bound h r < 2): its fastest damping rates are the crush
  laws' loading dampers on the light outline cells (a few kg each), whose lag moves a
  few parts in 1e5 of the energy (measured: 16 J of 242 kJ in small_overlap_64kph at
  h = 1e-4 s; delta-V within 0.5 % and crush within 0.1 % of the run at the 1-D rule's
  h = 1.4e-5 s, seven times more steps). The 3D ledger measures that lag
  (``energy/lag``) and counts it in the run's energy error, so a model for which the
  looser rule is not enough fails its energy check instead of passing silently.

The step is the largest one dividing the output period that keeps all three; a user's
timestep that breaks a rule is refused with the value needed.

Output rate: a model whose shortest natural period 2 pi / omega spans fewer than
:data:`SAMPLES_PER_PERIOD` output samples is run at the smallest whole multiple of its
output rate that gives it that many (:func:`output_rate_for`): every requested sample
is still a sample, and a pulse the requested rate could not see (a peak between two
samples) is resolved to within 1 - cos(pi / 10) = 4.9 %. Raised rather than refused: the
requested rate is a floor on what the user sees, the fix costs only channel length
(the integration step is already shorter), and the run records what it did.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace

import numpy as np

from ..model import Scenario
from .spec import PendingElement, tendon_law

#: h * omega (highest natural frequency) and h * rate (compensated dampers) must not
#: exceed this: 0.04 % frequency error, about 0.25 % from trapezoidal damping
H_OMEGA_MAX = 0.1
#: h * rate of dampers evaluated at the start of the step must not exceed this: their
#: first-order error h r / 2 stays at 0.25 %
H_RATE_EXPLICIT = 0.005
#: the 3D family's h * rate for its (all explicit) dampers (see the module docstring)
H_RATE_EXPLICIT_PLANAR = 0.05
#: the fewest output samples in the model's shortest natural period
SAMPLES_PER_PERIOD = 10


@dataclass(frozen=True)
class Rates:
    """The rates (1/s) the timestep is chosen for.

    omega: rad/s, highest natural frequency of the undamped model. rate: highest damping
    rate of the compensated (trapezoidal) dampers. explicit: highest damping rate of the
    dampers evaluated at the start of the step.
    """

    omega: float
    rate: float = 0.0
    explicit: float = 0.0
    #: the largest h * explicit (H_RATE_EXPLICIT; the 3D family H_RATE_EXPLICIT_PLANAR)
    explicit_limit: float = H_RATE_EXPLICIT

    @property
    def omega_max(self) -> float:
        """rad/s, the highest of the three rates (the number a Result reports)."""
        return max(self.omega, self.rate, self.explicit)

    def limits(self) -> list[tuple[float, str]]:
        """(largest step s, the rule it comes from) for each rate that is not zero."""
        out = []
        if self.omega > 0:
            out.append((H_OMEGA_MAX / self.omega,
                        (f"h * omega_max <= {H_OMEGA_MAX} for the model's highest natural "
                         f"frequency omega = {self.omega:.6g} rad/s")))
        if self.rate > 0:
            out.append((H_OMEGA_MAX / self.rate,
                        (f"h * r <= {H_OMEGA_MAX} for the highest damping rate of its "
                         f"dampers r = {self.rate:.6g} 1/s")))
        if self.explicit > 0:
            out.append((self.explicit_limit / self.explicit,
                        (f"h * r <= {self.explicit_limit} for the highest damping rate of its "
                         f"dampers evaluated at the start of the step (contact or "
                         f"loading dampers) r = {self.explicit:.6g} 1/s")))
        return out

    @property
    def h_max(self) -> float:
        """s, the largest step all rules allow."""
        return min(h for h, _ in self.limits())


def is_compensated(p: PendingElement) -> bool:
    """True for a plain tendon damper on a single dof (an element anchored to the barrier
    or the sled): its damper is compensated by an armature (the 1-D family), so it counts
    in ``Rates.rate``; other dampers count as explicit.

    A tendon over two dofs would need the armature's coupling term too; MuJoCo 4.0.1
    adds a tendon armature to the diagonal of the mass matrix only where the dofs lie
    in different kinematic trees (every 1-D mass is its own tree), so those dampers
    stay explicit."""
    return (not p.is_plugin and p.beam is None and p.element is not None
            and p.law_damping > 0.0 and len(p.coefs) == 1)


def law_matrices(pending: Iterable[PendingElement], dof_of: Callable[[str], int],
                 nv: int) -> tuple[np.ndarray, np.ndarray]:
    """([nv, nv] stiffness N/m, [nv, nv] damping N s/m) of the pending laws, each
    along its tendon's row of coefficients (``dof_of`` maps a joint name to its dof)."""
    kmat = np.zeros((nv, nv))
    cmat = np.zeros((nv, nv))
    for p in pending:
        row = np.zeros(nv)
        for jname, coef in p.coefs.items():
            row[dof_of(jname)] += coef
        kmat += p.law_stiffness * np.outer(row, row)
        cmat += p.law_damping * np.outer(row, row)
    return kmat, cmat


def highest_rates(kmat: np.ndarray, cmat: np.ndarray, mmat: np.ndarray) -> tuple[float, float]:
    """(omega rad/s, damping rate 1/s): the highest of K x = w^2 M x and C x = r M x.

    The symmetric-definite problems are reduced with the Cholesky factor M = L L^T to
    the ordinary symmetric ones L^-1 K L^-T (numpy only; M is a mass matrix, positive
    definite).
    """
    lk, lc = largest_eigenvalues(mmat, kmat, cmat)
    return math.sqrt(max(lk, 0.0)), max(lc, 0.0)


def largest_eigenvalues(mmat: np.ndarray, *mats: np.ndarray) -> list[float]:
    """The largest eigenvalue of A x = l M x for each A of ``mats`` (symmetric, [nv,
    nv]), with one Cholesky factor M = L L^T for them all (:func:`highest_rates`); an
    all-zero A gives 0 without an eigenproblem."""
    lower = np.linalg.cholesky(mmat)
    inv = np.linalg.inv(lower)
    out = []
    for a in mats:
        if not a.any():
            out.append(0.0)
            continue
        reduced = inv @ a @ inv.T
        out.append(float(np.linalg.eigvalsh(0.5 * (reduced + reduced.T)).max()))
    return out


def lumped_rates(pending: list[PendingElement], dof_of: Callable[[str], int],
                 mmat: np.ndarray) -> Rates:
    """The rates of a model whose plain tendon dampers are compensated
    (:func:`compensate_dampers`) and whose plugin dampers are explicit."""
    nv = len(mmat)
    kmat, cmat = law_matrices(pending, dof_of, nv)
    _, cexp = law_matrices([p for p in pending if not is_compensated(p)], dof_of, nv)
    omega, _ = highest_rates(kmat, cmat, mmat)
    _, rate = highest_rates(kmat, cmat - cexp, mmat)
    _, explicit = highest_rates(kmat, cexp, mmat)
    return Rates(omega=omega, rate=rate, explicit=explicit)


def compensate_dampers(spec, pending: Iterable[PendingElement], h: float) -> None:
    """Give every compensated damper's tendon (:func:`is_compensated`) the armature
    h c / 2 in ``spec`` (an ``mujoco.MjSpec``): with it the start-of-step damper force
    c v_n and the armature's inertia (h c / 2) a_n add up to c (v_n + v_n+1) / 2, the
    damper force at the centred velocity."""
    for p in pending:
        if is_compensated(p):
            _k, c = tendon_law(p.element)
            spec.tendon(p.name).armature = 0.5 * h * c


def output_rate_for(scenario: Scenario, omega: float) -> tuple[Scenario, str]:
    """The scenario to run and a note saying why, for a model whose highest natural
    frequency is omega (rad/s): itself and "" when its shortest period 2 pi / omega
    spans at least SAMPLES_PER_PERIOD output samples, else a copy at the smallest whole
    multiple of its output rate that does (with a user timestep, a multiple whose
    period the timestep still divides)."""
    if omega <= 0.0:
        return scenario, ""
    rate = scenario.output_rate
    period = 2.0 * math.pi / omega
    if period * rate >= SAMPLES_PER_PERIOD * (1 - 1e-12):
        return scenario, ""
    need = math.ceil(SAMPLES_PER_PERIOD / (period * rate) * (1 - 1e-12))
    factor = need
    if scenario.timestep is not None:
        stride = round(1.0 / (rate * scenario.timestep))
        factor = next((n for n in range(need, stride + 1) if stride % n == 0), stride)
    raised = replace(scenario, output_rate=rate * factor)
    note = (f"output_rate raised from {rate:g} Hz to {rate * factor:g} Hz: the model's "
            f"shortest natural period {period:.4g} s (omega = {omega:.6g} rad/s) spans "
            f"{period * rate:.3g} samples at {rate:g} Hz, fewer than {SAMPLES_PER_PERIOD}")
    return raised, note


def choose_timestep(scenario: Scenario, omega_max: float | Rates, *, where: str = "",
                    explicit_rate: float = 0.0,
                    explicit_limit: float = H_RATE_EXPLICIT) -> float:
    """The integration step (s): the largest step dividing the output period that keeps
    every rule of ``omega_max`` (:class:`Rates`, or a plain highest rate in rad/s held
    to h * omega <= H_OMEGA_MAX, with ``explicit_rate`` (1/s) beside it held to
    ``explicit_limit``, default H_RATE_EXPLICIT), or the scenario's own timestep,
    checked against the rules.
    ``where`` names what the rates cover, for the error message."""
    rates = omega_max if isinstance(omega_max, Rates) else \
        Rates(omega=omega_max, explicit=explicit_rate, explicit_limit=explicit_limit)
    if rates.omega_max <= 0:
        raise ValueError(f"{scenario.kind}: the model has no stiffness or damping at all")
    out_period = 1.0 / scenario.output_rate
    h_max = rates.h_max
    if scenario.timestep is None:
        return out_period / math.ceil(out_period / h_max * (1 - 1e-12))
    h = scenario.timestep
    for limit, rule in rates.limits():
        if h > limit * (1 + 1e-9):
            raise ValueError(
                f"timestep = {h:g} s: breaks {rule}{where}, omega_max = "
                f"{rates.omega_max:.6g} rad/s; use timestep <= {h_max:.6g} s "
                f"(or leave it unset)")
    stride = out_period / h
    if abs(stride - round(stride)) > 1e-6 * stride:
        raise ValueError(
            f"timestep = {h:g} s: must divide the output period {out_period:g} s "
            f"(output_rate {scenario.output_rate:g} Hz) into whole steps")
    return h
