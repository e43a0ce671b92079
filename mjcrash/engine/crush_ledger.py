"""The energy ledger of many crush laws at once (a 3D outline has hundreds).

The same terms as :func:`mjcrash.engine.ledger.element_terms` for plugin crush laws
(``crush`` and ``held_crush``), computed row-wise over all of them (one row per law,
the steps along the row): force as the plugin wrote it at the start of each step, work
by the trapezoid rule on F * v with v the centred rate of the law's tendon, elastic
energy from the law's state as :func:`mjcrash.laws.elastic_energy` gives it,
absorbed = work - elastic; besides, each law's permanent set and its loading damper's
lag (:func:`mjcrash.engine.ledger.damper_lag`).

The laws are taken a block at a time, the laws of a block sharing one loading table,
so that a block's arrays stay in cache and its table is evaluated once
(:func:`mjcrash.laws.crush_loading` on the whole block, bit for bit the per-law
values); a block's size changes nothing in the results."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .. import laws
from .ledger import (
    ElementTerms,
    TendonRates,
    columns_as_rows,
    loading_lag,
    tendon_rates,
    trapezoid_cumulative,
)
from .record import Steps
from .slots import ElementSlot

__all__ = ["CrushLedger", "crush_ledger", "crush_loading_rows", "crush_set_rows",
           "crush_terms", "is_crush"]

#: laws computed together: a block's [BLOCK, N+1] arrays stay in cache
BLOCK = 16


def is_crush(slot: ElementSlot) -> bool:
    """True for a plugin crush law (crush or held_crush) this module handles."""
    return slot.actuator >= 0 and slot.params is not None and \
        int(slot.params[0]) in (laws.CRUSH, laws.HELD_CRUSH)


@dataclass(frozen=True)
class CrushLedger:
    """The ledger of L crush laws over the steps, a row each, all [L, N+1]: deflection
    (m, tendon length), force (N), elastic and absorbed energy (J), state (m beyond
    the gap: the law's largest crush d_m each step starts with) and permanent_set (m
    beyond the gap: the set d_p that state leaves, :func:`crush_set_rows`). Law j is row
    ``index[j]`` (rows are kept in blocks of laws that share a table). lag: [D, N+1]
    the damper lag (J, :func:`mjcrash.engine.ledger.damper_lag`) of the D laws
    ``damped`` (indices of laws with a loading damper; the others' lag is zero)."""

    deflection: np.ndarray
    force: np.ndarray
    elastic: np.ndarray
    absorbed: np.ndarray
    state: np.ndarray
    permanent_set: np.ndarray
    index: np.ndarray
    damped: np.ndarray
    lag: np.ndarray

    def terms(self, j: int) -> ElementTerms:
        """Law j's ledger as an :class:`ElementTerms` (views, not copies)."""
        i = self.index[j]
        return ElementTerms(deflection=self.deflection[i], force=self.force[i],
                            elastic=self.elastic[i], absorbed=self.absorbed[i])


def _table(p: np.ndarray) -> bytes:
    """The loading table (npts, d, F) of a packed crush law, as a dictionary key."""
    return p[5:6 + 2 * int(p[5])].tobytes()


def crush_loading_rows(params: Sequence[np.ndarray], x: np.ndarray) -> np.ndarray:
    """[L, m] the loading curves F (N) of L packed crush laws, law j at x[j] (m beyond
    the gap, [L, m]): :func:`mjcrash.laws.crush_loading` of each row, evaluated once
    for all the rows that share a table."""
    x = np.asarray(x, dtype=float)
    groups: dict[bytes, list[int]] = {}
    for j, p in enumerate(params):
        groups.setdefault(_table(p), []).append(j)
    if len(groups) == 1:
        return laws.crush_loading(params[0], x)
    out = np.empty_like(x)
    for rows in groups.values():
        out[rows] = laws.crush_loading(params[rows[0]], x[rows])
    return out


def crush_set_rows(params: Sequence[np.ndarray], dm: np.ndarray,
                   fm: np.ndarray | None = None) -> np.ndarray:
    """[L, m] the permanent set d_p (m beyond the gap) of L crush laws after the largest
    crushes dm [L, m]: dm - F(dm) / k_u where the law carries load there, else dm
    (fm: F(dm) [L, m] where known)."""
    if fm is None:
        fm = crush_loading_rows(params, dm)
    ku = np.array([p[1] for p in params])[:, None]
    return np.where(fm > 0.0, dm - fm / ku, dm)


def _crush_elastic(x: np.ndarray, state: np.ndarray, work: np.ndarray,
                   params: Sequence[np.ndarray], ku: np.ndarray, expo: np.ndarray,
                   gap: np.ndarray, held: np.ndarray, hold: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(elastic, absorbed, dm, fm) [L, n] of L crush laws at tendon lengths x, states
    state and work work [L, n]: energies (J), largest crush (m) and its load F(dm) (N);
    the law columns ku, expo, gap, held, hold are [L, 1]."""
    xe = x - gap
    dm = np.maximum(state, xe)
    fm = crush_loading_rows(params, dm)
    dp = dm - fm / ku
    span = np.where(dm > dp, dm - dp, 1.0)
    r = np.clip((xe - dp) / span, 0.0, 1.0)
    linear = (expo == 1.0).all()
    elastic = np.where(fm > 0, fm * span / (expo + 1.0) * (r * r if linear else
                                                            r ** (expo + 1.0)), 0.0)
    if held.any():
        dph = np.where(fm > 0, dp, dm)
        pull = hold * fm
        u = np.maximum(dph - xe, 0.0)
        ue = np.minimum(u, pull / ku)
        stop = np.minimum(x, 0.0)  # out past the undeformed place: the rest stop
        elastic = elastic + np.where(held, 0.5 * ku * ue ** 2 + pull * (u - ue) +
                                     0.5 * ku * stop ** 2, 0.0)
    absorbed = work - elastic
    return elastic, absorbed, dm, fm


def _blocks(params: Sequence[np.ndarray], size: int) -> tuple[np.ndarray, list[slice]]:
    """(order [L], blocks): the laws in an order that keeps those of one kind and one
    loading table together, and slices of that order of at most ``size`` laws each, one
    kind and table a slice (so a block's arrays stay in cache, its table read once)."""
    groups: dict[tuple[float, bytes], list[int]] = {}
    for j, p in enumerate(params):
        groups.setdefault((p[0], _table(p)), []).append(j)
    blocks, start = [], 0
    for rows in groups.values():
        blocks += [slice(start + k, start + min(k + size, len(rows)))
                   for k in range(0, len(rows), size)]
        start += len(rows)
    order = [j for rows in groups.values() for j in rows]
    return np.array(order, dtype=np.intp), blocks


def crush_ledger(slots: Sequence[ElementSlot], steps: Steps, vbar: np.ndarray,
                 h: float, *, block: int = BLOCK) -> CrushLedger:
    """The ledger of the crush-law slots (see the module docstring and
    :class:`CrushLedger`); vbar: [N+1, nv] centred velocities, h: timestep (s);
    computed ``block`` laws at a time."""
    n = len(steps.ten_length)
    order, blocks = _blocks([s.params for s in slots], block)
    slots = [slots[j] for j in order]
    index = np.empty(len(order), dtype=np.intp)
    index[order] = np.arange(len(order))
    x = columns_as_rows(steps.ten_length, [s.tendon for s in slots])
    f = columns_as_rows(steps.actuator_force, [s.actuator for s in slots])
    np.negative(f, out=f)
    state = columns_as_rows(steps.plugin_state, [s.state_adr for s in slots])
    elastic = np.empty((len(slots), n))
    absorbed = np.empty((len(slots), n))
    permanent_set = np.empty((len(slots), n))
    params = [s.params for s in slots]
    col = lambda values: np.array(values)[:, None]  # noqa: E731
    ku = col([p[1] for p in params])
    expo = col([p[2] for p in params])
    gap = col([p[3] for p in params])
    held = col([int(p[0]) == laws.HELD_CRUSH for p in params])
    hold = col([p[6 + 2 * int(p[5])] if int(p[0]) == laws.HELD_CRUSH else 0.0
                for p in params])
    rates = TendonRates([s.coef for s in slots])
    vt = columns_as_rows(vbar, rates.dofs)
    for b in blocks:
        work = trapezoid_cumulative(f[b] * rates.of(vt, b), h)
        elastic[b], absorbed[b], dm, fm = _crush_elastic(
            x[b], state[b], work, params[b], ku[b], expo[b], gap[b], held[b], hold[b])
        # F(state) for the set: F(dm) but where the law loads beyond its state (a
        # block's laws share one table)
        loading = dm > state[b]
        if loading.any():
            fm[loading] = laws.crush_loading(params[b.start], state[b][loading])
        permanent_set[b] = crush_set_rows(params[b], state[b], fm)
    # the loading dampers' lag (crush laws are LOADING_DAMPED: c = params[4])
    rows = np.array([i for i, p in enumerate(params) if p[4] != 0.0], dtype=np.intp)
    lag = np.zeros((0, n))
    if len(rows):
        c = col([params[i][4] for i in rows])
        v_start = tendon_rates([slots[i].coef for i in rows], steps.qvel[:n])
        lag = loading_lag(c, x[rows] - gap[rows], state[rows], v_start,
                          rates.of(vt, rows), h)
    return CrushLedger(deflection=x, force=f, elastic=elastic, absorbed=absorbed,
                       state=state, permanent_set=permanent_set, index=index,
                       damped=order[rows], lag=lag)


def crush_terms(slots: Sequence[ElementSlot], steps: Steps, vbar: np.ndarray,
                h: float) -> list[ElementTerms]:
    """The ledger of each crush-law slot (see the module docstring), in order."""
    ledger = crush_ledger(slots, steps, vbar, h)
    return [ledger.terms(j) for j in range(len(slots))]
