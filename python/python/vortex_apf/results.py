"""What the computing calls return: a field grid, a plan, basin maps and a figure."""

from __future__ import annotations

from typing import Any, Dict, List, Optional

import numpy as np

from . import _core


class Field:
    """A field grid: ``U`` (U_t), ``U_a``, ``U_r``, ``F_x``, ``F_y`` as ``(H, W)`` float32 arrays.

    Row index = y index, row 0 at ``ymin``, as ``np.meshgrid(xs, ys)`` lays them out; draw with
    ``plt.imshow(f.U, origin="lower", extent=f.extent)``. ``U``, ``F_x`` and ``F_y`` are the
    evaluator's own buffers, handed to NumPy without a copy. ``U_a`` is computed on first use
    (closed form, f64 then float32) and ``U_r = U - U_a``, since U_t = U_a + Σ U_r.
    """

    def __init__(self, core, u, fx, fy, xs, ys, extent, evaluated_on):
        self._core = core
        self.U: np.ndarray = u
        self.F_x: np.ndarray = fx
        self.F_y: np.ndarray = fy
        #: Cell centres' x (W) and y (H), float64.
        self.xs: np.ndarray = xs
        self.ys: np.ndarray = ys
        #: (xmin, xmax, ymin, ymax) of the scene's bounds.
        self.extent = extent
        #: Who computed it: ``"the CPU"`` or the adapter (``"name (backend)"``).
        self.evaluated_on: str = evaluated_on
        self._u_a: Optional[np.ndarray] = None

    @property
    def U_a(self) -> np.ndarray:
        """The attractive potential (eqs. 1–2, the scene's law)."""
        if self._u_a is None:
            self._u_a = self._core.attractive_potential(self.xs.tolist(), self.ys.tolist())
        return self._u_a

    @property
    def U_r(self) -> np.ndarray:
        """The repulsive potentials' sum, U_t − U_a."""
        return self.U - self.U_a

    @property
    def shape(self):
        """(H, W)."""
        return self.U.shape

    def __repr__(self) -> str:
        h, w = self.shape
        return f"Field({w}x{h}, extent={self.extent}, on {self.evaluated_on})"


class Plan:
    """One planner run, as ``plan --json``: ``to_dict()`` is that object.

    ``path`` is an ``(N, 2)`` array; ``steps`` and ``length`` are ``iterations`` and
    ``path_length``; ``clearance`` the closest the path came to any body; ``trap_kind`` the
    trap's kind (``minimum``, ``saddle``, ``maximum``) when ``outcome == "trapped"``. In a
    moving scene ``times`` is every path point's time (an ``(N,)`` array), ``arrival_time``
    when the goal was reached and ``min_clearance_time`` when the robot came closest to a body;
    all three are ``None`` in a still scene. A unicycle (``robot.model = "unicycle"``) has, like
    ``times``, one entry per path point in ``headings`` (radians from +x), ``speeds`` (units per
    second) and ``turn_rates`` (radians per second), ``(N,)`` arrays; they are ``None`` for a
    point robot.
    """

    def __init__(self, data: Dict[str, Any]):
        self._data = data
        self.outcome: str = data["outcome"]
        self.mode: str = data["mode"]
        self.direction: str = data["direction"]
        self.steps: int = data["iterations"]
        self.length: float = data["path_length"]
        self.distance_to_goal: float = data["distance_to_goal"]
        self.turning: float = data["turning"]
        self.min_clearance = np.asarray(data["min_clearance"], dtype=float)
        self.map_clearance: Optional[float] = data.get("map_clearance")
        self.trap: Optional[Dict[str, Any]] = data.get("trap")
        self.collided_with: Optional[int] = data.get("collided_with")
        self.path = np.asarray(data["path"], dtype=float).reshape(-1, 2)
        self.times = _array(data, "times")
        self.headings = _array(data, "headings")
        self.speeds = _array(data, "speeds")
        self.turn_rates = _array(data, "turn_rates")
        self.arrival_time: Optional[float] = data.get("arrival_time")
        self.min_clearance_time: Optional[float] = data.get("min_clearance_time")

    @property
    def reached(self) -> bool:
        return self.outcome == "reached"

    @property
    def trap_kind(self) -> Optional[str]:
        return None if self.trap is None else self.trap["kind"]

    @property
    def clearance(self) -> Optional[float]:
        """The closest the path came to any obstacle or blocked map cell, or ``None`` (in a
        moving scene, at any instant of the run)."""
        if "clearance" in self._data:
            return self._data["clearance"]
        values = list(self.min_clearance)
        if self.map_clearance is not None:
            values.append(self.map_clearance)
        return min(values) if values else None

    def to_dict(self) -> Dict[str, Any]:
        """The object ``vortex-apf plan --json`` prints."""
        return dict(self._data)

    def __repr__(self) -> str:
        trap = f", {self.trap_kind}" if self.trap else ""
        return (
            f"Plan({self.mode}/{self.direction}: {self.outcome}{trap} after {self.steps} steps, "
            f"length {self.length:.2f})"
        )


