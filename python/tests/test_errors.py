"""Bad input raises ValueError with the CLI's one-line message, a missing file
FileNotFoundError, a GPU failure RuntimeError; no panic reaches Python."""

import os
import subprocess
import sys

import pytest
import vortex_apf as va
from conftest import REPO

BAD_SCENES = REPO / "tests" / "bad_scenes"
BAD_MAPS = REPO / "tests" / "bad_maps"


@pytest.mark.parametrize("name", sorted(p.name for p in BAD_SCENES.glob("*.toml")))
def test_each_bad_scene_raises_the_cli_message(cli, name):
    path = BAD_SCENES / name
    expected = cli.error_line("--scene", str(path), "plan")
    with pytest.raises(ValueError) as raised:
        va.Scene.load(str(path))
    assert str(raised.value) == expected


@pytest.mark.parametrize("name", sorted(p.name for p in BAD_MAPS.glob("*.toml")))
def test_each_broken_map_raises_the_cli_message(cli, name):
    path = BAD_MAPS / name
    expected = cli.error_line("--scene", str(path), "plan")
    with pytest.raises(ValueError) as raised:
        va.Scene.load(str(path))
    assert str(raised.value) == expected


def test_missing_files_raise_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        va.Scene.load(tmp_path / "nowhere.toml")
    with pytest.raises(FileNotFoundError):
        va.movingai(tmp_path / "a.map", tmp_path / "a.map.scen")


def test_bad_names_sizes_and_keys_raise_value_error(cli):
    scene = va.Scene.builtin("sarog")
    expected = cli.error_line("plan", "--mode", "sideways").split(": ", 1)[-1]
    with pytest.raises(ValueError) as raised:
        scene.plan(mode="sideways")
    assert expected.startswith(str(raised.value)) or str(raised.value) in expected
    with pytest.raises(ValueError, match="unknown direction"):
        scene.plan(direction="up")
    with pytest.raises(ValueError, match="unknown backend"):
        scene.field(size=(8, 8), backend="tpu")
    with pytest.raises(ValueError, match="grid size 0x8"):
        scene.field(size=(0, 8))
    with pytest.raises(ValueError, match="unknown mode"):
        scene.basins(size=(8, 8), modes=["vortex", "sideways"])
    with pytest.raises(ValueError):
        va.Scene.builtin("nowhere")
    with pytest.raises(ValueError, match="variant `sideways`: `sideways` is not a mode"):
        va.movingai(
            REPO / "tests/data/maps/movingai_arena/arena.map",
            REPO / "tests/data/maps/movingai_arena/arena.map.scen",
            modes=["sideways"],
        )


def test_a_bad_set_raises_and_leaves_the_scene_as_it_was(cli):
    scene = va.Scene.builtin("sarog")
    before = scene.to_toml()
    expected = cli.error_line("--set", "gains.k_a=-1", "plan")
    with pytest.raises(ValueError) as raised:
        scene.set("gains.k_a", -1)
    assert str(raised.value) == expected
    assert scene.to_toml() == before


def test_bad_render_options_raise_value_error():
    scene = va.Scene.builtin("sarog")
    with pytest.raises(ValueError, match="jet"):
        scene.render(size=(64, 48), colormap="jet")
    with pytest.raises(ValueError):
        scene.render(size=(0, 48))


def test_a_gpu_failure_raises_runtime_error():
    # A device that cannot be had, in a process of its own (the device is opened once per
    # process): `gpu` fails with the GPU crate's message instead of falling back.
    code = (
        "import vortex_apf as va\n"
        "try:\n"
        "    va.Scene.builtin('sarog').field(size=(8, 8), backend='gpu')\n"
        "except RuntimeError as e:\n"
        "    print('RuntimeError:', e)\n"
    )
    env = dict(os.environ, WGPU_ADAPTER_NAME="no-such-adapter-anywhere")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert "RuntimeError:" in done.stdout and "no-such-adapter-anywhere" in done.stdout
    # `auto` takes the CPU instead, with a warning.
    code_auto = (
        "import warnings, vortex_apf as va\n"
        "with warnings.catch_warnings(record=True) as w:\n"
        "    warnings.simplefilter('always')\n"
        "    f = va.Scene.builtin('sarog').field(size=(8, 8))\n"
        "print(f.evaluated_on, '|', [str(x.message) for x in w])\n"
    )
    done = subprocess.run([sys.executable, "-c", code_auto], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("the CPU |") and "no-such-adapter-anywhere" in done.stdout


def test_a_panic_inside_reaches_python_as_runtime_error():
    # The guard every heavy call runs under: a panic is caught and named, so `except Exception`
    # sees it (PyO3's own PanicException derives from BaseException and would slip past).
    from vortex_apf import _core

    with pytest.raises(RuntimeError, match="internal error in vortex_apf: on purpose"):
        _core.panic_inside("on purpose")
    # The module still works afterwards.
    assert va.Scene.builtin("sarog").plan().outcome == "reached"
