"""The Warp kernels' scalar laws, point by point, against the numpy laws (``mjcrash.laws``).

The random-law families (test_warp_laws) only reach the end of a loading table by
chance; the table's extension rule is checked here directly: beyond its last point a
table goes on with its last slope, whatever its sign, down to zero force.
"""

from __future__ import annotations

import numpy as np
import pytest

from mjcrash import laws


def _packed(d: list[float], f: list[float]) -> np.ndarray:
    """A crush parameter row laid out as the plugin's: [.. 5 values .., n, d..., f...]."""
    n = len(d)
    return np.concatenate([np.zeros(5), [float(n)], d, f])


@pytest.mark.parametrize("table", [
    ([0.0, 0.1, 0.2, 0.3], [0.0, 2e5, 3e5, 2.5e5]),  # falling last slope: reaches zero
    ([0.0, 0.1, 0.2], [0.0, 2e5, 3e5]),  # rising
    ([0.0, 0.05, 0.4], [0.0, 1e5, 1e5]),  # flat
])
def test_crush_load_matches_numpy_beyond_the_table(warp_device: str,
                                                   table: tuple[list[float], list[float]]
                                                   ) -> None:
    import warp as wp

    from mjcrash.engine.warp import kernels

    p = _packed(*table)
    xs = np.linspace(0.0, 1.5, 301)

    @wp.kernel
    def evaluate(params: wp.array2d[float], x: wp.array[float], out: wp.array[float]):
        i = wp.tid()
        out[i] = kernels.crush_load(params, 0, 0, x[i])

    params = wp.array(p[None, :].astype(np.float32), dtype=float, device=warp_device)
    x = wp.array(xs.astype(np.float32), dtype=float, device=warp_device)
    out = wp.zeros(len(xs), dtype=float, device=warp_device)
    wp.launch(evaluate, dim=len(xs), inputs=[params, x, out], device=warp_device)
    got = out.numpy().astype(float)
    want = laws.crush_loading(p, xs)
    scale = max(table[1])
    worst = int(np.argmax(np.abs(got - want)))
    # float32: a few ulps of the largest force
    assert np.abs(got - want).max() <= 1e-6 * scale, (
        f"loading force at x = {xs[worst]:.4g} m: Warp {got[worst]:.6g} N vs numpy "
        f"{want[worst]:.6g} N")


def test_held_crush_force_matches_numpy_across_its_branches(warp_device: str) -> None:
    """A held crush law (the 3D outline cells'): loading, unloading, the capped pull
    below the set and the rest stop past the undeformed place, at random states."""
    import warp as wp

    from mjcrash.engine.warp import kernels
    from mjcrash.model.outline import CellCrush

    law = CellCrush(name="c", front="cell", rear="body",
                    loading=((0.0, 0.0), (0.1, 1e5), (0.4, 2e5)), unloading_stiffness=5e6,
                    hold=0.1, stop_damping=300.0)
    p = laws.pack(law)
    rng = np.random.default_rng(14)
    n = 4000
    dm = np.where(rng.random(n) < 0.2, 0.0, rng.uniform(0.0, 0.6, n))
    x = np.where(rng.random(n) < 0.1, rng.uniform(-0.01, 0.0, n), rng.uniform(0.0, 0.7, n))
    v = rng.uniform(-3.0, 3.0, n)
    want = np.array([laws.force(p, xi, vi, [si, 0.0])
                     for xi, vi, si in zip(x, v, dm, strict=True)])
    regimes = {"stop": x < 0.0, "below the set": (x >= 0.0) & (x < dm - 0.02),
               "loading": x > dm}
    for name, where in regimes.items():
        assert where.sum() > 100, f"the random states reach {name}"

    @wp.kernel
    def evaluate(params: wp.array2d[float], x: wp.array[float], v: wp.array[float],
                 s: wp.array[float], out: wp.array[float]):
        i = wp.tid()
        out[i] = kernels.law_force(params, 0, 0, x[i], v[i], s[i], 0.0)

    arrays = [wp.array(a.astype(np.float32), dtype=float, device=warp_device) for a in (x, v, dm)]
    params = wp.array(p[None, :].astype(np.float32), dtype=float, device=warp_device)
    out = wp.zeros(n, dtype=float, device=warp_device)
    wp.launch(evaluate, dim=n, inputs=[params, *arrays, out], device=warp_device)
    got = out.numpy().astype(float)
    # float32 inputs: the force of a few ulps of the state, at the stiffest slope (k_u)
    tol = 5e6 * 1e-6 + 1e-5 * np.abs(want).max()
    worst = int(np.argmax(np.abs(got - want)))
    assert np.abs(got - want).max() <= tol, (
        f"force at x = {x[worst]:.6g} m, v = {v[worst]:.4g} m/s, d_m = {dm[worst]:.6g} m: "
        f"Warp {got[worst]:.6g} N vs numpy {want[worst]:.6g} N")