class CrowdPlan:
    """Every robot of a scene with ``[[robots]]``, planned together, as one of
    ``plan --json``'s ``runs``: ``to_dict()`` is that object.

    ``robots`` is a list of dicts, one per robot (``outcome`` — reached, collided, trapped,
    deadlock or iteration_limit —, ``hit``, ``length``, ``arrival``, ``path``, ``times``, its
    ``mode``, ``direction``, ``radius`` and ``speed``). ``positions`` is a ``(T, N, 2)`` array:
    every robot's position at each of the run's ``T`` iterations (where it stopped, after it
    stopped), ``times`` the ``(T,)`` times of those iterations. ``success``, ``collisions``,
    ``deadlocks``, ``makespan`` (``None`` unless every robot arrived), ``arrival_sum`` and
    ``least_separation`` (surface to surface, with ``least_separation_time``) are the run's.
    """

    def __init__(self, data: Dict[str, Any]):
        self._data = data
        self.robots: List[Dict[str, Any]] = data["robots"]
        self.outcomes: List[str] = [r["outcome"] for r in self.robots]
        self.success: float = data["success"]
        self.collisions: int = data["collisions"]
        self.deadlocks: int = data["deadlocks"]
        self.makespan: Optional[float] = data.get("makespan")
        self.arrival_sum: float = data["arrival_sum"]
        self.least_separation: Optional[float] = data.get("least_separation")
        self.least_separation_time: Optional[float] = data.get("least_separation_time")
        self.steps: int = data["iterations"]
        self.step_time: float = data["step_time"]
        count = self.steps + 1
        self.positions = np.stack(
            [_held(np.asarray(r["path"], dtype=float).reshape(-1, 2), count) for r in self.robots],
            axis=1,
        )
        start = self.robots[0]["times"][0] if self.robots[0]["times"] else 0.0
        self.times = start + self.step_time * np.arange(count)

    def to_dict(self) -> Dict[str, Any]:
        """The run as ``vortex-apf plan --json`` prints it, one of its ``runs``."""
        return dict(self._data)

    def __repr__(self) -> str:
        reached = self.outcomes.count("reached")
        return (
            f"CrowdPlan({self._data['variant']}: {reached}/{len(self.robots)} reached, "
            f"{self.collisions} collisions, {self.deadlocks} deadlocks)"
        )


def _held(path: np.ndarray, count: int) -> np.ndarray:
    """``path`` as ``count`` rows, its last row repeated after it ends."""
    if len(path) >= count:
        return path[:count]
    return np.concatenate([path, np.repeat(path[-1:], count - len(path), axis=0)])


def _array(data: Dict[str, Any], key: str) -> Optional[np.ndarray]:
    """``data[key]`` as a float array, or ``None`` when the plan has no such key."""
    values = data.get(key)
    return None if values is None else np.asarray(values, dtype=float)


class Figure:
    """A figure as PNG: shown inline by Jupyter (``_repr_png_``), saved, or read as pixels."""

    def __init__(self, png: bytes, adapter: str = ""):
        self.png = png
        #: The adapter it was drawn on.
        self.adapter = adapter

    def to_numpy(self) -> np.ndarray:
        """The pixels, ``(H, W, 4)`` uint8 RGBA, row 0 at the top."""
        return _core.decode_png(self.png)

    def save(self, path) -> None:
        """Writes the PNG to ``path``."""
        with open(path, "wb") as f:
            f.write(self.png)

    def _repr_png_(self) -> bytes:
        return self.png

    @property
    def size(self):
        """(width, height) in pixels."""
        h, w, _ = self.to_numpy().shape
        return w, h

    def __repr__(self) -> str:
        w, h = self.size
        return f"Figure({w}x{h}, {len(self.png)} bytes PNG)"


class Basins:
    """Basin maps: for each mode, the outcome of a robot started at every cell centre.

    ``codes[mode]`` is an ``(H, W)`` uint8 array of outcome codes (``CODES`` names them:
    the planner's outcomes in order, then ``blocked`` for starts on a map's blocked cells),
    ``iterations[mode]`` the steps each took, ``shares[mode]`` each outcome's share of the free
    starts, ``blocked`` the share of all starts that are blocked. ``to_dict()`` is
    ``basins --json``; the figure is ``basins --out``'s picture.
    """

    #: Code → name.
    CODES: Dict[int, str] = {
        **dict(enumerate(_core.outcome_names())),
        len(_core.outcome_names()): "blocked",
    }

    def __init__(self, core: _core.BasinSet):
        self._core = core
        self.modes: List[str] = core.modes()
        outcomes = _core.outcome_names()
        self.codes = {m: core.codes(i) for i, m in enumerate(self.modes)}
        self.iterations = {m: core.iterations(i) for i, m in enumerate(self.modes)}
        self.shares = {
            m: dict(zip(outcomes, core.shares(i))) for i, m in enumerate(self.modes)
        }
        self.blocked: float = core.blocked_share()

    def to_dict(self) -> Dict[str, Any]:
        """The object ``vortex-apf basins --json`` prints."""
        data: Dict[str, Any] = {m: dict(s) for m, s in self.shares.items()}
        data["blocked"] = self.blocked
        return data

    def figure(self, panel: int = 640) -> Figure:
        """The maps side by side, ``panel`` pixels square each, as ``basins --panel`` draws."""
        return Figure(self._core.to_png(panel))

    def _repr_png_(self) -> bytes:
        return self._core.to_png(320)

    def __repr__(self) -> str:
        h, w = next(iter(self.codes.values())).shape
        reached = ", ".join(f"{m} {100 * s['reached']:.1f}%" for m, s in self.shares.items())
        return f"Basins({w}x{h}: reached {reached})"
