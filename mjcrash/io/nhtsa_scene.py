"""From an NHTSA test header to a 3D scene: impact angle, offset, impact point, speeds.

The NHTSA Vehicle Crash Test Database describes a test's geometry in its EV5 header
(NHTSA Test Reference Guide, version 5). :func:`scene_from_nhtsa` maps these fields,
as this module reads them, onto :mod:`mjcrash.model.planar`'s scenarios:

=========  ==================================================================
field      as read here
=========  ==================================================================
TSTCFN     test configuration: ``VTB`` (vehicle into a barrier or pole), ``VTV``
           or ``ITV`` (another vehicle or a moving barrier into the test vehicle)
IMPANG     deg, the direction from which the impact comes, seen from the test
           vehicle, clockwise from its front (SAE J211 z down): 0 a frontal impact,
           90 its right side, 180 its rear, 270 its left side; the oblique side
           pole test (75 deg, driver side) is 285
OFFSET     mm, lateral distance of the impactor's centreline (the other vehicle's,
           the barrier's or pole's) from the test vehicle's centreline, + to the
           test vehicle's right (J211 y)
IMPPNT     mm, where the impactor's centreline meets the test vehicle along its
           length, measured from its front (side impacts and poles; None: the
           centre of mass)
VEHSPD     km/h, the speed of each vehicle (the test vehicle's, the other's)
CRBANG     deg, the crab of a moving barrier: its velocity turned from its heading
           by this much toward the test vehicle's front, as FMVSS 214 and NCAP's side
           tests run it (their MDB: 27)
BARSHP     barrier shape: ``FLB`` / ``LCB`` (flat rigid wall; BARANG, deg, its face
           turned from square, clockwise seen from above), ``POL`` (rigid pole,
           BARDIA mm)
=========  ==================================================================

Mapping (the scene frames are :mod:`mjcrash.model.planar`'s: x forward, y left, angles
counter-clockwise):

* VTB: a :class:`~mjcrash.model.planar.BarrierImpact3D` whose vehicle travels toward the
  barrier with its axis turned by ``heading`` = IMPANG (taken in (-180, 180] deg and
  read counter-clockwise: IMPANG 285 -> -75 deg, the car moving 75 deg to its axis,
  toward its left); a pole's ``offset`` puts its axis through the struck side at
  IMPPNT (or through OFFSET across the path when the impact is frontal);
* VTV / ITV: a :class:`~mjcrash.model.planar.VehicleImpact3D` whose vehicle a is the striker
  (heading +x, crab CRBANG) and b the test vehicle, turned by 180 deg + IMPANG so that
  the impact comes at the side IMPANG names; b is placed so that a's centreline passes
  through b's impact point (IMPPNT along b, or OFFSET across it).

The Test Reference Guide states the fields in words; the signs above are this module's
reading of them, and the tests hold the mapping to these statements (a 270 impact
strikes the test vehicle's left side, a positive OFFSET lies to its right, ...).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from ..model.barriers import Pole, RigidWall
from ..model.planar import BarrierImpact3D, Vehicle3D, VehicleImpact3D
from .testdata import TestData

__all__ = ["header_of", "scene_from_nhtsa", "scene_from_test", "wrap_deg"]

KPH = 1.0 / 3.6


def wrap_deg(angle: float) -> float:
    """An angle (deg) in (-180, 180]."""
    a = math.fmod(float(angle), 360.0)
    if a > 180.0:
        a -= 360.0
    elif a <= -180.0:
        a += 360.0
    return a


def _number(header: Mapping[str, object], key: str, default: float | None) -> float | None:
    value = header.get(key)
    if value is None or (isinstance(value, str) and value.strip() in ("", "NA", "UNK")):
        return default
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"NHTSA header {key} = {value!r}: must be a number") from None


def _station(vehicle: Vehicle3D, impact_point_mm: float | None) -> float:
    """m, the impact point's station ahead of the centre of mass."""
    if impact_point_mm is None:
        return 0.0
    return vehicle.cg_front - 1e-3 * impact_point_mm


