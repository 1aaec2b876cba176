"""``Scene``: one validated scene, read as the CLI reads ``--scene`` and ``--set``."""

from __future__ import annotations

import errno
import json
import os
import tempfile
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

from . import _core
from .results import Basins, CrowdPlan, Field, Figure, Plan

Size = Tuple[int, int]
ModeList = Union[str, Sequence[str], None]

#: `basins`' modes when none are named, as the CLI's `basins --modes` default.
DEFAULT_BASIN_MODES = "conventional,vortex,hybrid"


def _toml_value(value: Any) -> str:
    """A Python value as the text of a ``--set KEY=VALUE`` value.

    Strings go as they are (the CLI reads a word that is not TOML as a string, so
    ``set("field.mode", "vortex")`` needs no quotes); numbers, booleans and sequences as TOML.
    """
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(float(value)) if isinstance(value, float) else str(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_item(v) for v in value) + "]"
    if hasattr(value, "tolist"):  # a NumPy array or scalar
        return _toml_value(value.tolist())
    raise ValueError(f"cannot write {type(value).__name__} {value!r} as a scene value")


def _toml_item(value: Any) -> str:
    """An element inside a TOML array: strings are quoted there."""
    return json.dumps(value) if isinstance(value, str) else _toml_value(value)


def _size(size: Any, what: str = "size") -> Size:
    """``(W, H)``, or one number for a square, as two ints."""
    if isinstance(size, int):
        return size, size
    try:
        w, h = size
        return int(w), int(h)
    except (TypeError, ValueError):
        raise ValueError(f"{what} {size!r}: expected (width, height)") from None


def _mode_list(modes: ModeList) -> Optional[str]:
    """A list of modes as the CLI's comma-separated ``--modes`` text."""
    if modes is None or isinstance(modes, str):
        return modes
    return ",".join(modes)


