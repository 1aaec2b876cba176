"""A vectorised NumPy twin of vortex-apf's harmonic solve, for `vortex-apf bench --harmonic`.

Solves Laplace's equation for v = ln(1 - phi) with the log-sum-exp form of the 5-point update
(Wray, Ruiken, Grupen & Zilberstein, "Log-Space Harmonic Function Path Planning", IROS 2016):
red-black successive over-relaxation of u = 1 - phi in log space with a per-cell omega (the
Rust reference's over_relax and local_omega), started coarse to fine on the same 2x2 pyramid, with the same stopping
rule (the largest change of a sweep below the tolerance) as the Rust reference in
crates/vortex-apf-model/src/harmonic/solve.rs. Each colour is updated with whole-array operations
and a mask, which is how one writes this in NumPy.

Usage: harmonic_numpy.py CELLS_FILE WIDTH HEIGHT TOLERANCE MAX_SWEEPS
CELLS_FILE holds WIDTH*HEIGHT bytes, rows from the bottom: 0 free, 1 blocked, 2 the goal.
Prints one JSON object: seconds, sweeps (finest level), total_sweeps, levels, converged.
"""

import json
import sys
import time

import numpy as np

OBSTACLE_LOG = -1.0e30
UNREACHED_LOG = 0.5 * OBSTACLE_LOG
MIN_SHRINK = 1.0 / 64.0
MAX_RELAXED_RISE = 0.02
LN_4 = np.log(4.0)
COARSEST_SIDE = 8
FREE, BLOCKED, GOAL = 0, 1, 2


def coarser(kinds):
    """2x2 blocks: the goal where one holds it, blocked where any is blocked."""
    h, w = kinds.shape
    h2, w2 = (h + 1) // 2, (w + 1) // 2
    padded = np.full((2 * h2, 2 * w2), BLOCKED, np.uint8)
    padded[:h, :w] = kinds
    blocks = padded.reshape(h2, 2, w2, 2).transpose(0, 2, 1, 3).reshape(h2, w2, 4)
    out = np.full((h2, w2), FREE, np.uint8)
    out[(blocks == BLOCKED).any(-1)] = BLOCKED
    out[(blocks == GOAL).any(-1)] = GOAL
    return out


def level_omega(kinds):
    """solve::omega: the classical optimum for a square as wide as the level's longer side."""
    across = max(max(kinds.shape), 2)
    return 2.0 / (1.0 + np.sin(np.pi / across))


def local_omega(centre, left, right, down, up, omega_max):
    """solve::local_omega: the optimum for the local Jacobi spectral radius, capped."""
    s = 2.0 / omega_max - 1.0
    rho_max = np.sqrt(max(1.0 - s * s, 0.0))
    with np.errstate(over="ignore"):
        rho = 0.5 * (np.exp((left + right) * 0.5 - centre) + np.exp((down + up) * 0.5 - centre))
    rho = np.minimum(rho, rho_max)
    return 2.0 / (1.0 + np.sqrt(1.0 - rho * rho))


def over_relax(old, mean, omega):
    """solve::over_relax: SOR of u = exp(v) in log space, with the same guards."""
    d = mean - old
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        # solve::rising_omega: less over-relaxation the larger the rise.
        rise = np.exp(np.clip(d, 0.0, MAX_RELAXED_RISE)) - 1.0
        rising = 1.0 + (omega - 1.0) * (1.0 - rise / (np.exp(MAX_RELAXED_RISE) - 1.0))
        up = mean + np.log(rising + (1.0 - rising) * np.exp(-np.maximum(d, 0.0)))
        shrink = 1.0 + omega * (np.exp(np.minimum(d, 0.0)) - 1.0)
        down = old + np.log(np.maximum(shrink, MIN_SHRINK))
    out = np.minimum(np.where(d >= 0.0, up, down), 0.0)
    plain = (omega <= 1.0) | (old <= UNREACHED_LOG) | (mean <= UNREACHED_LOG)
    plain |= (d < 0.0) & (shrink < MIN_SHRINK)
    plain |= d > MAX_RELAXED_RISE
    return np.where(plain, mean, out)


def relax(kinds, v, tolerance, max_sweeps):
    """Red-black sweeps over the padded v, in place, until the stopping rule holds."""
    h, w = kinds.shape
    omega_max = level_omega(kinds)
    jj, ii = np.indices((h, w))
    colours = [(kinds == FREE) & ((ii + jj) % 2 == parity) for parity in (0, 1)]
    change = np.inf
    for sweep in range(1, max_sweeps + 1):
        change = 0.0
        for mask in colours:
            left, right = v[1:-1, :-2], v[1:-1, 2:]
            down, up = v[:-2, 1:-1], v[2:, 1:-1]
            top = np.maximum(np.maximum(left, right), np.maximum(down, up))
            total = np.exp(left - top) + np.exp(right - top) + np.exp(down - top) + np.exp(up - top)
            mean = top + np.log(total) - LN_4
            centre = v[1:-1, 1:-1]
            omega = local_omega(centre, left, right, down, up, omega_max)
            new = over_relax(centre, mean, omega)
            if mask.any():
                change = max(change, float(np.abs(new[mask] - centre[mask]).max()))
            centre[mask] = new[mask]
        if change < tolerance:
            return sweep, change, True
    return max_sweeps, change, False


def start(kinds):
    v = np.full((kinds.shape[0] + 2, kinds.shape[1] + 2), OBSTACLE_LOG)
    v[1:-1, 1:-1][kinds == GOAL] = 0.0
    return v


def prolong(coarse_kinds, coarse_v, kinds):
    jj, ii = np.indices(kinds.shape)
    parent_kind = coarse_kinds[jj // 2, ii // 2]
    parent_v = coarse_v[1:-1, 1:-1][jj // 2, ii // 2]
    v = start(kinds)
    free = (kinds == FREE) & (parent_kind != BLOCKED)
    v[1:-1, 1:-1][free] = parent_v[free]
    return v


def solve(kinds, tolerance, max_sweeps):
    levels = [kinds]
    while min(levels[-1].shape) >= 2 * COARSEST_SIDE:
        levels.append(coarser(levels[-1]))
    v = start(levels[-1])
    total = 0
    for k in range(len(levels) - 1, -1, -1):
        if k + 1 < len(levels):
            v = prolong(levels[k + 1], v, levels[k])
        sweeps, change, converged = relax(levels[k], v, tolerance, max_sweeps)
        total += sweeps
    return v, sweeps, total, len(levels), converged


def main():
    path, width, height, tolerance, max_sweeps = sys.argv[1:6]
    width, height = int(width), int(height)
    kinds = np.fromfile(path, np.uint8).reshape(height, width)
    began = time.perf_counter()
    _, sweeps, total, levels, converged = solve(kinds, float(tolerance), int(max_sweeps))
    seconds = time.perf_counter() - began
    print(json.dumps({
        "seconds": seconds,
        "sweeps": sweeps,
        "total_sweeps": total,
        "levels": levels,
        "converged": converged,
    }))


if __name__ == "__main__":
    main()
