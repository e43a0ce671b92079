"""Re-parameterised models (mjcrash.engine.reparam) against fresh builds.

The reference is an independent build of each case (spec -> compile). Every numeric
attribute of the MjModel (its arrays, sizes, names, ``opt``, ``stat`` and ``vis``) must
be bit for bit equal, and so must the built model's slots, its metadata, its MJCF and
the Result of a run of each.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.engine import build, rebuild_like, run
from mjcrash.engine.reparam import Reparameteriser
from mjcrash.io import scenefile
from mjcrash.sweep.spec import apply

#: scene -> {parameter: (low, high)} (SI) of the random cases
SWEEPS: dict[str, dict[str, tuple[float, float]]] = {
    "frontal_56kph": {"speed": (11.0, 18.0), "cabin.mass": (1000.0, 1400.0),
                      "engine.mass": (180.0, 260.0), "front_rails.scale": (0.8, 1.2),
                      "crash_box.gap": (0.0, 0.02), "occupant.x": (2.1, 2.5)},
    "sedan_barrier_14mph": {"speed": (5.0, 8.0), "body.mass": (1600.0, 2200.0),
                            "front.k": (6e5, 1e6), "front.free_play": (0.0, 0.02),
                            "duration": (0.15, 0.25), "output_rate": (5e3, 2e4)},
    "truck_into_car": {"speed": (18.0, 28.0), "truck.body.mass": (1900.0, 2500.0),
                       "car.front.scale": (0.8, 1.2), "speed_b": (0.0, 5.0)},
    "tesw_sled_front": {"speed": (14.0, 19.0), "torso.mass": (60.0, 90.0),
                        "restraint.k": (1.2e5, 1.7e5), "pulse.e": (150.0, 220.0),
                        "restraint.slack": (0.0, 0.02)},
    "two_mass_31mph": {"speed": (11.0, 16.0), "fore_frame.mass": (350.0, 550.0),
                       "front.c": (8e3, 2e4), "rear.k": (5e5, 9e5)},
}


def model_fields(obj, prefix: str = "", depth: int = 0) -> dict[str, object]:
    """Every numeric attribute of an MjModel, and of its structs (opt, stat, vis and
    vis's own), by dotted name."""
    out: dict[str, object] = {}
    for name in dir(obj):
        if name.startswith("_"):
            continue
        try:
            value = getattr(obj, name)
        except Exception:  # a property the bindings refuse on this model
            continue
        if isinstance(value, (np.ndarray, int, float, bytes, str)):
            out[prefix + name] = value
        elif depth < 2 and not callable(value) and type(value).__module__.startswith("mujoco"):
            out.update(model_fields(value, f"{prefix}{name}.", depth + 1))
    return out


def differing_fields(a: mujoco.MjModel, b: mujoco.MjModel) -> list[str]:
    fa, fb = model_fields(a), model_fields(b)
    bad = sorted(set(fa) ^ set(fb))
    for key in sorted(set(fa) & set(fb)):
        x, y = fa[key], fb[key]
        if isinstance(x, np.ndarray):
            if x.shape != y.shape or not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
                bad.append(key)
        elif x != y:
            bad.append(key)
    return bad


def same(x, y) -> bool:
    """Exact equality of slots and metadata: dataclasses field by field, arrays bitwise."""
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        return isinstance(x, np.ndarray) and isinstance(y, np.ndarray) \
            and x.shape == y.shape and np.array_equal(x, y)
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return type(x) is type(y) and all(
            same(getattr(x, f.name), getattr(y, f.name)) for f in dataclasses.fields(x))
    if isinstance(x, (tuple, list)):
        return type(x) is type(y) and len(x) == len(y) and all(map(same, x, y))
    return x == y


def assert_same_build(fresh, derived, label: str) -> None:
    """A derived built model is the fresh build: its MjModel field by field, what its
    spec compiles to, its MJCF, its MJB and every other slot of the built model."""
    assert differing_fields(fresh.model, derived.model) == [], label
    assert differing_fields(fresh.model, derived.spec.compile()) == [], \
        f"{label}: the derived spec compiles to another model"
    assert derived.to_xml() == fresh.to_xml(), f"{label}: the MJCF differs"
    assert derived.to_mjb() == fresh.to_mjb(), f"{label}: the MJB differs"
    for f in dataclasses.fields(fresh):
        if f.name not in ("spec", "model"):
            assert same(getattr(fresh, f.name), getattr(derived, f.name)), \
                f"{label}: {type(fresh).__name__}.{f.name} differs"


def cases(name: str, n: int, seed: int,
          table: dict[str, dict[str, tuple[float, float]]] = SWEEPS) -> list[dict[str, float]]:
    """n random cases of scene ``name``: each parameter of ``table[name]`` drawn uniformly
    in its (low, high)."""
    rng = np.random.default_rng(seed)
    return [{k: float(rng.uniform(lo, hi)) for k, (lo, hi) in table[name].items()}
            for _ in range(n)]


def scenario(name: str, values: dict[str, float]):
    return scenefile.from_dict(apply(scenefile.to_dict(scenes.load(name)), values),
                               source="test case")


@pytest.mark.parametrize("name", sorted(SWEEPS))
def test_reparameterised_model_equals_a_fresh_build(name: str) -> None:
    template = build(scenes.load(name))
    rep = Reparameteriser.of(template)
    assert rep is not None
    for values in cases(name, 3, seed=len(name)):
        sc = scenario(name, values)
        derived = rep(sc)
        assert derived.model is not template.model
        assert_same_build(build(sc), derived, f"{name} {values}")
    assert differing_fields(template.model, build(scenes.load(name)).model) == [], \
        f"{name}: deriving cases changed the template's model"


@pytest.mark.parametrize("name", ["frontal_56kph", "truck_into_car", "tesw_sled_front"])
def test_results_of_a_derived_model_are_those_of_a_fresh_build(name: str) -> None:
    template = build(scenes.load(name))
    values = cases(name, 1, seed=7)[0]
    sc = scenario(name, values)
    fresh, derived = run(build(sc)), run(rebuild_like(template, sc))
    assert fresh.channels.keys() == derived.channels.keys()
    for key, x in fresh.channels.items():
        assert np.array_equal(x, derived.channels[key]), f"{name} {values}: channel {key}"
    assert np.array_equal(fresh.time, derived.time)
    for attr in ("timestep", "energy_error", "omega_max"):
        assert getattr(fresh, attr) == getattr(derived, attr), f"{name}: Result.{attr}"


def test_another_structure_is_built_in_full() -> None:
    template = build(scenes.load("frontal_56kph"))
    other = scenes.load("two_mass_31mph")
    rep = Reparameteriser.of(template)
    assert rep.plan_of(other) is None
    derived = rep(other)
    assert differing_fields(build(other).model, derived.model) == []
    # a mass renamed is another structure too
    d = scenefile.to_dict(scenes.load("sedan_barrier_14mph"))
    d["vehicle"][0]["mass"][0]["name"] = "chassis"
    d["vehicle"][0]["element"][0]["rear"] = "chassis"
    renamed = scenefile.from_dict(d, source="test")
    assert Reparameteriser.of(build(scenes.load("sedan_barrier_14mph"))).plan_of(renamed) is None


def test_no_reparameteriser_for_a_3d_model() -> None:
    assert Reparameteriser.of(build(scenes.load("wall_3d_56kph"))) is None
