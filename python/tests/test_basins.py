"""Basin maps equal the CLI's `basins`: its shares, and its picture."""

import numpy as np
import pytest
import vortex_apf as va


def test_shares_equal_basins_json_and_the_codes_agree(cli, tmp_path):
    out = tmp_path / "basins.png"
    expected = cli.json(
        "--backend", "cpu", "basins", "--size", "48x40", "--out", str(out), "--json"
    )
    basins = va.Scene.builtin("sarog").basins(size=(48, 40), backend="cpu")
    assert basins.to_dict() == expected
    assert basins.modes == ["conventional", "vortex", "hybrid"]
    for mode, codes in basins.codes.items():
        assert codes.shape == (40, 48) and codes.dtype == np.uint8
        counts = np.bincount(codes.ravel(), minlength=len(va.OUTCOMES) + 1)
        free = codes.size - counts[len(va.OUTCOMES)]
        for code, outcome in enumerate(va.OUTCOMES):
            assert counts[code] / free == pytest.approx(basins.shares[mode][outcome])
    # The picture is the one `basins --out` writes, pixel for pixel.
    np.testing.assert_array_equal(
        basins.figure(panel=640).to_numpy(), va.Figure(out.read_bytes()).to_numpy()
    )


def test_blocked_starts_on_a_map(cli, tmp_path):
    out = tmp_path / "basins.png"
    expected = cli.json(
        "--scene", "tb3-world", "--backend", "cpu", "basins", "--size", "32x32",
        "--modes", "vortex", "--out", str(out), "--json",
    )
    basins = va.Scene.builtin("tb3-world").basins(size=(32, 32), mode="vortex", backend="cpu")
    assert basins.to_dict() == expected
    blocked = basins.codes["vortex"] == len(va.OUTCOMES)
    assert basins.CODES[len(va.OUTCOMES)] == "blocked"
    assert blocked.mean() == pytest.approx(basins.blocked) and basins.blocked > 0


def test_gpu_basins_equal_the_cli_gpu_basins(cli, tmp_path):
    out = tmp_path / "basins.png"
    expected = cli.json(
        "--backend", "gpu", "basins", "--size", "32x32", "--out", str(out), "--json"
    )
    basins = va.Scene.builtin("sarog").basins(size=(32, 32), backend="gpu")
    assert basins.to_dict() == expected
