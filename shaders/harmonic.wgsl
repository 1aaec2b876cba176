// The harmonic potential's solve on the GPU: one half-sweep of red-black successive
// over-relaxation on v = ln(1 − φ), the f32 twin of vortex_apf_model::harmonic::solve (same
// update, same per-cell ω, same colours, same stopping rule). It reads nothing of model.wgsl: the solve knows cells, not obstacles.
//
// A dispatch updates the free cells of one colour, (i + j) mod 2 = parity in the padded grid (the
// blocked ring included); no cell of a colour reads another of its colour, so updating them all
// at once in place is exactly the sequential sweep. Each workgroup reduces its largest change and
// folds it into `changes[sweep]` with an atomic max on the f32's bits (non-negative floats order
// like their bit patterns). A half-sweep whose previous sweep already changed nothing by
// `tolerance` or more does no work: the host dispatches sweeps in batches and reads the changes
// back once per batch, and the result is still that of stopping at the first quiet sweep.
//
// Update (Wray, Ruiken, Grupen & Zilberstein, IROS 2016): v ← m + ln Σₙ exp(vₙ − m) − ln 4, m the
// largest neighbour, so the sum is at least 1 and nothing overflows or is ever NaN; then
// over-relaxed as solve::over_relax does, by local_omega's ω (at most params.omega).
//
// Each cell's v is a pair of f32s, v = hi + lo, and a cell is updated relative to its own hi:
// the neighbours' (hi − own hi) + lo is exact where neighbours are within a factor of two, so the
// update works in numbers of a few units however deep v is. Far from the goal v reaches hundreds
// below zero, where one f32 rounds by a few 10⁻⁵ and over-relaxation amplifies that past the
// tolerance: a single-f32 v never stopped at 512² (measured on lavapipe and in an f32 emulation
// of this kernel; the pair stops after the f64 reference's sweeps).

// Cell codes: vortex_apf_model::harmonic::Cell (tied by the naga test in mirror.rs).
const CELL_FREE: u32 = 0u;
const CELL_OBSTACLE: u32 = 1u;
const CELL_GOAL: u32 = 2u;
// v of a blocked cell: vortex_apf_model::harmonic::OBSTACLE_LOG; below UNREACHED_LOG a cell has
// not been reached from the goal (harmonic::UNREACHED_LOG).
const OBSTACLE_LOG: f32 = -1.0e30;
const UNREACHED_LOG: f32 = -5.0e29;
// solve::MIN_SHRINK and solve::MAX_RELAXED_RISE.
const MIN_SHRINK: f32 = 0.015625;
const MAX_RELAXED_RISE: f32 = 0.02;
const LN_4: f32 = 1.3862944;
// How far from its hi a cell's lo may grow before it is folded in.
const LO_SPAN: f32 = 1.0;
// Threads of a workgroup along x and y (mirrored as HARMONIC_WORKGROUP).
const HARMONIC_WORKGROUP: u32 = 16u;

