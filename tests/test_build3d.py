"""mjcrash.engine.build_planar / vehicle3d: the structure of 3D models (bodies, joints,
cells and their capsules, contact filtering, tyres, inertias, the timestep rule), the
held crush law in the plugin, and the bad-input rules."""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from mjcrash import laws, scenes
from mjcrash.engine import TYRE_SLIP, BuiltModel3D, build, build3d
from mjcrash.engine.build_planar import UNLOADING_MARGIN
from mjcrash.engine.plugin import ensure_plugin_loaded
from mjcrash.engine.spec import add_plugin_actuator
from mjcrash.engine.vehicle3d import STOP_BACKSTOP
from mjcrash.model import (
    BarrierImpact3D,
    DeformableBarrier,
    OffsetBarrier,
    Pole,
    RigidWall,
    Vehicle3D,
    VehicleImpact3D,
)
from mjcrash.model.outline import CAPSULE_RADIUS, CellCrush

CAR = scenes.load("wall_3d_56kph").vehicle
ONE_D = scenes.load("frontal_56kph").vehicle


def names(m: mujoco.MjModel, obj: mujoco.mjtObj, n: int) -> list[str]:
    return [mujoco.mj_id2name(m, obj, i) for i in range(n)]


def test_dispatch_planar_joints_and_cell_slides() -> None:
    built = build(BarrierImpact3D(vehicle=CAR, speed=10.0, barrier=Pole()))
    assert isinstance(built, BuiltModel3D)
    m = built.model
    joints = names(m, mujoco.mjtObj.mjOBJ_JOINT, m.njnt)
    assert joints[:3] == ["car/x", "car/y", "car/yaw"]
    cells = [c.name for c in CAR.cells]
    assert {"car/engine", "car/occupant"} | {f"car/{c}" for c in cells} <= set(joints)
    assert m.jnt_type[2] == mujoco.mjtJoint.mjJNT_HINGE
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    (vs,) = built.vehicles
    for slot in vs.cells:
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"car/{slot.cell.name}")
        row_end = slot.cell.index in (0, len(CAR.row(slot.cell.row)) - 1)
        own = CAR.cell_elements(slot.cell)
        held_in = bool(own) and all(getattr(e, "holds_set", False) for e in own)
        lower = -STOP_BACKSTOP if held_in and not row_end else 0.0
        assert m.jnt_limited[j] and tuple(m.jnt_range[j]) == (lower, slot.cell.depth), \
            f"{slot.cell.name}: crush up to its hard stop, and out to the backstop only " \
            "where its laws all hold it in place (held_stop), away from the corners"
        n = slot.cell.normal
        assert np.allclose(m.jnt_axis[j][:2], (-n[0], -n[1])), "slides inward along its normal"
        # the capsule's outer surface is the outline: its axis r inside the cell's face
        g = slot.geom
        assert m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
        r = m.geom_size[g][0]
        assert r == pytest.approx(CAPSULE_RADIUS)
        centre = np.array(slot.cell.centre) - r * np.array(n)
        assert np.allclose(d.geom_xpos[g][:2] - [vs.x0, vs.y0], centre, atol=0.5 * slot.cell.width)
        assert np.dot(d.geom_xpos[g][:2] - [vs.x0, vs.y0] - centre, n) == pytest.approx(
            0, abs=1e-12
        )
    assert not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT, "contact on"
    assert m.npair == 0, "contype/conaffinity filtering, no explicit pairs"
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.opt.gravity.tolist() == [0.0, 0.0, 0.0], "planar tyre law, no gravity"
    assert m.key_qvel[0][0] == 10.0 and not m.key_qvel[0][1:].any()


def test_a_flat_row_is_flat_and_its_ends_stay_inside() -> None:
    """Neighbouring capsules' ends overlap (an undented row dips 4 mm between cells),
    none reaches more than r/2 into its neighbour's width, and the row's end caps reach
    the outline's corners but not past them."""
    built = build(BarrierImpact3D(vehicle=CAR, speed=10.0))
    m = built.model
    (vs,) = built.vehicles
    for row in ("front", "left", "rear"):
        slots = [c for c in vs.cells if c.cell.row == row]
        spans = []
        for s in slots:
            tx, ty = s.cell.tangent
            pos = np.array(m.geom_pos[s.geom][:2])
            half = m.geom_size[s.geom][1]
            centre = np.array(s.anchor) + pos
            along = centre[0] * tx + centre[1] * ty
            spans.append((along - half, along + half))
        spans.sort()
        r = CAPSULE_RADIUS
        for (a0, a1), (b0, b1) in zip(spans, spans[1:], strict=False):  # noqa: B007  # noqa: B007
            gap = b0 - a1
            assert gap == pytest.approx(r), f"{row}: neighbours' axes r apart"
            dip = r - math.sqrt(r * r - (0.5 * gap) ** 2)
            assert dip < 0.005, f"{row}: {dip * 1e3:.1f} mm dip between cells"
        row_cells = CAR.row(row)
        lo = min(c.centre[0] * c.tangent[0] + c.centre[1] * c.tangent[1] - 0.5 * c.width
                 for c in row_cells)
        hi = max(c.centre[0] * c.tangent[0] + c.centre[1] * c.tangent[1] + 0.5 * c.width
                 for c in row_cells)
        assert spans[0][0] - r == pytest.approx(lo) and spans[-1][1] + r == pytest.approx(hi), \
            f"{row}: the end caps reach the row's ends"