def scene_from_nhtsa(header: Mapping[str, object], vehicle: Vehicle3D,
                     other: Vehicle3D | None = None, *, duration: float = 0.2,
                     ground_friction: float = 0.7, contact_friction: float = 0.3,
                     title: str = "") -> BarrierImpact3D | VehicleImpact3D:
    """A 3D scene from NHTSA header fields (see the module docstring).

    Args:
        header: field name -> value (numbers or the EV5's strings): TSTCFN, IMPANG,
            OFFSET, IMPPNT, BARSHP, BARANG, BARDIA, and VEHSPD (the test vehicle's, km/h)
            with, for VTV/ITV, OTHER_VEHSPD (the striker's) and CRBANG (its crab).
        vehicle: the test vehicle; other: the striker (VTV, ITV).
        duration: s; ground_friction, contact_friction: as in the scenarios.
    """
    config = str(header.get("TSTCFN", "VTB")).strip().upper()
    impang = wrap_deg(_number(header, "IMPANG", 0.0) or 0.0)
    offset = 1e-3 * (_number(header, "OFFSET", 0.0) or 0.0)
    point = _number(header, "IMPPNT", None)
    common = dict(duration=duration, ground_friction=ground_friction,
                  contact_friction=contact_friction, title=title)
    if config == "VTB":
        speed = _number(header, "VEHSPD", None)
        if speed is None or speed <= 0.0:
            raise ValueError(f"NHTSA header VEHSPD = {header.get('VEHSPD')!r}: a VTB test "
                             "needs the vehicle's speed (km/h, > 0)")
        heading = math.radians(impang)
        shape = str(header.get("BARSHP", "FLB")).strip().upper()
        if shape in ("FLB", "LCB", "RGB"):
            angle = -math.radians(_number(header, "BARANG", 0.0) or 0.0)
            barrier: RigidWall | Pole = RigidWall(angle=angle)
        elif shape == "POL":
            diameter = 1e-3 * (_number(header, "BARDIA", 254.0) or 254.0)
            if abs(impang) < 45.0 or abs(impang) > 135.0:  # front or rear: across the path
                lateral = -offset  # + right of the vehicle -> - left
            else:  # a side: through the struck side at the impact point
                s = _station(vehicle, point)
                side = 0.5 * vehicle.v.width * (1.0 if impang < 0 else -1.0)
                lateral = s * math.sin(heading) + side * math.cos(heading)
            barrier = Pole(diameter=diameter, offset=lateral)
        else:
            raise ValueError(f"NHTSA header BARSHP = {shape!r}: mapped are FLB, LCB, RGB "
                             "(flat rigid wall) and POL (pole); give the barrier yourself")
        return BarrierImpact3D(vehicle=vehicle, barrier=barrier, speed=speed * KPH,
                               heading=heading, **common)
    if config in ("VTV", "ITV"):
        if other is None:
            raise ValueError(f"NHTSA header TSTCFN = {config!r}: needs the striking vehicle "
                             "(other)")
        speed_a = _number(header, "OTHER_VEHSPD", None)
        if speed_a is None or speed_a <= 0.0:
            raise ValueError(f"NHTSA header OTHER_VEHSPD = {header.get('OTHER_VEHSPD')!r}: "
                             "the striker's speed (km/h, > 0)")
        speed_b = _number(header, "VEHSPD", 0.0) or 0.0
        heading = math.radians(wrap_deg(180.0 + impang))
        # the crab turns the striker's velocity toward b's front, (cos h, sin h)
        toward = 1.0 if math.sin(heading) >= 0.0 else -1.0
        crab = toward * math.radians(abs(_number(header, "CRBANG", 0.0) or 0.0))
        if abs(impang) < 45.0 or abs(impang) > 135.0:  # front or rear: OFFSET across
            # a's centreline at OFFSET to b's right: b's right is R(h) (0, -1) in a's frame
            y_b = offset * math.cos(heading)
        else:  # a side: a's centreline through b's impact point
            y_b = -_station(vehicle, point) * math.sin(heading)
        return VehicleImpact3D(vehicle_a=other, vehicle_b=vehicle, speed_a=speed_a * KPH,
                               speed_b=speed_b * KPH, heading=heading, offset=y_b,
                               crab_a=crab, **common)
    raise ValueError(f"NHTSA header TSTCFN = {config!r}: mapped are VTB, VTV and ITV")


def header_of(test: TestData, test_vehicle: int = 1) -> dict[str, str]:
    """The header fields :func:`scene_from_nhtsa` reads, from a test read by
    :func:`mjcrash.io.read_nhtsa`: TSTCFN, IMPANG, OFFSET and IMPPNT from its TEST
    record, BARSHP, BARANG and BARDIA from its first BARRIER record, VEHSPD from the
    vehicle record numbered ``test_vehicle`` (VEHNO) and, where there is another
    vehicle (the striker of a VTV or ITV test), its VEHSPD as OTHER_VEHSPD and its
    CRBANG. Fields the test lacks are left out (the mapping's defaults apply)."""
    a = test.attributes
    out = {key: a[f"TEST.{key}"] for key in ("TSTCFN", "IMPANG", "OFFSET", "IMPPNT")
           if f"TEST.{key}" in a}
    out.update({key: a[f"BARRIER.1.{key}"] for key in ("BARSHP", "BARANG", "BARDIA")
                if f"BARRIER.1.{key}" in a})
    numbers = [o.number for o in test.objects]
    if test_vehicle not in numbers:
        raise ValueError(f"header_of: test_vehicle = {test_vehicle!r}: test "
                         f"{test.test_number} has vehicles {numbers}")
    for o in test.objects:
        if o.number == test_vehicle:
            if "VEHSPD" in o.attributes:
                out["VEHSPD"] = o.attributes["VEHSPD"]
        else:
            if "VEHSPD" in o.attributes:
                out["OTHER_VEHSPD"] = o.attributes["VEHSPD"]
            if "CRBANG" in o.attributes:
                out["CRBANG"] = o.attributes["CRBANG"]
    return out


def scene_from_test(test: TestData, vehicle: Vehicle3D, other: Vehicle3D | None = None, *,
                    test_vehicle: int = 1, **kwargs) -> BarrierImpact3D | VehicleImpact3D:
    """:func:`scene_from_nhtsa` of a test read by :func:`mjcrash.io.read_nhtsa`
    (:func:`header_of`), titled by the test; ``kwargs`` as there."""
    kwargs.setdefault("title", f"NHTSA {test.test_number}: {test.title}".rstrip(": "))
    return scene_from_nhtsa(header_of(test, test_vehicle), vehicle, other, **kwargs)
