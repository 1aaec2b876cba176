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
    assert got == expected
    assert got["scenarios"] == 6