class Scene:
    """A scene: bounds, start, goal, obstacles (or a map) and every gain.

    Make one with :meth:`builtin`, :meth:`load`, :meth:`from_toml` or :meth:`from_dict`;
    change a key with :meth:`set`. Every rule of the scene file applies: a broken scene raises
    ``ValueError`` with the CLI's message.
    """

    def __init__(self, core: _core.Scene, source: Tuple[str, ...], overrides=()):
        # Use the class methods: this keeps how the scene was read, so `set` can read it again.
        self._core = core
        self._source = source
        self._overrides = list(overrides)
        self._summary = json.loads(core.summary_json())

    # -- reading --------------------------------------------------------------------------

    @classmethod
    def builtin(cls, name: str = "sarog") -> "Scene":
        """A built-in scene by name (``vortex_apf.BUILTIN_SCENES`` lists them)."""
        known = _core.builtin_scene_names()
        if name not in known:
            raise ValueError(f"unknown built-in scene `{name}` (built-in: {', '.join(known)})")
        return cls._read(("load", name), [])

    @classmethod
    def load(
        cls,
        path: Union[str, os.PathLike],
        start: Optional[Sequence[float]] = None,
        goal: Optional[Sequence[float]] = None,
    ) -> "Scene":
        """A scene file (TOML) or a map: ROS map_server ``.yaml`` or Moving AI ``.map``.

        A map by itself gets the CLI's gains for its size and needs a ``start`` and a ``goal``
        (world units): ``Scene.load("arena.map", start=(3, 3), goal=(40, 20))`` is
        ``--scene arena.map --set start=[3,3] --set goal=[40,20]``.
        """
        overrides = [
            f"{key}={_toml_value(list(point))}"
            for key, point in (("start", start), ("goal", goal))
            if point is not None
        ]
        return cls._read(("load", cls._existing(path)), overrides)

    @classmethod
    def from_toml(cls, text: str, name: str = "<string>") -> "Scene":
        """A scene from the text of a scene file; ``name`` is what error messages call it."""
        return cls._read(("toml", text, name), [])

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], name: str = "<dict>") -> "Scene":
        """A scene from a dict shaped as the scene file (``{"bounds": [...], "gains": {...}}``)."""
        return cls.from_toml(_core.toml_from_json(json.dumps(data), name), name)

    @staticmethod
    def _existing(path: Union[str, os.PathLike]) -> str:
        text = os.fspath(path)
        if not os.path.exists(text):
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), text)
        return text

    @classmethod
    def _read(cls, source: Tuple[str, ...], overrides: Sequence[str]) -> "Scene":
        if source[0] == "load":
            core = _core.Scene.load(source[1], list(overrides))
        else:
            core = _core.Scene.from_toml(source[1], source[2], list(overrides))
        return cls(core, source, overrides)

    def set(self, key: str, value: Any) -> "Scene":
        """Changes one key, as ``--set KEY=VALUE`` does: ``scene.set("gains.rho0", 40)``.

        ``obstacles.N.KEY`` addresses obstacle N (from 0). The scene is validated again; a bad
        value raises ``ValueError`` and leaves the scene as it was. Returns the scene.
        """
        overrides = self._overrides + [f"{key}={_toml_value(value)}"]
        changed = self._read(self._source, overrides)
        self._core, self._overrides, self._summary = changed._core, overrides, changed._summary
        return self

    def _at(self, time: Optional[float]) -> "_core.Scene":
        """The compiled scene at start time ``time`` (its ``time`` key; ``None``: as it is),
        validated as ``--time`` is: a bad time raises ``ValueError``."""
        if time is None:
            return self._core
        return self._read(self._source, self._overrides + [f"time={float(time)!r}"])._core

    def to_toml(self) -> str:
        """The scene as a scene file; :meth:`from_toml` reads it back to an equal scene."""
        return self._core.to_toml()

    # -- what it is -----------------------------------------------------------------------

    name = property(lambda self: self._summary["name"], doc="The scene's name.")
    bounds = property(
        lambda self: tuple(self._summary["bounds"]), doc="(xmin, ymin, xmax, ymax)."
    )
    start = property(lambda self: tuple(self._summary["start"]), doc="The robot's start.")
    goal = property(lambda self: tuple(self._summary["goal"]), doc="The goal.")
    mode = property(lambda self: self._summary["mode"], doc="The field mode (`field.mode`).")
    direction = property(
        lambda self: self._summary["direction"], doc="The vortex direction (`field.direction`)."
    )

    @property
    def extent(self) -> Tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax), for ``plt.imshow(..., origin="lower", extent=...)``."""
        x0, y0, x1, y1 = self.bounds
        return (x0, x1, y0, y1)

    def __repr__(self) -> str:
        s = self._summary
        bodies = f"{s['obstacles']} obstacles"
        if s["map"] is not None:
            bodies += f", map {s['map']!r} ({s['bodies'] - s['obstacles']} components)"
        return (
            f"Scene({s['name']!r}, bounds={tuple(s['bounds'])}, start={tuple(s['start'])}, "
            f"goal={tuple(s['goal'])}, mode={s['mode']!r}, direction={s['direction']!r}, {bodies})"
        )

    # -- computing ------------------------------------------------------------------------

    def field(
        self,
        size: Any = (512, 512),
        mode: Optional[str] = None,
        direction: Optional[str] = None,
        backend: str = "auto",
        time: Optional[float] = None,
    ) -> Field:
        """U_t, U_a, U_r, F_x, F_y over the bounds on a ``size=(W, H)`` grid of cell centres.

        ``backend`` is the CLI's ``--backend``: ``auto`` (the GPU on a hardware adapter, the
        CPU beside a software one or without one), ``gpu`` or ``cpu`` (the f64 reference).
        ``time`` (seconds) is the CLI's ``--time``: the field with every moving body and the
        goal where they are then.
        """
        w, h = _size(size)
        core = self._at(time)
        u, fx, fy, xs, ys, on = core.field(w, h, mode, direction, backend)
        return Field(core, u, fx, fy, xs, ys, self.extent, on)

    def plan(
        self,
        mode: Optional[str] = None,
        direction: Optional[str] = None,
        time: Optional[float] = None,
    ) -> Union[Plan, CrowdPlan]:
        """The planner's run from the start, on the exact f64 field, as ``plan --json``; in a
        moving scene it starts at ``time`` (default: the scene's own) and its iterations see
        the world as it is then. A scene with ``[[robots]]`` plans every robot together and
        returns a ``CrowdPlan`` (every robot in ``mode`` when given, else each in its own)."""
        data = json.loads(self._at(time).plan_json(mode, direction))
        return CrowdPlan(data) if "success" in data else Plan(data)

    def basins(
        self,
        size: Any = (256, 256),
        modes: ModeList = None,
        mode: Optional[str] = None,
        backend: str = "auto",
        time: Optional[float] = None,
    ) -> Basins:
        """A robot started at every cell centre of a ``size`` grid, for each of ``modes``.

        ``modes`` is a list or the CLI's comma-separated text (default
        conventional, vortex, hybrid); ``mode`` names a single one. In a moving scene every
        robot starts at ``time`` (default: the scene's own).
        """
        if mode is not None and modes is not None:
            raise ValueError("basins: give `modes` or `mode`, not both")
        w, h = _size(size)
        names = mode if mode is not None else (_mode_list(modes) or DEFAULT_BASIN_MODES)
        return Basins(self._at(time).basins(w, h, names, backend))

    def critical_points(
        self,
        size: Any = (512, 512),
        mode: Optional[str] = None,
        direction: Optional[str] = None,
        backend: str = "auto",
        time: Optional[float] = None,
    ) -> list:
        """The field's stationary points, as ``critical --json``: dicts of ``position``,
        ``kind`` (minimum, saddle, maximum), ``potential`` and ``spirals``; at ``time`` in a
        moving scene."""
        w, h = _size(size)
        return json.loads(self._at(time).critical_json(w, h, mode, direction, backend))

    def render(
        self,
        size: Any = (1600, 1200),
        layers: Optional[str] = None,
        modes: ModeList = None,
        colormap: Optional[str] = None,
        scale: Optional[str] = None,
        limits: Optional[str] = None,
        grid: Any = None,
        title: Optional[str] = None,
        backend: str = "auto",
        time: Optional[float] = None,
    ) -> Figure:
        """The figure ``vortex-apf render`` draws, with the same options (see its ``--help``).

        ``layers`` is a list or changes to the default (``"+streamlines,-arrows"``); unset
        options follow the scene's ``[render]`` section. Drawn on the GPU adapter. In a moving
        scene the field and bodies are drawn as they are at ``time`` and the paths start then.
        """
        w, h = _size(size)
        cells = None if grid is None else _size(grid, "grid")
        style = (layers, colormap, scale, limits)
        with tempfile.TemporaryDirectory(prefix="vortex-apf-") as folder:
            path = os.path.join(folder, "figure.png")
            adapter = self._at(time).render_png(
                path, w, h, style, _mode_list(modes), cells, title, backend
            )
            with open(path, "rb") as f:
                return Figure(f.read(), adapter)
