"""Reading scenes as the CLI reads them, changing keys, writing them back."""

import vortex_apf as va
from conftest import MAPS


def test_the_mode_registry_flows_through():
    # The names come from the model's FieldMode::ALL: the three modes the paper has are there,
    # and whatever else the model registers is there too, in its order.
    assert {"conventional", "vortex", "hybrid"} <= set(va.MODES)
    assert va.DIRECTIONS == ("cw", "ccw", "auto")
    assert {"ge-cui", "navigation", "harmonic"} <= set(va.MODES)
    assert va.OUTCOMES == ("reached", "trapped", "collided", "iteration_limit", "unreachable")
    assert "sarog" in va.BUILTIN_SCENES


def test_builtin_scene_reads_as_the_cli_shows_it(cli):
    scene = va.Scene.builtin("sarog")
    assert scene.name == "sarog"
    assert scene.start == (50.0, 350.0) and scene.goal == (250.0, 150.0)
    assert scene.bounds == (0.0, 0.0, 400.0, 400.0)
    shown = cli.run("scenes", "--show", "sarog").stdout
    assert va.Scene.from_toml(shown).to_toml() == scene.to_toml()


def test_toml_round_trip_and_dict():
    scene = va.Scene.builtin("narrow-gap")
    again = va.Scene.from_toml(scene.to_toml())
    assert again.to_toml() == scene.to_toml()
    made = va.Scene.from_dict(
        {
            "bounds": [0, 0, 100, 50],
            "start": [5, 25],
            "goal": [95, 25],
            "gains": {"k_a": 1.0, "k_r": 1000.0, "rho0": 10.0},
            "obstacles": [{"center": [50, 25], "radius": 5}],
        }
    )
    assert made.bounds == (0.0, 0.0, 100.0, 50.0)
    assert "obstacles" in repr(made) and "1 obstacles" in repr(made)


def test_set_follows_the_cli_rules():
    scene = va.Scene.builtin("sarog")
    scene.set("gains.rho0", 40).set("field.mode", "conventional")
    assert scene.mode == "conventional"
    assert "rho0 = 40" in scene.to_toml()
    scene.set("obstacles.0.center", [120.0, 130.0])
    assert "120.0, 130.0" in scene.to_toml() or "120, 130" in scene.to_toml()
    scene.set("start", (60, 340))
    assert scene.start == (60.0, 340.0)


def test_map_scenes_load_with_start_and_goal():
    scene = va.Scene.load(MAPS / "nav2_depot" / "depot.yaml", start=(2, 2), goal=(25, 12))
    assert "map 'depot.yaml'" in repr(scene)
    arena = va.Scene.load(MAPS / "movingai_arena" / "arena.map", start=(5.5, 5.5), goal=(40.5, 40.5))
    assert arena.start == (5.5, 5.5)
    # A scene file that names a map reads it relative to itself, as --scene does.
    assert va.Scene.builtin("tb3-world").plan().outcome in va.OUTCOMES
