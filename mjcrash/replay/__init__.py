"""3D replay of a run in the rerun viewer, with its plots beside it.

The only package of mjcrash that imports rerun and trimesh, the optional ``viz`` extra
(``pip install 'mjcrash[viz]'``): ``import mjcrash.replay`` works without them, and
what needs them (:func:`write_rrd`, :func:`spawn`, :func:`serve`, :func:`car_body`,
...) raises :class:`MissingVizExtra`, an ImportError saying how to install them.

:func:`write_rrd` writes a ``.rrd`` file that opens laid out (``rerun out.rrd``);
:func:`replay_dir` does the same for a saved ``mjcrash run --out DIR`` folder;
:func:`spawn` streams to the native viewer and :func:`serve` to a web viewer bound to
localhost. 1-D scenes (barrier, vehicle-to-vehicle, sled) and 3D ones
(:mod:`mjcrash.model.planar`: walls, offset and deformable barriers, poles, two vehicles)
replay alike: what differs between them is one scene drawer per scenario type
(:data:`DRAWERS`).

Layout of a recording (timeline ``sim_time``, time from first contact; metres in the
world, +z up; the barrier face is the plane x = 0 and vehicle a drives +x):

* ``/world/ground``; ``/world/barrier`` (rigid barrier; 3D: the wall, block or pole
  of :func:`mjcrash.model.planar.layout`, and ``/world/barrier/face``, the deformable
  barrier's strips shortening as they crush); ``/world/sled`` (sled tests).
* ``/world/vehicles/<vehicle>``: the body frame (``Transform3D`` per 3D frame, origin
  at the undeformed front's centre, x forward: 1-D it rides with the reference mass
  and vehicle b is turned 180 degrees; 3D it follows the body's position and
  heading). In it: ``body/rigid`` (the body behind the crush zone, static),
  ``body/crush_zone`` (the deforming front: topology static; vertex positions,
  normals and colours, darkened where crumpled, logged where the shape changes),
  ``wheels/front`` (moving with the crush zone), ``wheels/rear``; ``masses/<mass>``,
  the lumped masses as spheres; ``elements/<element>``, each element as a line
  between its ends coloured by its force (grey to red, relative to its own peak;
  3D: a line per load path, and ``elements/bumper_beam``); ``contact/<element>``
  (3D: ``contact/total``), arrows of the force the partner exerts; 3D:
  ``outline/dented``, the outline's cells joined in a ring at the model height, each
  point moved in by its cell's crush (the dents of every row, the struck side's too),
  coloured by the depth of dent. A vertex's
  station s (m behind the front) sits at body-frame x = -s.
* ``/plots/acceleration/<vehicle>/<mass>`` (g; sled tests: ground frame, and the
  sled's own ``.../sled``), ``/plots/acceleration_cfc60/...`` (g, CFC 60 filtered,
  when a filter is available), ``/plots/velocity/<vehicle>/<mass>`` (km/h),
  ``/plots/crush/<vehicle>/<element>`` (mm, :func:`element_crush`; elements in
  parallel share the plot of the first that is not a damper; 3D: the load paths'
  crush ``.../path<i>`` instead of the front elements), ``/plots/force/<vehicle>/
  <element>`` (kN; 3D also ``.../contact``), ``/plots/energy/<term>`` (kJ,
  :func:`energy_terms`); with a crash test overlaid (``write_rrd(..., test=)``),
  ``/plots/<panel>/test/<channel>`` (:mod:`~mjcrash.replay.overlay`). Scalars keep
  the Result's full output rate; 3D frames are decimated to :data:`FRAME_RATE`. The
  light interfaces of a 1-D vehicle-to-vehicle run and their contact spring are drawn
  only as the ends of the front elements.
* ``/plots/crush_profile/<vehicle>`` (3D): bar chart of the paths' crush (mm) against
  their numbers, 0 (right) to P - 1 (left), per 3D frame.
* ``/markers/<panel>/<vehicle>``: the events as points on the lines they describe.
* ``/force_deflection/<vehicle>/<element>``: a 2D chart of the element's force (kN)
  against its deflection (mm): ``axes``, ``ticks`` (labelled), ``curve`` (3D front
  elements: one per load path) and ``now`` (the state at each 3D frame).
* ``/events``: text log of first contact, peak deceleration, dynamic crush and
  separation (per vehicle; sled tests: occupant peak and excursion), each line led
  by its time in ms.
* Two runs in one recording (:func:`write_pair_rrd`): the same under ``/a`` and ``/b``.
* An occupant sled (:class:`~mjcrash.model.occupant_sled.OccupantSled`) has a scene of
  its own, in the sled frame: ``/world/interior/<surface>``, ``/world/occupant/<body>``
  (frame per 3D frame, box and contact spheres in it), ``/world/belts/<belt>``, and the
  injury plots ``/plots/head_acceleration`` ... ``/plots/belt_force`` (J211 class per
  channel), see :mod:`~mjcrash.replay.occupant` and
  :mod:`~mjcrash.replay.record_occupant`; it replays alone (no pair recording).

The blueprint (:mod:`~mjcrash.replay.layout`): the 3D view (3D scenes: top and side
views as tabs, the top first) above the event log, beside the plots, which are one
grid or tabs of grids sized so that every legend fits its panel, each value range
leaving its legend room beyond the lines (:mod:`~mjcrash.replay.legend`); two runs:
their 3D views one above the other. The plots are drawn on the viewer's dark
background, so every line colour is a light one.

Static data holds only what never changes (topology, colours of rigid parts, names).

Crush shown on the body: the front end moves back, relative to the body frame, by
the crush of the load path behind it (:func:`front_crush`). 1-D: from the front end
to the reference mass through the element ending on the barrier whose mass lies
furthest forward, then the shortest chain of structural elements; each element
contributes its current structural deformation (:func:`element_crush`): its
deflection while it carries load, its permanent set once it unloads (crush elements:
``d_m - F(d_m)/k_u`` from the largest crush reached; Maxwell and standard-solid
contacts: the deflection at which they let go; elastic contacts: zero), so the
permanent deformation stays visible after rebound. Stations between the front, the
chain's masses and the back of the crush zone move by linear interpolation. 3D: the
front at each lateral position moves back by the load paths' crush interpolated
across the width, fading linearly to the back of the crush zone. Behind the crush
zone the body is rigid; the folds and darkening of the crumpled panels are
cosmetic (they leave the fore-aft positions exact).

Modules: :mod:`~mjcrash.replay.geometry` (car body mesh, solids),
:mod:`~mjcrash.replay.crush` (crush from the Result), :mod:`~mjcrash.replay.eventlog`
(events), :mod:`~mjcrash.replay.panels` (plot panels and their display units),
:mod:`~mjcrash.replay.scene` (what a scene drawer provides), :mod:`~mjcrash.replay.oned`,
:mod:`~mjcrash.replay.planar` and :mod:`~mjcrash.replay.occupant` (the 1-D, 3D and
occupant sled drawers), :mod:`~mjcrash.replay.drawers`
(the table scenario type -> drawer), :mod:`~mjcrash.replay.record` (rerun logging),
:mod:`~mjcrash.replay.layout` (the blueprint) with :mod:`~mjcrash.replay.legend` (legend
sizes and value ranges, numpy only), :mod:`~mjcrash.replay.viewer` (files and viewer
processes). Only record (with record_occupant), layout, viewer and :func:`car_body`
need the viz extra.
"""


