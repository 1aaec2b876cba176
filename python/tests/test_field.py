"""Field grids equal the CLI's `export` .npz, handed over without copies."""

import numpy as np
import pytest
import vortex_apf as va
from conftest import MAPS


def export(cli, tmp_path, size, *scene_args, backend="cpu"):
    out = tmp_path / "field.npz"
    cli.run(*scene_args, "--backend", backend, "export", "--size", size, "--out", str(out))
    with np.load(out) as npz:
        return {k: npz[k] for k in npz.files}


@pytest.mark.parametrize("mode", ["conventional", "vortex", "hybrid"])
def test_cpu_field_equals_the_cli_export(cli, tmp_path, mode):
    scene = va.Scene.builtin("sarog")
    f = scene.field(size=(96, 64), mode=mode, backend="cpu")
    npz = export(cli, tmp_path, "96x64", "--set", f"field.mode={mode}")
    assert f.U.shape == (64, 96) and f.U.dtype == np.float32
    # The same f64 reference rounded to f32 on both sides: equal to the bit.
    np.testing.assert_array_equal(f.U, npz["potential"])
    np.testing.assert_array_equal(f.F_x, npz["force_x"])
    np.testing.assert_array_equal(f.F_y, npz["force_y"])
    np.testing.assert_allclose(f.xs, npz["x"], rtol=1e-6)
    np.testing.assert_allclose(f.ys, npz["y"], rtol=1e-6)
    assert f.evaluated_on == "the CPU"


def test_map_field_equals_the_cli_export(cli, tmp_path):
    scene = va.Scene.builtin("tb3-world")
    f = scene.field(size=(80, 80), backend="cpu")
    npz = export(cli, tmp_path, "80x80", "--scene", "tb3-world")
    np.testing.assert_array_equal(f.U, npz["potential"])
    np.testing.assert_array_equal(f.F_x, npz["force_x"])


def test_gpu_field_equals_the_cli_gpu_export_and_the_cpu_within_f32(cli, tmp_path):
    scene = va.Scene.builtin("narrow-gap")
    gpu = scene.field(size=(128, 96), backend="gpu")
    assert gpu.evaluated_on != "the CPU", "backend='gpu' must run the kernels on an adapter"
    npz = export(cli, tmp_path, "128x96", "--scene", "narrow-gap", backend="gpu")
    # One kernel on one adapter: the same numbers.
    np.testing.assert_allclose(gpu.U, npz["potential"], rtol=1e-6, atol=0)
    np.testing.assert_allclose(gpu.F_x, npz["force_x"], rtol=1e-6, atol=1e-6)
    # And the f32 kernel against the f64 reference, by relative error against the forces' size.
    cpu = scene.field(size=(128, 96), backend="cpu")
    assert np.all(np.isfinite(gpu.U)) and np.all(np.isfinite(gpu.F_x))
    np.testing.assert_allclose(gpu.U, cpu.U, rtol=1e-4)
    scale = np.hypot(cpu.F_x, cpu.F_y)
    err = np.hypot(gpu.F_x - cpu.F_x, gpu.F_y - cpu.F_y)
    assert np.all(err <= 1e-3 * scale + 1e-5)


def test_arrays_are_handed_over_without_a_copy():
    f = va.Scene.builtin("sarog").field(size=(32, 16), backend="cpu")
    for a in (f.U, f.F_x, f.F_y):
        # NumPy does not own the buffer: it is the evaluator's Vec, kept alive by its base.
        assert not a.flags.owndata and a.base is not None
        assert a.flags.c_contiguous and a.flags.writeable


def test_layout_follows_meshgrid_and_imshow_lower():
    scene = va.Scene.builtin("sarog")
    f = scene.field(size=(40, 20), backend="cpu")
    assert f.extent == (0.0, 400.0, 0.0, 400.0)
    # Row = y: the cell nearest the goal (250, 150) is where U is least.
    j, i = np.unravel_index(np.argmin(f.U), f.U.shape)
    assert abs(f.xs[i] - 250) <= 10 and abs(f.ys[j] - 150) <= 20
    X, Y = np.meshgrid(f.xs, f.ys)
    assert X.shape == f.U.shape and Y[j, i] == f.ys[j]


def test_potential_parts_add_up():
    scene = va.Scene.builtin("sarog")
    f = scene.field(size=(50, 50), backend="cpu")
    X, Y = np.meshgrid(f.xs, f.ys)
    # Quadratic law: U_a = k_a d^2 / 2 with k_a = 1.
    d2 = (X - 250.0) ** 2 + (Y - 150.0) ** 2
    np.testing.assert_allclose(f.U_a, 0.5 * d2, rtol=1e-6)
    np.testing.assert_allclose(f.U_a + f.U_r, f.U, rtol=1e-5)
    assert np.all(f.U_r >= -1e-3 * np.abs(f.U))
    assert np.any(f.U_r > 0)


def test_a_second_thread_runs_while_a_field_is_computed():
    # The GIL is released during the evaluation: a Python thread makes progress meanwhile.
    import threading

    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    scene = va.Scene.builtin("sarog")
    t = threading.Thread(target=tick)
    t.start()
    done.wait(0.02)
    before = len(ticks)
    scene.field(size=(1024, 1024), backend="cpu")  # tens of milliseconds in Rust
    during = len(ticks) - before
    done.set()
    t.join()
    # Holding the GIL, the other thread could not have ticked more than once meanwhile.
    assert during > 3
