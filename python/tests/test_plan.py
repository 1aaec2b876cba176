"""`scene.plan` is `plan --json`; `critical_points` is `critical --json`."""

import numpy as np
import pytest
import vortex_apf as va


@pytest.mark.parametrize(
    "scene_name,mode,direction",
    [
        ("sarog", "conventional", None),
        ("sarog", "vortex", "cw"),
        ("sarog", "hybrid", "auto"),
        ("u-trap", None, None),
        ("tb3-world", "vortex", None),
    ],
)
def test_plan_equals_plan_json(cli, scene_name, mode, direction):
    args = ["--scene", scene_name, "plan", "--json"]
    if mode:
        args += ["--mode", mode]
    if direction:
        args += ["--direction", direction]
    expected = cli.json(*args)
    plan = va.Scene.builtin(scene_name).plan(mode=mode, direction=direction)
    assert plan.to_dict() == expected
    assert plan.outcome == expected["outcome"]
    assert plan.steps == expected["iterations"]
    assert plan.length == expected["path_length"]
    assert plan.path.shape == (len(expected["path"]), 2)
    np.testing.assert_array_equal(plan.path, np.array(expected["path"]))


def test_the_trap_and_the_clearance():
    plan = va.Scene.builtin("sarog").plan(mode="conventional")
    assert plan.outcome == "trapped" and not plan.reached
    assert plan.trap_kind in ("minimum", "saddle", "maximum")
    assert plan.clearance == pytest.approx(min(plan.min_clearance))
    assert "trapped" in repr(plan)
    reached = va.Scene.builtin("sarog").plan(mode="vortex", direction="cw")
    assert reached.reached and reached.trap_kind is None


def test_critical_points_equal_critical_json(cli):
    expected = cli.json("--backend", "cpu", "critical", "--size", "128x128", "--json")
    points = va.Scene.builtin("sarog").critical_points(size=(128, 128), backend="cpu")
    assert points == expected
    assert points, "the paper's scene has stationary points"