from __future__ import annotations

import importlib
from typing import Any

from .crush import CrushNodes, LoadPath, element_crush, load_path, path_crush
from .drawers import (
    DRAWERS,
    ReplayError,
    body_frame,
    camera,
    check_result,
    crush_groups,
    crush_nodes,
    crush_shift,
    crush_zone_end,
    drawer_for,
    events,
    front_crush,
    is_planar,
    required_channels,
    rest_station,
)
from .eventlog import Event
from .extra import MissingVizExtra, is_viz_module
from .geometry import CarBody, CarProportions, Solids, car_body
from .oned import sled_anchor_x
from .overlay import barrier_force, overlay_series, structure_accelerations
from .panels import PANELS, CfcFilter, Panel, Series, default_cfc60, energy_terms
from .scene import (
    FRAME_RATE,
    TIMELINE,
    BodyFrame,
    Camera,
    SceneDrawer,
    frame_indices,
    mass_colors,
)

# names whose modules import rerun: loaded on first use, so that this package imports
# without the viz extra and says what is missing when they are used
_VIZ = {
    "log_replay": "record", "MESH_TOLERANCE": "record",
    "blueprint": "layout", "pair_blueprint": "layout", "playback_speed": "layout",
    "PLAYBACK_S": "layout",
    "write_rrd": "viewer", "write_pair_rrd": "viewer", "replay_dir": "viewer",
    "load_result_dir": "viewer", "spawn": "viewer", "serve": "viewer",
    "ServedReplay": "viewer", "APPLICATION_ID": "viewer", "PAIR_ROOTS": "viewer",
    "find_viewer": "viewer", "viewer_candidates": "viewer", "ViewerError": "viewer",
    "VIEWER_NAME": "viewer",
}


def __getattr__(name: str) -> Any:
    module = _VIZ.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    try:
        value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    except ImportError as exc:
        if is_viz_module(exc.name):
            raise MissingVizExtra(exc.name or "rerun") from exc
        raise
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = [
    "DRAWERS",
    "FRAME_RATE",
    "PANELS",
    "TIMELINE",
    "BodyFrame",
    "Camera",
    "CarBody",
    "CarProportions",
    "CfcFilter",
    "CrushNodes",
    "Event",
    "LoadPath",
    "MissingVizExtra",
    "Panel",
    "ReplayError",
    "SceneDrawer",
    "Series",
    "Solids",
    "barrier_force",
    "body_frame",
    "camera",
    "car_body",
    "check_result",
    "crush_groups",
    "crush_nodes",
    "crush_shift",
    "crush_zone_end",
    "default_cfc60",
    "drawer_for",
    "element_crush",
    "energy_terms",
    "events",
    "frame_indices",
    "front_crush",
    "is_planar",
    "load_path",
    "mass_colors",
    "overlay_series",
    "path_crush",
    "required_channels",
    "rest_station",
    "sled_anchor_x",
    "structure_accelerations",
    *_VIZ,
]
