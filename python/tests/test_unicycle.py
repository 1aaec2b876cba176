"""A unicycle from Python: set as any scene key (``set``, a scene file's ``[robot]``), and its
plan's headings, speeds and turn rates as arrays beside ``times``, as ``plan --json`` has them."""

import numpy as np
import pytest
import vortex_apf as va

LIMITS = {"robot.v_max": 0.22, "robot.w_max": 2.84, "robot.a_max": 2.5, "robot.alpha_max": 10.0}


def tb3_unicycle():
    scene = va.Scene.builtin("tb3-world").set("robot.model", "unicycle")
    for key, value in LIMITS.items():
        scene.set(key, value)
    return scene


def test_a_unicycle_set_from_python_plans_as_the_cli_does(cli):
    sets = ["--set", "robot.model=unicycle"]
    for key, value in LIMITS.items():
        sets += ["--set", f"{key}={value}"]
    expected = cli.json("--scene", "tb3-world", *sets, "plan", "--json", "--mode", "hybrid")
    plan = tb3_unicycle().plan(mode="hybrid")
    assert plan.to_dict() == expected
    n = len(plan.path)
    for name in ("times", "headings", "speeds", "turn_rates"):
        values = getattr(plan, name)
        assert isinstance(values, np.ndarray) and values.shape == (n,), name
        np.testing.assert_array_equal(values, np.array(expected[name]))
    # It starts still, facing the goal, and keeps to its limits.
    goal = np.subtract(va.Scene.builtin("tb3-world").goal, plan.path[0])
    assert plan.headings[0] == pytest.approx(np.arctan2(goal[1], goal[0]))
    assert plan.speeds[0] == 0.0 and plan.turn_rates[0] == 0.0
    assert plan.speeds.max() <= LIMITS["robot.v_max"] + 1e-12
    assert np.abs(plan.turn_rates).max() == pytest.approx(expected["max_turn_rate"])
    assert expected["max_turn_rate"] <= LIMITS["robot.w_max"] + 1e-12


def test_a_robot_section_in_toml_text_makes_the_same_unicycle():
    text = va.Scene.builtin("sarog").to_toml()
    text += '\n[robot]\nmodel = "unicycle"\nw_max = 0.1\nheading = 3.0\n'
    from_text = va.Scene.from_toml(text).plan()
    from_set = va.Scene.builtin("sarog").set("robot.model", "unicycle")
    from_set.set("robot.w_max", 0.1).set("robot.heading", 3.0)
    assert from_text.to_dict() == from_set.plan().to_dict()
    assert from_text.headings[0] == 3.0
    # Each period turns by at most w_max · dt (dt = step / speed = 1 s here).
    turns = np.angle(np.exp(1j * np.diff(from_text.headings)))
    assert np.abs(turns).max() <= 0.1 + 1e-9


def test_a_point_robot_has_no_headings():
    plan = va.Scene.builtin("sarog").plan()
    assert plan.headings is None and plan.speeds is None and plan.turn_rates is None
    assert "headings" not in plan.to_dict()


def test_a_bad_robot_model_is_a_value_error_naming_the_key():
    with pytest.raises(ValueError, match="robot.model"):
        va.Scene.builtin("sarog").set("robot.model", "tank")
