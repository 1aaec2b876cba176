"""vortex_apf: artificial potential field path planning with vortex fields, from Python.

The same library as the ``vortex-apf`` command line, in-process::

    import vortex_apf as va
    scene = va.Scene.builtin("sarog")
    f = scene.field(size=(400, 400))              # U, U_a, U_r, F_x, F_y as NumPy arrays
    plan = scene.plan(mode="conventional")         # as `plan --json`
    basins = scene.basins(size=(128, 128))         # outcome codes per start
    scene.render(size=(800, 600))                  # a figure, shown inline in Jupyter

``potential_field_planning`` has PythonRobotics' signature, so a script written for
PythonRobotics' ``potential_field_planning.py`` switches by changing its import.

Bad input raises ``ValueError`` with the CLI's one-line message, a missing file
``FileNotFoundError``, a GPU failure ``RuntimeError``. Heavy calls release the GIL.
"""

from . import _core
from .results import Basins, CrowdPlan, Field, Figure, Plan
from .robotics import potential_field_planning
from .scene import Scene
from .study import movingai

#: The field modes the model knows (``FieldMode::ALL``), in its order.
MODES: tuple = tuple(_core.mode_names())
#: The vortex directions.
DIRECTIONS: tuple = tuple(_core.direction_names())
#: The planner's outcomes; a basin map's code for each is its index here.
OUTCOMES: tuple = tuple(_core.outcome_names())
#: The built-in scenes.
BUILTIN_SCENES: tuple = tuple(_core.builtin_scene_names())


def adapter():
    """The GPU adapter this process computes and draws on (``"name (backend)"``), or ``None``.

    Opens the process's one device if it is not open yet.
    """
    return _core.adapter()


__all__ = [
    "Scene",
    "Field",
    "CrowdPlan",
    "Plan",
    "Basins",
    "Figure",
    "movingai",
    "potential_field_planning",
    "adapter",
    "MODES",
    "DIRECTIONS",
    "OUTCOMES",
    "BUILTIN_SCENES",
]