def test_composite_mass_centre_and_yaw_inertia() -> None:
    built = build(BarrierImpact3D(vehicle=CAR, speed=10.0))
    m = built.model
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    vs = built.vehicles[0]
    bodies = [b for b in range(1, m.nbody) if m.body_rootid[b] == vs.body]
    mass = sum(m.body_mass[b] for b in bodies)
    assert mass == pytest.approx(CAR.total_mass, rel=1e-12), "the cells are part of the car"
    com = sum(m.body_mass[b] * d.xipos[b][:2] for b in bodies) / mass
    assert com == pytest.approx([vs.x0, vs.y0], abs=1e-12), "the body frame origin is the CG"
    izz = sum(m.body_inertia[b][2] + m.body_mass[b] * float(np.sum((d.xipos[b][:2] - com) ** 2))
              for b in bodies)
    assert izz == pytest.approx(2800.0, rel=1e-12), "the vehicle's yaw inertia"


def test_yaw_inertia_too_small_for_the_layout() -> None:
    with pytest.raises(ValueError, match=r"Vehicle3D\('car'\)\.yaw_inertia = 100 kg m\^2: too "
                                         r"small for the layout"):
        build(BarrierImpact3D(vehicle=replace(CAR, yaw_inertia=100.0), speed=10.0))


@pytest.mark.parametrize("barrier,shapes", [
    (RigidWall(angle=0.3), ["barrier/wall"]),
    (OffsetBarrier(overlap=0.4), ["barrier/barrier"]),
    (Pole(diameter=0.3, offset=0.2), ["barrier/pole"]),
    (DeformableBarrier(segments=3), ["barrier/block", "barrier/face0", "barrier/face1",
                                     "barrier/face2"]),
])
def test_contact_filtering_lets_the_cells_meet_the_partner_only(barrier, shapes) -> None:
    built = build(BarrierImpact3D(vehicle=CAR, speed=10.0, barrier=barrier))
    m = built.model

    def collide(g1: int, g2: int) -> bool:
        return bool(m.geom_contype[g1] & m.geom_conaffinity[g2] or
                    m.geom_contype[g2] & m.geom_conaffinity[g1])

    partner = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, s) for s in shapes]
    cells = [c.geom for c in built.vehicles[0].cells]
    others = [g for g in range(m.ngeom) if g not in partner and g not in cells]
    assert all(collide(c, p) for c in cells for p in partner), "every cell meets the partner"
    assert not any(collide(a, b) for a in cells for b in cells), "cells never meet each other"
    assert not any(collide(a, b) for a in partner for b in partner)
    assert not any(collide(o, g) for o in others for g in range(m.ngeom)), \
        "ground, riders: no contact"
    touching = cells + partner
    assert (m.geom_condim[touching] == 3).all() and np.allclose(m.geom_friction[touching, 0], 0.3)
    assert np.allclose(m.geom_solimp[touching, 0], 0.995)
    assert np.allclose(m.geom_solref[touching, 0], built.contact_timeconst)
    if isinstance(barrier, Pole):
        g = partner[0]
        assert m.geom_size[g][0] == pytest.approx(0.15)
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        assert d.geom_xpos[g][1] == pytest.approx(0.2)
    if isinstance(barrier, DeformableBarrier):
        assert len(built.faces) == 3
        laws_ = [e for e in built.elements if e.vehicle == "barrier"]
        assert [e.channel for e in laws_] == ["barrier/face0", "barrier/face1", "barrier/face2"]


