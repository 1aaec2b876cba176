"""The Moving AI study from Python."""

from __future__ import annotations

import errno
import json
import os
from typing import Any, Dict, Optional, Sequence, Union

from . import _core
from .scene import _toml_value

PathLike = Union[str, os.PathLike]


def movingai(
    map: PathLike,
    scen: PathLike,
    modes: Optional[Sequence[str]] = None,
    limit: Optional[int] = None,
    set: Optional[Dict[str, Any]] = None,
) -> Dict[str, Any]:
    """Every scenario of ``scen`` on ``map`` with each planner variant, against A*.

    Returns the object ``vortex-apf movingai MAP SCEN --json`` prints. ``modes`` are variant
    names (``conventional``, ``vortex-cw``, ... as ``--modes`` takes them; all by default),
    ``limit`` runs the first N scenarios, ``set`` maps scene keys to values as ``--set`` does.
    """
    paths = []
    for p in (map, scen):
        text = os.fspath(p)
        if not os.path.exists(text):
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), text)
        paths.append(text)
    if isinstance(modes, str):
        modes = [m for m in modes.split(",") if m]
    overrides = [f"{k}={_toml_value(v)}" for k, v in (set or {}).items()]
    text = _core.movingai(paths[0], paths[1], None if modes is None else list(modes), limit, overrides)
    return json.loads(text)
