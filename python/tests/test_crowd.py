"""Several robots from Python: ``scene.plan()`` plans them together, as ``plan --json``."""

import numpy as np
import vortex_apf as va


def test_a_crowd_plan_is_the_cli_run_with_positions_over_time(cli):
    expected = cli.json("--scene", "swap", "plan", "--json")["runs"]
    plan = va.Scene.builtin("swap").plan()
    assert isinstance(plan, va.CrowdPlan)
    assert plan.to_dict() == expected[0]
    assert plan.outcomes == ["reached", "reached"]
    assert plan.positions.shape == (plan.steps + 1, 2, 2)
    assert plan.times.shape == (plan.steps + 1,)
    for i, robot in enumerate(plan.robots):
        path = np.asarray(robot["path"])
        assert np.array_equal(plan.positions[: len(path), i], path)
        assert np.array_equal(plan.positions[len(path) :, i], np.repeat(path[-1:], plan.steps + 1 - len(path), axis=0))
    plain = va.Scene.builtin("swap").plan(mode="conventional")
    assert plain.to_dict() == expected[1]
    assert plain.outcomes == ["deadlock", "deadlock"]
    assert plain.makespan is None and plan.makespan > 0
