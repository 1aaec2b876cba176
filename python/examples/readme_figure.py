"""Draws the README's "From Python" figure with matplotlib, through the module:

    python python/examples/readme_figure.py assets/readme/python_field.png
"""

import sys
import tomllib  # Python 3.11+

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import vortex_apf as va


def main(out):
    scene = va.Scene.builtin("sarog")
    f = scene.field(size=(400, 400), mode="vortex", direction="cw")
    fig, ax = plt.subplots(figsize=(6.4, 5.2), dpi=100)
    im = ax.imshow(np.log10(f.U), origin="lower", extent=f.extent, cmap="viridis")
    fig.colorbar(im, ax=ax, label="log10 U_t")
    X, Y = np.meshgrid(f.xs, f.ys)
    ax.streamplot(X, Y, f.F_x, f.F_y, color="white", density=1.1, linewidth=0.5, arrowsize=0.6)
    # The vortex path first: the conventional one shares its first 200 steps and ends on top.
    for mode, direction, colour in [("vortex", "cw", "orange"), ("conventional", None, "red")]:
        plan = scene.plan(mode=mode, direction=direction)
        ax.plot(plan.path[:, 0], plan.path[:, 1], color=colour, lw=2,
                label=f"{mode}: {plan.outcome} after {plan.steps} steps")
    for obstacle in tomllib.loads(scene.to_toml())["obstacles"]:  # point obstacles here
        ax.plot(*obstacle["center"], "o", color="black", markersize=6)
    ax.plot(*scene.start, "o", color="white")
    ax.plot(*scene.goal, "*", color="white", markersize=12)
    ax.set_xlim(0, 400)
    ax.set_ylim(0, 400)
    ax.set_title("vortex field (cw) of the paper's scene, from Python")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "python_field.png")
