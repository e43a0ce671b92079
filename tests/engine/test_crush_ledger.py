"""The batched crush-law ledger (engine/crush_ledger.py) against the per-slot functions.

On a recorded 3D run (small overlap: front elements with 3- and 7-point tables, held
cells with 2-point ones, loading dampers): the loading curves and permanent sets of all
laws at once are :func:`mjcrash.laws.crush_loading`'s bit for bit, the rows' ledger is
:func:`element_terms`' and the loading dampers' lag :func:`damper_lag`'s to rounding,
and the block size changes nothing.
"""

from __future__ import annotations

import numpy as np
import pytest

from mjcrash import laws, scenes
from mjcrash.engine import build, record
from mjcrash.engine.crush_ledger import (
    crush_ledger,
    crush_loading_rows,
    crush_set_rows,
    crush_terms,
    is_crush,
)
from mjcrash.engine.ledger import (
    columns_as_rows,
    damper_lag,
    element_terms,
    law_state,
    tendon_rates,
)


@pytest.fixture(scope="module")
def run():
    built = build(scenes.load("small_overlap_64kph"))
    steps = record(built)
    vbar = 0.5 * (steps.qvel[:-1] + steps.qvel[1:])
    slots = [s for s in built.elements if is_crush(s)]
    return built, steps, vbar, slots


def _close(a: np.ndarray, b: np.ndarray, what: str) -> None:
    scale = max(float(np.abs(b).max()), 1e-300)
    assert np.abs(a - b).max() <= 1e-12 * scale, f"{what}: {np.abs(a - b).max():.3g} of {scale:.3g}"


def test_the_run_covers_the_cases(run) -> None:
    _, _, _, slots = run
    kinds = {int(s.params[0]) for s in slots}
    assert kinds == {laws.CRUSH, laws.HELD_CRUSH}
    assert {int(s.params[5]) for s in slots} >= {2, 3, 7}
    assert any(s.params[4] != 0.0 for s in slots), "no loading damper"


def test_loading_curves_are_crush_loading_bit_for_bit(run) -> None:
    built, steps, _, slots = run
    params = [s.params for s in slots]
    x = columns_as_rows(steps.ten_length, [s.tendon for s in slots])
    state = columns_as_rows(steps.plugin_state, [s.state_adr for s in slots])
    dm = np.maximum(state, x - np.array([p[3] for p in params])[:, None])
    # the recorded crushes, and a grid through every breakpoint, below and beyond
    d_max = max(float(p[5 + int(p[5])]) for p in params)
    grid = np.concatenate([np.linspace(-0.1, 1.5 * d_max, 501),
                           *[p[6:6 + int(p[5])] for p in params]])
    for at in (dm, np.broadcast_to(grid, (len(params), len(grid)))):
        rows = crush_loading_rows(params, at)
        for j, p in enumerate(params):
            assert np.array_equal(rows[j], laws.crush_loading(p, at[j])), j
    sets = crush_set_rows(params, state)
    for j, p in enumerate(params):
        fm = laws.crush_loading(p, state[j])
        assert np.array_equal(sets[j], np.where(fm > 0.0, state[j] - fm / p[1], state[j])), j


def test_rows_are_element_terms(run) -> None:
    built, steps, vbar, slots = run
    h = built.timestep
    batched = crush_terms(slots, steps, vbar, h)
    for slot, got in zip(slots, batched, strict=True):
        ref = element_terms(slot, steps, vbar, h)
        assert np.array_equal(got.deflection, ref.deflection), slot.channel
        assert np.array_equal(got.force, ref.force), slot.channel
        _close(got.elastic, ref.elastic, f"{slot.channel} elastic")
        _close(got.absorbed, ref.absorbed, f"{slot.channel} absorbed")


def test_state_set_and_lag_are_the_per_slot_ones(run) -> None:
    built, steps, vbar, slots = run
    h = built.timestep
    ledger = crush_ledger(slots, steps, vbar, h)
    damped = set(ledger.damped.tolist())
    assert damped == {j for j, s in enumerate(slots) if s.params[4] != 0.0}
    for j, slot in enumerate(slots):
        dm = law_state(slot, steps)[:, 0]
        assert np.array_equal(ledger.state[ledger.index[j]], dm)
        fm = laws.crush_loading(slot.params, dm)  # the set as reduce3d wrote it per cell
        assert np.array_equal(ledger.permanent_set[ledger.index[j]],
                              np.where(fm > 0.0, dm - fm / slot.params[1], dm)), j
        ref = damper_lag(slot, steps, vbar, h)
        if j in damped:
            got = ledger.lag[list(ledger.damped).index(j)]
            _close(got, ref, f"{slot.channel} lag")
        else:
            assert not ref.any(), slot.channel


def test_block_size_changes_nothing(run) -> None:
    built, steps, vbar, slots = run
    one, many = (crush_ledger(slots, steps, vbar, built.timestep, block=b) for b in (1, 64))
    for j in range(len(slots)):
        for k in ("deflection", "force", "elastic", "absorbed", "state", "permanent_set"):
            assert np.array_equal(getattr(one, k)[one.index[j]],
                                  getattr(many, k)[many.index[j]]), (j, k)
    assert np.array_equal(one.lag, many.lag)


def test_rates_are_the_tendon_rates(run) -> None:
    _, steps, vbar, slots = run
    coefs = [s.coef for s in slots]
    rates = tendon_rates(coefs, vbar)
    for j, c in enumerate(coefs):
        seq = np.zeros(len(vbar))  # the sum in the order of the dofs, from zero
        for d in np.flatnonzero(c):
            seq += c[d] * vbar[:, d]
        assert np.array_equal(rates[j], seq), j
        _close(rates[j], vbar @ c, f"rate {j}")
    cols = [s.tendon for s in slots][::-1]
    assert np.array_equal(columns_as_rows(steps.ten_length, cols, chunk=7),
                          steps.ten_length[:, cols].T)
