"""How fast `Scene.field` is, against the Rust library's own call and against PythonRobotics.

    python python/benchmarks/field_speed.py [--size 2048] [--pythonrobotics FILE]

1. `Scene.field` at SIZE² on the paper's scene against the library's own `Evaluator::field`
   call on the same grid in the same process (`_core.time_library_field`: no arrays handed to
   Python), the two alternated: the wrapper's overhead, which should be at most 1.2×.
2. PythonRobotics' `calc_potential_field`, run as it is, on its own example's area at a
   resolution that makes SIZE cells across, against `Scene.field` on the same cells with the
   same gains (see `vortex_apf.robotics`). FILE is PythonRobotics'
   `PathPlanning/PotentialFieldPlanning/potential_field_planning.py` (MIT; not shipped here:
   take it from a PythonRobotics checkout). Without it, part 2 is left out.

Medians of several runs; prints one line per measurement and a JSON record at the end.
"""

import argparse
import importlib.util
import json
import statistics
import time

import vortex_apf as va
from vortex_apf import _core
from vortex_apf.robotics import robotics_scene

# PythonRobotics' example (its main()).
EXAMPLE = dict(sx=0.0, sy=10.0, gx=30.0, gy=30.0, ox=[15.0, 5.0, 20.0, 25.0], oy=[25.0, 15.0, 26.0, 25.0], rr=5.0)


def median_seconds(call, repetitions):
    call()  # warm-up: the device, the pipelines, the caches
    times = []
    for _ in range(repetitions):
        started = time.perf_counter()
        call()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def overhead(size, backend, repetitions):
    scene = va.Scene.builtin("sarog")
    wrapped_call = lambda: scene.field(size=(size, size), backend=backend)
    library_call = lambda: _core.time_library_field(scene._core, size, size, backend, 1)[0]
    wrapped_call(), library_call()  # warm-up: the device, the pipelines, the caches
    # Alternated, so a change in the machine's load falls on both alike.
    wrapped, library = [], []
    for _ in range(repetitions):
        started = time.perf_counter()
        wrapped_call()
        wrapped.append(time.perf_counter() - started)
        library.append(library_call())
    wrapped, library = statistics.median(wrapped), statistics.median(library)
    on = scene.field(size=(8, 8), backend=backend).evaluated_on
    print(f"Scene.field {size}x{size} ({backend}, on {on}): {wrapped * 1e3:.1f} ms; "
          f"the library's call {library * 1e3:.1f} ms; ratio {wrapped / library:.3f}")
    return {"size": size, "backend": backend, "on": on, "scene_field_s": wrapped,
            "library_s": library, "ratio": wrapped / library}


def load_pythonrobotics(path):
    spec = importlib.util.spec_from_file_location("potential_field_planning", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.show_animation = False
    return module


def against_pythonrobotics(path, size, repetitions):
    pr = load_pythonrobotics(path)
    e = EXAMPLE
    # Its area is the points' extent plus AREA_WIDTH; SIZE cells across its width.
    width = max(e["ox"] + [e["sx"], e["gx"]]) - min(e["ox"] + [e["sx"], e["gx"]]) + pr.AREA_WIDTH
    reso = width / size
    started = time.perf_counter()
    pmap, _, _ = pr.calc_potential_field(e["gx"], e["gy"], e["ox"], e["oy"], reso, e["rr"], e["sx"], e["sy"])
    theirs = time.perf_counter() - started
    xw, yw = len(pmap), len(pmap[0])
    scene = robotics_scene(e["sx"], e["sy"], e["gx"], e["gy"], e["ox"], e["oy"], reso, e["rr"])
    ours = median_seconds(lambda: scene.field(size=(xw, yw)), repetitions)
    cells = xw * yw
    print(f"PythonRobotics calc_potential_field {xw}x{yw}: {theirs:.2f} s "
          f"({cells / theirs / 1e6:.3f} M cells/s); Scene.field on the same cells "
          f"{ours * 1e3:.1f} ms ({cells / ours / 1e6:.1f} M cells/s); {theirs / ours:.0f}x faster")
    return {"grid": [xw, yw], "pythonrobotics_s": theirs, "scene_field_s": ours,
            "speedup": theirs / ours}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=2048)
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--pythonrobotics", metavar="FILE")
    args = parser.parse_args()
    record = {"adapter": va.adapter(), "overhead": []}
    for backend in ("auto", "cpu", "gpu"):
        record["overhead"].append(overhead(args.size, backend, args.repetitions))
    if args.pythonrobotics:
        record["pythonrobotics"] = against_pythonrobotics(args.pythonrobotics, args.size, args.repetitions)
    print(json.dumps(record))


if __name__ == "__main__":
    main()