def test_vehicle_to_vehicle_groups_and_frictionless_contact() -> None:
    b = Vehicle3D(vehicle=replace(ONE_D, name="b"), paths=3)
    built = build(VehicleImpact3D(vehicle_a=CAR, vehicle_b=b, speed_a=10.0, speed_b=4.0,
                                  heading=2.8, offset=0.4, contact_friction=0.0))
    m = built.model
    va, vb = built.vehicles
    ga, gb = [c.geom for c in va.cells], [c.geom for c in vb.cells]
    # a's cells meet b's cells (bit 2) and flanks (bit 8), b's a's (bits 1 and 4)
    assert (m.geom_contype[ga] == 1).all() and (m.geom_conaffinity[ga] == 2 | 8).all()
    assert (m.geom_contype[gb] == 2).all() and (m.geom_conaffinity[gb] == 1 | 4).all()
    assert (m.geom_condim[ga + gb] == 1).all(), "frictionless contact: normal only"
    key = m.key_qvel[0]
    assert key[vb.dof_x] == pytest.approx(4.0 * math.cos(2.8))
    assert key[vb.dof_y] == pytest.approx(4.0 * math.sin(2.8))
    assert vb.heading0 == 2.8
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    heading = 2 * math.atan2(d.xquat[vb.body][3], d.xquat[vb.body][0])
    assert heading == pytest.approx(2.8), "b's body turned to its heading"


@pytest.mark.parametrize("braked,mu,count", [(False, 0.7, 4), (True, 0.7, 8), (False, 0.0, 0)])
def test_tyre_actuators(braked: bool, mu: float, count: int) -> None:
    built = build(BarrierImpact3D(vehicle=replace(CAR, braked=braked), speed=10.0,
                                  ground_friction=mu))
    m = built.model
    tyres = [n for n in names(m, mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu) if "/tyre" in n]
    assert len(tyres) == count
    for n in tyres:
        a = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n)
        limit = m.actuator_forcerange[a][1]
        assert m.actuator_biasprm[a][2] == pytest.approx(-limit / TYRE_SLIP)
    if count:
        total = sum(m.actuator_forcerange[mujoco.mj_name2id(
            m, mujoco.mjtObj.mjOBJ_ACTUATOR, n)][1] for n in tyres if n.endswith("/lat"))
        assert total == pytest.approx(mu * CAR.total_mass * 9.80665), "mu N over the four tyres"


def test_build3d_refuses_1d_scenarios() -> None:
    with pytest.raises(ValueError, match="not a 3D scenario"):
        build3d(scenes.load("frontal_56kph"))


def test_timestep_rule_on_loading_and_unloading() -> None:
    """h omega <= 0.1 for the loading stiffness, h omega <= 1 for the unloading branches;
    the contact's time constant is 1 / omega_max."""
    sc = scenes.load("pole_32kph")
    built = build(sc)
    h = built.timestep
    assert built.omega_max == pytest.approx(max(built.omega_loading,
                                                built.omega_unloading / UNLOADING_MARGIN))
    assert h * built.omega_loading <= 0.1 + 1e-12
    assert h * built.omega_unloading <= 0.1 * UNLOADING_MARGIN + 1e-12
    assert built.contact_timeconst == pytest.approx(1.0 / built.omega_max)
    with pytest.raises(ValueError, match=r"timestep = 0\.001 s: breaks h \* omega_max <= 0\.1 .*"
                                         r"use timestep <= "):
        build(replace(sc, timestep=1e-3, output_rate=1000.0))


@pytest.mark.parametrize("hold", [0.01, 0.3])
def test_held_crush_in_the_plugin_is_the_reference_law(hold: float) -> None:
    """The plugin's held_crush force, over loading, unloading, below the set and at the
    pull limit, is laws.force's bit for bit; its state follows laws.advance."""
    ensure_plugin_loaded()
    law = CellCrush(name="c", front="cell", rear="body",
                    loading=((0.0, 0.0), (0.05, 1e5), (0.3, 2e5)), unloading_stiffness=4e6,
                    hold=hold)
    p = laws.pack(law)
    spec = mujoco.MjSpec()
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    body = spec.worldbody.add_body(name="b")
    body.explicitinertial, body.mass, body.inertia = True, 1.0, [1.0, 1.0, 1.0]
    body.add_joint(name="x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1.0, 0.0, 0.0])
    add_plugin_actuator(spec, "c", mujoco.mjtTrn.mjTRN_JOINT, "x", p)
    m = spec.compile()
    d = mujoco.MjData(m)
    xs = np.concatenate([np.linspace(0.0, 0.2, 50), np.linspace(0.2, 0.0, 60),
                         np.linspace(0.0, 0.25, 40)])
    state = [0.0, 0.0]
    for x0, x1 in zip(xs, xs[1:], strict=False):
        d.qpos[0], d.qvel[0] = x0, 0.0
        d.plugin_state[:2] = state
        mujoco.mj_forward(m, d)
        assert -d.actuator_force[0] == laws.force(p, x0, 0.0, state), f"force at x = {x0}"
        state = laws.advance(p, x0, x1, m.opt.timestep, state)
    assert min(laws.force(p, x, 0.0, [0.2, 0.0]) for x in xs) == pytest.approx(
        -hold * float(laws.crush_loading(p, 0.2)))
