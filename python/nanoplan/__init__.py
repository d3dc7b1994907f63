"""nanoplan: assembly planning for 2-D patterns of particles pushed one at a time.

Scenes come from numpy arrays (:func:`scene`), the JSON contract (:func:`load_scene`,
:func:`scene_from_json`) or image-analysis tables (:func:`scene_from_tables`); :func:`plan`
returns a :class:`Plan` (an infeasible plan is a result, not an exception). Bad input raises
``ValueError`` with the command line's one-line message; an internal failure raises
``RuntimeError``. The geometry kernel is :class:`CSpace` and :func:`disturbs`;
:func:`linear_sum_assignment` has scipy's signature. :func:`render` draws SVG and :func:`view`
writes the step-through HTML viewer. The contract is docs/FORMATS.md.
"""

from ._nanoplan import (  # noqa: F401
    CSpace,
    Plan,
    Scene,
    Step,
    disturbs,
    linear_sum_assignment,
    load_plan,
    load_scene,
    moves,
    option_names,
    plan_from_json,
    render,
    scene_after,
    scene_from_json,
    verify,
    view,
)
from . import _nanoplan

import numpy as _np

__all__ = [
    "CSpace", "Plan", "Scene", "Step", "disturbs", "generate", "linear_sum_assignment",
    "load_plan", "load_scene", "moves", "option_names", "plan", "plan_from_json", "render", "scene",
    "scene_after", "scene_from_json", "scene_from_tables", "verify", "view",
]


def _points(a, name):
    arr = _np.ascontiguousarray(a, dtype=float)
    if arr.size == 0:
        return arr.reshape(0, 2)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{name} must be an (n, 2) array, got shape {arr.shape}")
    return arr


def scene(objects, destinations, *, radius=1.0, interference=None, obstacles=(),
          clearances=None, obstacle_ids=None, object_ids=None, destination_ids=None,
          object_types=None, destination_types=None, types=None, workspace=None,
          robot_start=None, robot=None, placement_tolerance=0.0, units="nm", options=None,
          priorities=None):
    """A scene from arrays: ``objects`` (n, 2) and ``destinations`` (m, 2) centres.

    ``obstacles`` is a list of (k, 2) polygons (k = 1: a point, 2: a segment) with one clearance
    each in ``clearances``; ``types`` maps type names to radii; ``workspace`` is
    (xmin, ymin, xmax, ymax); ``robot`` holds the time model's fields (push_speed,
    travel_speed, tip_radius, land_s, lift_s, reapproach_deg); ``options`` the planner options
    the scene carries; ``priorities`` one integer level per destination (higher levels are
    filled first where objects are too few). Ids default to o0, o1, ... and d0, d1, ...
    """
    obstacles = [_points(p, "an obstacle") for p in obstacles]
    if clearances is None:
        clearances = [0.0] * len(obstacles)
    return _nanoplan._scene(
        _points(objects, "objects"), _points(destinations, "destinations"),
        radius=float(radius), interference=interference, obstacles=obstacles,
        clearances=[float(c) for c in clearances], obstacle_ids=obstacle_ids,
        object_ids=None if object_ids is None else [str(i) for i in object_ids],
        destination_ids=None if destination_ids is None else [str(i) for i in destination_ids],
        object_types=None if object_types is None else [str(t) for t in object_types],
        destination_types=(None if destination_types is None
                           else [str(t) for t in destination_types]),
        types=types, workspace=None if workspace is None else _np.asarray(workspace, float),
        robot_start=None if robot_start is None else _np.asarray(robot_start, float),
        robot=robot or {}, placement_tolerance=float(placement_tolerance), units=units,
        options=options or {},
        priorities=None if priorities is None else [int(p) for p in priorities])


def plan(scene, progress=None, **options):
    """Plans ``scene``; keyword arguments are planner options (``cost="squared"``, ...).

    ``progress``, if given, is called with each progress line. The GIL is released while
    planning, and Ctrl-C interrupts it (KeyboardInterrupt).
    """
    return _nanoplan._plan(scene, progress, options)


def scene_from_tables(objects, destinations, obstacles=None, *, x_column="x", y_column="y",
                      id_column="id", type_column="type", scale=1.0, image_height=None,
                      clearance=0.0, radius=1.0, interference=None, units="nm"):
    """A scene from CSV files as Gwyddion and ImageJ export them (``nanoplan scene``)."""
    o = _nanoplan._TableOptions()
    o.x_column, o.y_column, o.id_column, o.type_column = x_column, y_column, id_column, type_column
    o.scale, o.image_height, o.clearance, o.radius = scale, image_height, clearance, radius
    o.interference, o.units = interference, units
    return _nanoplan._scene_from_tables(str(objects), str(destinations),
                                        None if obstacles is None else str(obstacles), o)


def generate(layout="uniform", **options):
    """A reproducible random scene (``nanoplan generate``); options as its flags, with _."""
    o = _nanoplan._GenerateOptions()
    o.layout = layout
    for k, v in options.items():
        if not hasattr(o, k):
            raise ValueError(f"generate: unknown option {k!r}")
        setattr(o, k, v)
    return _nanoplan._generate(o)
