"""`vortex_apf.movingai` is `movingai --json`."""

import vortex_apf as va
from conftest import MAPS

ARENA = MAPS / "movingai_arena"


def test_movingai_equals_movingai_json(cli):
    map_, scen = ARENA / "arena.map", ARENA / "arena.map.scen"
    expected = cli.json(
        "movingai", str(map_), str(scen), "--modes", "conventional,vortex-cw", "--limit", "6",
        "--json",
    )
    got = va.movingai(str(map_), str(scen), modes=["conventional", "vortex-cw"], limit=6)
    # Each variant's mean time per plan is measured, so it differs between the runs: it is
    # compared for its shape only, the rest exactly.
    for summary in (got, expected):
        times = [mode.pop("mean_plan_ms") for mode in summary["modes"].values()]
        assert len(times) == 2 and all(t >= 0 for t in times)
    assert got == expected
    assert got["scenarios"] == 6
