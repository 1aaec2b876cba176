"""A drop-in for PythonRobotics' ``potential_field_planning`` (Atsushi Sakai's
``PathPlanning/PotentialFieldPlanning/potential_field_planning.py``).

A script written for it switches by changing one import::

    from vortex_apf import potential_field_planning
    rx, ry = potential_field_planning(sx, sy, gx, gy, ox, oy, grid_size, robot_radius)

How its conventions map onto ours (its parameters KP = 5, ETA = 100, AREA_WIDTH = 30):

- area: the same rectangle, the obstacles', start's and goal's extent grown by
  ``AREA_WIDTH / 2`` on each side, becomes the scene's bounds;
- attraction: its ``0.5 * KP * d`` is our ``conic`` law ``k_a * d`` with ``k_a = KP / 2``;
- repulsion: its ``0.5 * ETA * (1/d - 1/rr)**2`` within ``rr`` of the nearest obstacle, ``d``
  clamped at 0.1, is our law with ``k_r = ETA``, ``rho0 = rr``, ``rho_min = 0.1`` on point
  obstacles; ours sums every obstacle within reach, where it takes the nearest only;
- the walk: it steps to the lowest of the 8 neighbouring grid cells; ours steps ``reso``
  along the exact f64 force F = −∇U and stops within ``reso`` of the goal, as it does;
- field: conventional APF, as its; ``mode="vortex"`` or ``"hybrid"`` (and ``direction``)
  choose ours instead;
- result: ``rx, ry`` lists of floats from start to the end of the path. Where it would loop
  for ever on a trapped robot, ours stops (trapped, collided or out of steps) and returns the
  path so far; ``return_plan=True`` returns the :class:`~vortex_apf.Plan` too, to see why.
"""

from __future__ import annotations

from typing import List, Optional, Sequence, Tuple

from .scene import Scene

#: PythonRobotics' attractive gain, repulsive gain and area margin.
KP = 5.0
ETA = 100.0
AREA_WIDTH = 30.0
#: PythonRobotics' clamp on the distance to an obstacle.
MIN_DISTANCE = 0.1


def robotics_scene(
    sx: float,
    sy: float,
    gx: float,
    gy: float,
    ox: Sequence[float],
    oy: Sequence[float],
    reso: float,
    rr: float,
    mode: str = "conventional",
    direction: str = "auto",
) -> Scene:
    """The scene PythonRobotics' arguments describe, with its gains (see the module's notes)."""
    if len(ox) != len(oy) or not ox:
        raise ValueError("ox and oy: expected two lists of obstacle coordinates of one length")
    xs = [*ox, sx, gx]
    ys = [*oy, sy, gy]
    half = AREA_WIDTH / 2.0
    bounds = [min(xs) - half, min(ys) - half, max(xs) + half, max(ys) + half]
    extent = max(bounds[2] - bounds[0], bounds[3] - bounds[1])
    return Scene.from_dict(
        {
            "name": "pythonrobotics",
            "bounds": bounds,
            "start": [float(sx), float(sy)],
            "goal": [float(gx), float(gy)],
            "gains": {
                "k_a": KP / 2.0,
                "k_r": ETA,
                "rho0": float(rr),
                "attractive": "conic",
                "rho_min": MIN_DISTANCE,
            },
            "field": {"mode": mode, "direction": direction},
            "planner": {
                "step": float(reso),
                "goal_tolerance": float(reso),
                # Enough steps to cross the area several times over.
                "max_iterations": int(8 * extent / reso) + 100,
            },
            "obstacles": [{"center": [float(x), float(y)]} for x, y in zip(ox, oy)],
        },
        name="potential_field_planning",
    )


def potential_field_planning(
    sx: float,
    sy: float,
    gx: float,
    gy: float,
    ox: Sequence[float],
    oy: Sequence[float],
    reso: float,
    rr: float,
    mode: str = "conventional",
    direction: str = "auto",
    return_plan: bool = False,
):
    """PythonRobotics' ``potential_field_planning(sx, sy, gx, gy, ox, oy, reso, rr)``.

    Start (sx, sy), goal (gx, gy), point obstacles at (ox[i], oy[i]), grid resolution
    ``reso`` (our step and goal tolerance), robot radius ``rr`` (our influence distance ρ0).
    Returns ``rx, ry``: the path's x and y as lists (with ``return_plan=True``,
    ``rx, ry, plan``).
    """
    scene = robotics_scene(sx, sy, gx, gy, ox, oy, reso, rr, mode, direction)
    plan = scene.plan()
    rx: List[float] = plan.path[:, 0].tolist()
    ry: List[float] = plan.path[:, 1].tolist()
    if return_plan:
        return rx, ry, plan
    return rx, ry
