"""Point robots against unicycles: every paper variant on the Moving AI arena and den312d and
from a grid of starts on tb3-world, as a point and as a TurtleBot3 Burger-like unicycle.

    python3 python/benchmarks/robot_bodies.py [--bin target/release/vortex-apf] [--out DIR]
        [--spacing 0.25] [--limit N]

Standard library only; it runs the CLI. Moving AI: `vortex-apf [--set robot.*] movingai MAP
SCEN --out-dir DIR` and reads its runs.csv. tb3-world: `vortex-apf --scene tb3-world [--set
robot.*] plan --json --mode M --direction D --set start=[x,y]` from every cell centre SPACING
metres apart that is free for the robot's body (the map grown by robot.radius, as the scene
grows it) and farther than the goal tolerance from the goal; the A* lengths there are an
8-connected, no-corner-cutting Dijkstra from the goal's cell over the same grown grid, written
here (the movingai command runs the crate's own A*).

Per variant and model: the reached share, the median length ratio ((path length + the last gap
to the goal) over the A* length in the model's own configuration space), and the median time
ratio ((arrival time + the last gap at top speed) over the A* length at top speed, where top
speed is planner.speed for the point robot and robot.v_max for the unicycle; an iteration of
either lasts planner.step / planner.speed unless robot.dt says otherwise). A point robot steps
planner.step at planner.speed, so its time ratio is its length ratio; a unicycle's is larger by
the time it spends turning in place, slowing for turns and braking onto the goal. Also the
collided share. Prints one Markdown table and a JSON record.
"""

import argparse
import csv
import heapq
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

VARIANTS = [
    ("conventional", "conventional", "auto"),
    ("vortex-cw", "vortex", "cw"),
    ("vortex-ccw", "vortex", "ccw"),
    ("vortex-auto", "vortex", "auto"),
    ("hybrid-auto", "hybrid", "auto"),
]

# TurtleBot3 Burger: 0.105 m radius, 0.22 m/s, 2.84 rad/s; a_max and alpha_max as in
# docs/how-to/unicycle.md.
TB3 = dict(radius=0.105, v_max=0.22, w_max=2.84, a_max=2.5, alpha_max=10.0)
# On a Moving AI map (1 unit = 1 cell, planner.speed 1, planner.step 1, so dt = 1 s): a body
# that fills 80% of a cell's width, the planner's speed, TurtleBot3's turn rate.
MOVINGAI = dict(radius=0.4, v_max=1.0, w_max=2.84)
MAPS = ["arena", "den312d"]
TB3_MAP = "tests/data/maps/turtlebot3_world/map.pgm"
TB3_ORIGIN, TB3_RES = (-10.0, -10.0), 0.05
TB3_GOAL, TB3_TOLERANCE, TB3_SPEED, TB3_STEP = (0.55, 0.0), 0.1, 1.0, 0.05


def robot_sets(robot):
    out = ["--set", "robot.model=unicycle"]
    for k, v in robot.items():
        out += ["--set", f"robot.{k}={v}"]
    return out


def median(xs):
    return statistics.median(xs) if xs else None


def summarise(rows):
    """rows: (variant, outcome, length_ratio, time_ratio) -> per variant: runs, the reached and
    collided shares, and the median ratios of the reached runs."""
    out = {}
    for label, _, _ in VARIANTS:
        mine = [r for r in rows if r[0] == label]
        reached = [r for r in mine if r[1] == "reached"]
        collided = [r for r in mine if r[1] == "collided"]
        out[label] = dict(
            runs=len(mine),
            reached=len(reached) / len(mine) if mine else None,
            collided=len(collided) / len(mine) if mine else None,
            length_ratio=median([r[2] for r in reached if r[2] is not None]),
            time_ratio=median([r[3] for r in reached if r[3] is not None]),
        )
    return out


