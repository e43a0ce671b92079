"""Impact variants of 3D models (mjcrash.engine.reparam3d) against fresh builds.

The reference is an independent build of each case. Every numeric attribute of the
MjModel must be bit for bit equal, and so must the built model's slots, its MJCF, its
MJB and the Result of a run; a case that differs in anything but its impact (speeds,
headings, overlap, offset, angles) is built in full.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.engine import CaseBuilder, Reparameteriser3D, build, rebuild_like, run

from .test_reparam import assert_same_build, cases, differing_fields, scenario

#: scene -> {field: (low, high)} of the random impact variants (SI; ``barrier.X`` a field
#: of the scene's barrier): a rigid wall (its length follows the speed), a turned wall,
#: an offset barrier, a pole, a deformable barrier face (speed only: its faces carry
#: laws), car to car head-on with an offset and obliquely with an overlap
IMPACTS: dict[str, dict[str, tuple[float, float]]] = {
    "wall_3d_56kph": {"speed": (10.0, 20.0), "heading": (-0.2, 0.2)},
    "oblique_wall_50kph": {"speed": (10.0, 16.0), "barrier.angle": (0.2, 0.6)},
    "small_overlap_64kph": {"speed": (14.0, 19.0), "barrier.overlap": (0.15, 0.35)},
    "pole_offset_32kph": {"speed": (7.0, 11.0), "barrier.offset": (-0.6, 0.6)},
    "odb_r94_56kph": {"speed": (13.0, 17.0)},
    "car_to_car_offset_50kph": {"speed_a": (10.0, 16.0), "speed_b": (0.0, 16.0),
                                "offset": (0.4, 1.4), "heading": (2.9, 3.3)},
    "oblique_low_overlap_56kph": {"speed_a": (12.0, 18.0), "impact_angle": (-0.3, 0.1),
                                  "overlap": (0.1, 0.5)},
}


def variant(name: str, values: dict[str, float]):
    sc = scenes.load(name)
    top = {k: v for k, v in values.items() if not k.startswith("barrier.")}
    bar = {k.split(".", 1)[1]: v for k, v in values.items() if k.startswith("barrier.")}
    if bar:
        top["barrier"] = dataclasses.replace(sc.barrier, **bar)
    return dataclasses.replace(sc, **top)


@pytest.mark.parametrize("name", sorted(IMPACTS))
def test_impact_variant_equals_a_fresh_build(name: str) -> None:
    template = build(scenes.load(name))
    rep = Reparameteriser3D.of(template)
    assert rep is not None
    for values in cases(name, 2, seed=len(name), table=IMPACTS):
        sc = variant(name, values)
        derived = rep.derive(sc)
        assert derived is not None, f"{name} {values}: an impact variant was not derived"
        assert derived.model is not template.model
        assert_same_build(build(sc), derived, f"{name} {values}")
    assert differing_fields(template.model, build(scenes.load(name)).model) == [], \
        f"{name}: deriving cases changed the template's model"


@pytest.mark.parametrize("name,values", [
    ("wall_3d_56kph", {"speed": 13.0}),
    ("oblique_low_overlap_56kph", {"impact_angle": -0.2, "overlap": 0.3}),
])
def test_results_of_a_derived_3d_model_are_those_of_a_fresh_build(name, values) -> None:
    template = build(scenes.load(name))
    sc = variant(name, values)
    fresh, derived = run(build(sc)), run(rebuild_like(template, sc))
    assert fresh.channels.keys() == derived.channels.keys()
    assert len(fresh.channels) > 100
    for key, x in fresh.channels.items():
        assert np.array_equal(x, derived.channels[key]), f"{name}: channel {key}"
    for attr in ("timestep", "energy_error", "omega_max"):
        assert getattr(fresh, attr) == getattr(derived, attr), f"{name}: Result.{attr}"


@pytest.mark.parametrize("values", [
    {"contact_friction": 0.1}, {"ground_friction": 0.3}, {"duration": 0.12},
    {"car.cabin.mass": 1300.0}, {"front_structure.scale": 1.1},
])
def test_a_case_that_differs_in_more_than_its_impact_is_built_in_full(values) -> None:
    name = "small_overlap_64kph"
    template = build(scenes.load(name))
    rep = Reparameteriser3D.of(template)
    sc = scenario(name, {"speed": 15.0, **values})
    assert not rep.matches(sc), f"{values}: matched as an impact variant"
    derived = rebuild_like(template, sc)
    assert differing_fields(build(sc).model, derived.model) == [], values


def test_case_builder_derives_3d_speed_variants_and_builds_others() -> None:
    builder = CaseBuilder()
    name = "pole_32kph"
    first = builder(scenario(name, {"speed": 8.0}))
    second = builder(scenario(name, {"speed": 9.5}))
    other = builder(scenario(name, {"speed": 9.5, "contact_friction": 0.5}))
    assert second.model is not first.model
    assert float(second.model.key_qvel[0][second.vehicles[0].dof_x]) == 9.5
    assert differing_fields(build(scenario(name, {"speed": 9.5})).model, second.model) == []
    assert differing_fields(build(scenario(name, {"speed": 9.5, "contact_friction": 0.5})
                                  ).model, other.model) == []


def test_moving_deformable_faces_or_a_resized_pole_is_built_in_full() -> None:
    for name, values in (("odb_r94_56kph", {"barrier.overlap": 0.5}),
                         ("pole_32kph", {"barrier.diameter": 0.3})):
        template = build(scenes.load(name))
        sc = variant(name, values)
        assert Reparameteriser3D.of(template).derive(sc) is None, (name, values)
        assert differing_fields(build(sc).model, rebuild_like(template, sc).model) == []


def test_no_3d_reparameteriser_for_a_1d_model() -> None:
    assert Reparameteriser3D.of(build(scenes.load("frontal_56kph"))) is None