struct SweepParams {
    // Padded width and height (the grid and its blocked ring).
    width: u32,
    height: u32,
    parity: u32,
    // Index of this sweep within the batch.
    sweep: u32,
    tolerance: f32,
    // The level's largest over-relaxation factor (solve::omega).
    omega: f32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> params: SweepParams;
@group(0) @binding(1) var<storage, read> kinds: array<u32>;
// (hi, lo) per cell: v = hi + lo.
@group(0) @binding(2) var<storage, read_write> v: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> changes: array<atomic<u32>>;

var<workgroup> largest: array<f32, 256>;

fn log_mean(a: f32, b: f32, c: f32, d: f32) -> f32 {
    let m = max(max(a, b), max(c, d));
    let sum = exp(a - m) + exp(b - m) + exp(c - m) + exp(d - m);
    return m + log(sum) - LN_4;
}

// solve::local_omega: the optimum ω for the local Jacobi spectral radius of the linearised update,
// capped by the level's params.omega.
fn local_omega(c: f32, l: f32, r: f32, d: f32, u: f32) -> f32 {
    let s = 2.0 / params.omega - 1.0;
    let rho_max = sqrt(max(1.0 - s * s, 0.0));
    let rho = min(0.5 * (exp((l + r) * 0.5 - c) + exp((d + u) * 0.5 - c)), rho_max);
    return 2.0 / (1.0 + sqrt(1.0 - rho * rho));
}

// solve::over_relax on values relative to the cell's hi, for a cell and a mean the goal has
// reached (the caller checks that, and holds v ≤ 0).
fn over_relax(old: f32, mean: f32, omega: f32) -> f32 {
    if (omega <= 1.0) {
        return mean;
    }
    let d = mean - old;
    if (d >= 0.0) {
        if (d > MAX_RELAXED_RISE) {
            return mean;
        }
        // solve::rising_omega: less over-relaxation the larger the rise.
        let most = exp(MAX_RELAXED_RISE) - 1.0;
        let rising = 1.0 + (omega - 1.0) * (1.0 - (exp(d) - 1.0) / most);
        return mean + log(rising + (1.0 - rising) * exp(-d));
    }
    let shrink = 1.0 + omega * (exp(d) - 1.0);
    if (shrink < MIN_SHRINK) {
        return mean;
    }
    return old + log(shrink);
}

// Neighbour n's v less `base`, without rounding either to f32 first.
fn relative(n: u32, base: f32) -> f32 {
    let pair = v[n];
    return (pair.x - base) + pair.y;
}

// base + x as a new (hi, lo): kept as it is while x is small, else summed exactly (Knuth's
// two-sum), so no bits of v are lost when lo is folded into hi.
fn rebased(base: f32, x: f32) -> vec2<f32> {
    if (abs(x) <= LO_SPAN) {
        return vec2<f32>(base, x);
    }
    let hi = base + x;
    let x_part = hi - base;
    let lo = (base - (hi - x_part)) + (x - x_part);
    return vec2<f32>(hi, lo);
}

// The change of the cell this invocation owns, after updating it (0 where nothing is updated).
fn update(gid: vec3<u32>) -> f32 {
    let j = gid.y;
    let i = 2u * gid.x + ((j + params.parity) & 1u);
    if (i == 0u || j == 0u || i + 1u >= params.width || j + 1u >= params.height) {
        return 0.0;
    }
    let k = j * params.width + i;
    if (kinds[k] != CELL_FREE) {
        return 0.0;
    }
    let own = v[k];
    // An unreached cell (about OBSTACLE_LOG) is no base: its neighbours' values would cancel.
    let reached = own.x + own.y > UNREACHED_LOG;
    var base = 0.0;
    if (reached) {
        base = own.x;
    }
    let w = params.width;
    let l = relative(k - 1u, base);
    let r = relative(k + 1u, base);
    let d = relative(k - w, base);
    let u = relative(k + w, base);
    let old = (own.x - base) + own.y;
    let mean = log_mean(l, r, d, u);
    var updated = mean;
    if (reached && base + mean > UNREACHED_LOG) {
        updated = min(over_relax(old, mean, local_omega(old, l, r, d, u)), -base);
    }
    let change = abs(updated - old);
    v[k] = rebased(base, updated);
    return change;
}

@compute @workgroup_size(16, 16)
fn half_sweep(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    // Uniform across the dispatch: every invocation reads the same finished slot.
    var quiet = false;
    if (params.sweep > 0u) {
        quiet = bitcast<f32>(atomicLoad(&changes[params.sweep - 1u])) < params.tolerance;
    }
    var change = 0.0;
    if (!quiet) {
        change = update(gid);
    }
    largest[lid] = change;
    workgroupBarrier();
    for (var stride = 128u; stride > 0u; stride = stride / 2u) {
        if (lid < stride) {
            largest[lid] = max(largest[lid], largest[lid + stride]);
        }
        workgroupBarrier();
    }
    if (lid == 0u && !quiet) {
        atomicMax(&changes[params.sweep], bitcast<u32>(largest[0]));
    }
}
