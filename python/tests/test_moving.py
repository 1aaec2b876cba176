"""Scenes in time from Python: ``time=`` as the CLI's ``--time``, and a moving plan's clock."""

import numpy as np
import pytest
import vortex_apf as va


def test_a_moving_plan_carries_its_times_as_plan_json_does(cli):
    expected = cli.json("--scene", "head-on", "plan", "--json")
    plan = va.Scene.builtin("head-on").plan()
    assert plan.to_dict() == expected
    assert plan.times.shape == (len(plan.path),)
    assert plan.arrival_time == expected["arrival_time"] == pytest.approx(plan.times[-1])
    assert plan.clearance == expected["clearance"]
    assert plan.min_clearance_time == expected["min_clearance_time"]
    still = va.Scene.builtin("sarog").plan()
    assert still.times is None and still.arrival_time is None


def test_time_moves_the_field_and_the_start_as_the_cli_does(cli):
    scene = va.Scene.builtin("crossing")
    early = scene.field((32, 32), backend="cpu")
    later = scene.field((32, 32), backend="cpu", time=2.5)
    assert not np.array_equal(early.U, later.U)
    # The disc is at (200, 100) at 2.5 s.
    moved = va.Scene.builtin("crossing")
    moved.set("obstacles.0.velocity", [0.0, 0.0]).set("obstacles.0.center", [200.0, 100.0])
    assert np.array_equal(later.U, moved.field((32, 32), backend="cpu").U)
    late = scene.plan(time=20.0)
    assert late.times[0] == 20.0
    assert late.to_dict() == cli.json("--scene", "crossing", "--time", "20", "plan", "--json")


@pytest.mark.parametrize("bad", [-1.0, float("nan"), float("inf")])
def test_a_bad_time_is_a_value_error_naming_the_key(bad):
    with pytest.raises(ValueError, match="key `time`"):
        va.Scene.builtin("crossing").plan(time=bad)
