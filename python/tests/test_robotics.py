"""The PythonRobotics-compatible wrapper, on PythonRobotics' own example."""

import math

import vortex_apf as va
from vortex_apf.robotics import robotics_scene

# PythonRobotics' potential_field_planning.py, main(): its numbers.
SX, SY, GX, GY = 0.0, 10.0, 30.0, 30.0
GRID_SIZE, ROBOT_RADIUS = 0.5, 5.0
OX = [15.0, 5.0, 20.0, 25.0]
OY = [25.0, 15.0, 26.0, 25.0]


def test_reaches_the_goal_on_the_example():
    rx, ry = va.potential_field_planning(SX, SY, GX, GY, OX, OY, GRID_SIZE, ROBOT_RADIUS)
    assert isinstance(rx, list) and isinstance(ry, list) and len(rx) == len(ry) > 10
    assert (rx[0], ry[0]) == (SX, SY)
    assert math.hypot(rx[-1] - GX, ry[-1] - GY) < GRID_SIZE
    # Every step is one grid size long, and none enters an obstacle.
    for (x0, y0, x1, y1) in zip(rx, ry, rx[1:], ry[1:]):
        assert math.hypot(x1 - x0, y1 - y0) <= GRID_SIZE + 1e-9
    for x, y in zip(rx, ry):
        assert min(math.hypot(x - ox, y - oy) for ox, oy in zip(OX, OY)) > 0.1


def test_the_plan_says_why_and_the_scene_has_its_gains():
    _, _, plan = va.potential_field_planning(
        SX, SY, GX, GY, OX, OY, GRID_SIZE, ROBOT_RADIUS, return_plan=True
    )
    assert plan.outcome == "reached" and plan.mode == "conventional"
    scene = robotics_scene(SX, SY, GX, GY, OX, OY, GRID_SIZE, ROBOT_RADIUS)
    # PythonRobotics' area: the extent of obstacles, start and goal, 15 more on each side.
    assert scene.bounds == (-15.0, -5.0, 45.0, 45.0)
    text = scene.to_toml()
    assert 'attractive = "conic"' in text and "k_a = 2.5" in text and "k_r = 100.0" in text