def movingai(binary, name, robot, limit, out):
    folder = f"tests/data/maps/movingai_{name}"
    cmd = [binary] + (robot_sets(robot) if robot else [])
    cmd += ["movingai", f"{folder}/{name}.map", f"{folder}/{name}.map.scen", "--out-dir", out]
    if limit:
        cmd += ["--limit", str(limit)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    v = robot["v_max"] if robot else 1.0
    dt = 1.0  # planner.step / planner.speed on a map scene of its own
    rows = []
    with open(os.path.join(out, "runs.csv")) as f:
        for r in csv.DictReader(f):
            astar = float(r["astar_length"])
            reached = r["outcome"] == "reached" and astar > 0
            length = time_ = None
            if reached:
                gap = float(r["distance_to_goal"])
                length = (float(r["path_length"]) + gap) / astar
                time_ = (int(r["iterations"]) * dt + gap / v) / (astar / v)
            rows.append((r["variant"], r["outcome"], length, time_))
    return rows


def read_pgm(path):
    data = open(path, "rb").read()
    fields, i = [], 0
    while len(fields) < 4:
        while data[i : i + 1].isspace():
            i += 1
        if data[i : i + 1] == b"#":
            while data[i : i + 1] != b"\n":
                i += 1
            continue
        j = i
        while not data[j : j + 1].isspace():
            j += 1
        fields.append(data[i:j])
        i = j
    assert fields[0] == b"P5", "expected a binary PGM"
    w, h = int(fields[1]), int(fields[2])
    pixels = data[i + 1 : i + 1 + w * h]
    # map_server, trinary, negate 0: p = (255 - v) / 255; free below 0.196, occupied above
    # 0.65, unknown between; unknown cells count as obstacles (tb3-world's default). Row 0 is
    # the top: grid row j is image row h - 1 - j.
    blocked = [[False] * w for _ in range(h)]
    for row in range(h):
        for x in range(w):
            p = (255 - pixels[row * w + x]) / 255
            blocked[h - 1 - row][x] = not p < 0.196
    return w, h, blocked


def grown(w, h, blocked, r, res):
    """Every free cell whose centre lies within r of a blocked cell's square, blocked too."""
    if r == 0:
        return blocked
    out = [row[:] for row in blocked]
    reach = math.ceil(r / res)
    for j in range(h):
        for i in range(w):
            if not blocked[j][i]:
                continue
            for y in range(max(0, j - reach), min(h, j + reach + 1)):
                for x in range(max(0, i - reach), min(w, i + reach + 1)):
                    if out[y][x]:
                        continue
                    dx = max(abs(x - i) - 0.5, 0.0) * res
                    dy = max(abs(y - j) - 0.5, 0.0) * res
                    if math.hypot(dx, dy) < r:
                        out[y][x] = True
    return out


def distances_from(w, h, blocked, cell, res):
    """Octile Dijkstra from `cell` over free cells, no corner cutting; lengths in metres."""
    dist = {cell: 0.0}
    heap = [(0.0, cell)]
    steps = [(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if (dx, dy) != (0, 0)]
    free = lambda x, y: 0 <= x < w and 0 <= y < h and not blocked[y][x]
    while heap:
        d, (x, y) = heapq.heappop(heap)
        if d > dist[(x, y)]:
            continue
        for dx, dy in steps:
            nx, ny = x + dx, y + dy
            if not free(nx, ny):
                continue
            if dx and dy and not (free(x + dx, y) and free(x, y + dy)):
                continue
            nd = d + (math.sqrt(2) if dx and dy else 1.0)
            if nd < dist.get((nx, ny), math.inf):
                dist[(nx, ny)] = nd
                heapq.heappush(heap, (nd, (nx, ny)))
    return {c: d * res for c, d in dist.items()}


def tb3(binary, spacing):
    w, h, blocked = read_pgm(TB3_MAP)
    grids = {"point": blocked, "unicycle": grown(w, h, blocked, TB3["radius"], TB3_RES)}
    cell_of = lambda q: tuple(int(math.floor((q[k] - TB3_ORIGIN[k]) / TB3_RES)) for k in (0, 1))
    goal = cell_of(TB3_GOAL)
    astar = {m: distances_from(w, h, g, goal, TB3_RES) for m, g in grids.items()}
    stride = max(1, round(spacing / TB3_RES))
    starts = []
    for j in range(stride // 2, h, stride):
        for i in range(stride // 2, w, stride):
            q = (TB3_ORIGIN[0] + TB3_RES * (i + 0.5), TB3_ORIGIN[1] + TB3_RES * (j + 0.5))
            far = math.dist(q, TB3_GOAL) > TB3_TOLERANCE
            # The same starts for both: free for the body, and reachable for it.
            if far and (i, j) in astar["unicycle"]:
                starts.append((q, (i, j)))
    rows = {"point": [], "unicycle": []}
    refused = 0
    for model in ("point", "unicycle"):
        top = TB3["v_max"] if model == "unicycle" else TB3_SPEED
        sets = robot_sets(TB3) if model == "unicycle" else []
        for q, cell in starts:
            for label, mode, direction in VARIANTS:
                cmd = [binary, "--scene", "tb3-world", *sets]
                cmd += ["--set", f"start=[{q[0]:.3f}, {q[1]:.3f}]"]
                cmd += ["plan", "--json", "--mode", mode, "--direction", direction]
                p = subprocess.run(cmd, capture_output=True, text=True)
                if p.returncode != 0:
                    refused += 1
                    print(f"refused: {' '.join(cmd)}: {p.stderr.strip()}", file=sys.stderr)
                    continue
                r = json.loads(p.stdout)
                best = astar[model][cell]
                reached = r["outcome"] == "reached"
                length = time_ = None
                if reached:
                    gap = r["distance_to_goal"]
                    length = (r["path_length"] + gap) / best
                    t = r.get("arrival_time")
                    if t is None:  # a point robot in a still scene: step / speed an iteration
                        t = r["iterations"] * TB3_STEP / TB3_SPEED
                    time_ = (t + gap / top) / (best / top)
                rows[model].append((label, r["outcome"], length, time_))
    return rows, len(starts), refused


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default="target/release/vortex-apf")
    ap.add_argument("--out", default=None, help="folder for the movingai runs (default: temp)")
    ap.add_argument("--spacing", type=float, default=0.25, help="tb3-world start spacing, metres")
    ap.add_argument("--limit", type=int, default=None, help="movingai --limit")
    args = ap.parse_args()
    out = args.out or tempfile.mkdtemp(prefix="robot-bodies-")
    record = {}
    for name in MAPS:
        for model, robot in (("point", None), ("unicycle", MOVINGAI)):
            t0 = time.time()
            rows = movingai(args.bin, name, robot, args.limit, os.path.join(out, f"{name}-{model}"))
            record[f"{name}/{model}"] = summarise(rows)
            print(f"{name} {model}: {len(rows)} runs in {time.time() - t0:.1f} s", file=sys.stderr)
    t0 = time.time()
    rows, starts, refused = tb3(args.bin, args.spacing)
    for model in ("point", "unicycle"):
        record[f"tb3-world/{model}"] = summarise(rows[model])
    print(f"tb3-world: {starts} starts x 5 variants x 2 models in {time.time() - t0:.1f} s, "
          f"{refused} refused", file=sys.stderr)
    fmt = lambda x, pct=False: "–" if x is None else (f"{100 * x:.1f}%" if pct else f"{x:.2f}")
    print("| map | model | variant | runs | reached | collided | median length ratio "
          "| median time ratio |")
    print("|---|---|---|---|---|---|---|---|")
    for key, summary in record.items():
        name, model = key.split("/")
        for label, s in summary.items():
            print(f"| {name} | {model} | {label} | {s['runs']} | {fmt(s['reached'], True)} "
                  f"| {fmt(s['collided'], True)} | {fmt(s['length_ratio'])} "
                  f"| {fmt(s['time_ratio'])} |")
    print(json.dumps(record))


if __name__ == "__main__":
    main()
