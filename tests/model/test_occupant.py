"""The Hybrid III occupants: the 5th female against its published weights and the
50th male it is scaled from."""

from __future__ import annotations

import numpy as np
import pytest

from mjcrash.model.occupant import (
    H3_5F_LIMB,
    H3_5F_TRUNK,
    H3_5F_WEIGHT_LB,
    LB,
    hybrid_iii_5th,
    hybrid_iii_50th,
    site_positions,
)


def test_5th_female_weighs_its_segment_table() -> None:
    """NHTSA's segment weights of the Hybrid III 5th female add up to 108.03 lb; the
    model's segments (sternum and feet included) weigh exactly that."""
    f = hybrid_iii_5th()
    assert f.mass == pytest.approx(108.03 * LB, rel=1e-12), "total mass"
    assert sum(H3_5F_WEIGHT_LB[k] for k in ("head", "neck", "upper_torso", "lower_torso")) \
        + 2 * sum(H3_5F_WEIGHT_LB[k] for k in ("upper_arm", "lower_arm_hand", "upper_leg",
                                               "lower_leg_foot")) == pytest.approx(108.03)
    assert f.segment("head").mass == pytest.approx(8.23 * LB), "head"
    torso = f.segment("torso").mass + f.chest.sternum_mass
    assert torso == pytest.approx(26.5 * LB), "upper torso with its sternum"
    leg = sum(f.segment(s).mass for s in ("lower_leg_l", "foot_l"))
    assert leg == pytest.approx(17.9 / 2 * LB), "lower leg and foot"


def test_5th_female_is_the_50th_scaled() -> None:
    """Seated heights scale by the sitting heights (31.0 / 34.8 in), limb lengths by the
    statures (59.1 / 69.0 in); joint moment stiffness as the length cubed, damping as
    its fourth power, the chest's force-deflection stiffness as the length and its
    damping as the square (Mertz et al.'s scaling with one material)."""
    m, f = hybrid_iii_50th(), hybrid_iii_5th()
    assert H3_5F_TRUNK == pytest.approx(31.0 / 34.8) and H3_5F_LIMB == pytest.approx(59.1 / 69.0)
    sm, sf = site_positions(m), site_positions(f)
    hm, hf = np.array(m.posture.h_point), np.array(f.posture.h_point)
    for site in ("clavicle_l", "chest_accel", "head_cg"):
        assert np.allclose(sf[site] - hf, H3_5F_TRUNK * (sm[site] - hm), atol=1e-12), site
    knee_m = np.linalg.norm(sm["knee_l"] - hm - np.array([0, 0.085, 0]))
    knee_f = np.linalg.norm(sf["knee_l"] - hf - np.array([0, H3_5F_TRUNK * 0.085, 0]))
    assert knee_f == pytest.approx(H3_5F_LIMB * knee_m, rel=1e-12), "hip to knee"
    jm = {j.name: j for s in m.segments for j in s.joints}
    jf = {j.name: j for s in f.segments for j in s.joints}
    for name, scale in (("lumbar_flexion", H3_5F_TRUNK), ("upper_neck_flexion", H3_5F_TRUNK),
                        ("knee_l", H3_5F_LIMB), ("hip_flexion_r", H3_5F_LIMB)):
        assert jf[name].stiffness == pytest.approx(jm[name].stiffness * scale ** 3), name
        assert jf[name].damping == pytest.approx(jm[name].damping * scale ** 4), name
        assert (jf[name].lower, jf[name].upper) == (jm[name].lower, jm[name].upper), name
    assert f.chest.stiffness == pytest.approx(m.chest.stiffness * H3_5F_TRUNK)
    assert f.chest.damping == pytest.approx(m.chest.damping * H3_5F_TRUNK ** 2)
    assert f.chest.max_deflection == pytest.approx(m.chest.max_deflection * H3_5F_TRUNK)
    head = f.segment("head").size
    assert (2 * head[0], 2 * head[1]) == pytest.approx((7.2 * 0.0254, 5.6 * 0.0254)), \
        "head depth and width as published"
