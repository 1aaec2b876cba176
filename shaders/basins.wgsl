// The basin map (src/gpu/basins.rs): a robot started at every cell centre, stepped exactly as
// src/planner.rs plan_from() steps it, until it reaches the goal, is trapped, collides or runs
// out of iterations. The model is model.wgsl, prepended by Rust.
//
// One dispatch runs one round of one band of `rows` full rows from `row0`: each robot of the band
// takes at most `round_steps` steps, then saves what it needs to go on (its position, step count
// and outcome in `results`, its ring of recent positions and its latched signs in `saved`) for
// the next round. src/gpu/basins.rs sizes rounds so that no invocation runs more loop iterations
// than a software driver allows (kernel.rs MAX_LOOP_ITERATIONS), and runs as many rounds as
// max_iterations needs; cutting a run into rounds changes none of its numbers. Results are
// indexed over the whole grid, row-major, row = y index; `saved` over the band.

struct Run {
    // Lower-left corner of the grid and the size of one cell, relative to the local origin.
    grid_min: vec2<f32>,
    cell: vec2<f32>,
    width: u32,
    rows: u32,
    row0: u32,
    max_iterations: u32,
    stall_window: u32,
    step: f32,
    goal_tolerance: f32,
    // Most steps a robot takes in this round.
    round_steps: u32,
    // 1 in a band's first round: every robot starts at its cell centre.
    first_round: u32,
    // u32s each robot saves between rounds: 2 per ring position (stall_window + 1 of them),
    // then, when latching, its latch count and latch_capacity entries.
    saved_stride: u32,
    // Most bodies a robot may latch, at most LATCH_CAPACITY (fewer only in tests of the overflow).
    latch_capacity: u32,
    _pad: u32,
}

struct CellResult {
    // Where the robot stopped, relative to the local origin.
    end: vec2<f32>,
    // Index into Outcome::ALL: reached, trapped, collided, iteration_limit; or LATCH_OVERFLOW.
    outcome: u32,
    iterations: u32,
}

@group(0) @binding(4) var<uniform> run: Run;
@group(0) @binding(5) var<storage, read_write> results: array<CellResult>;
@group(0) @binding(6) var<storage, read_write> saved: array<u32>;

// Outcome codes, named as Outcome::name in capitals: src/gpu/mirror.rs declares the same and
// its test checks them.
const REACHED: u32 = 0u;
const TRAPPED: u32 = 1u;
const COLLIDED: u32 = 2u;
const ITERATION_LIMIT: u32 = 3u;
const UNDECIDED: u32 = 4u;
// Stopped with its latch list full: the host plans this robot again on the CPU.
const LATCH_OVERFLOW: u32 = 5u;

// planner.rs: |F_t| this small relative to |F_a| counts as a vanished force; a stall is a net
// displacement over the window below this many steps.
const VANISHED_FORCE: f32 = 1e-9;
const STALL_DISPLACEMENT_IN_STEPS: f32 = 2.0;

// The last stall_window + 1 positions, in a ring: src/gpu/basins.rs refuses larger windows.
const RING: u32 = 64u;
// `auto`'s latched vortex signs, per robot: a sorted list of the bodies (obstacles, then map
// components) whose sign is fixed, each entry body index · 2 + 1 for ccw, unused slots
// EMPTY_LATCH. A robot meets few bodies on its way, so a short list holds any scene's signs; a
// robot that would latch more than run.latch_capacity (at most LATCH_CAPACITY) stops with
// LATCH_OVERFLOW, and src/gpu/basins.rs runs it again on the CPU.
const LATCH_CAPACITY: u32 = 64u;
// Above every entry: a body index never reaches 2^31 - 1.
const EMPTY_LATCH: u32 = 0xffffffffu;

// `auto` latches each obstacle's turn the first time the robot comes within its ρ0; a fixed
// direction (or no vortex at all) has nothing to latch.
fn latching() -> bool {
    return MODE != MODE_CONVENTIONAL && DIRECTION == DIRECTION_AUTO;
}

struct Latches {
    entries: array<u32, LATCH_CAPACITY>,
    count: u32,
    // A body had to latch with the list full.
    overflowed: bool,
}

fn empty_latches() -> Latches {
    var latches: Latches;
    for (var k = 0u; k < LATCH_CAPACITY; k++) {
        latches.entries[k] = EMPTY_LATCH;
    }
    return latches;
}

// One step of latch_slot's search: past the `half` slots from `lo` on if the last of them holds
// a smaller body.
fn narrow(latches: ptr<function, Latches>, lo: u32, half: u32, index: u32) -> u32 {
    return select(lo, lo + half, ((*latches).entries[lo + half - 1u] >> 1u) < index);
}

// The number of listed bodies below `index` (at most LATCH_CAPACITY − 1, which the caller's
// equality test makes harmless): a binary search written out, not looped, because every loop
// iteration counts against llvmpipe's cap (src/gpu/kernel.rs MAX_LOOP_ITERATIONS) and a robot
// looks up every body within ρ0 at every step. Written for LATCH_CAPACITY = 64.
fn latch_slot(latches: ptr<function, Latches>, index: u32) -> u32 {
    var lo = narrow(latches, 0u, 32u, index);
    lo = narrow(latches, lo, 16u, index);
    lo = narrow(latches, lo, 8u, index);
    lo = narrow(latches, lo, 4u, index);
    lo = narrow(latches, lo, 2u, index);
    return narrow(latches, lo, 1u, index);
}

// Lists body `index` at `slot`, keeping the list sorted; with the list full, marks the overflow.
fn latch(latches: ptr<function, Latches>, slot: u32, index: u32, ccw: bool) {
    if (*latches).count >= run.latch_capacity {
        (*latches).overflowed = true;
        return;
    }
    for (var k = (*latches).count; k > slot; k--) {
        (*latches).entries[k] = (*latches).entries[k - 1u];
    }
    (*latches).entries[slot] = index * 2u + select(0u, 1u, ccw);
    (*latches).count += 1u;
}

// Body b's sign at q: its latched one, else the direction's, which latches if b is within ρ0
// (the planner's latch_signs()).
fn latched_sign(latches: ptr<function, Latches>, b: Body, q: vec2<f32>) -> f32 {
    let slot = latch_slot(latches, b.index);
    let entry = (*latches).entries[slot];
    if slot < (*latches).count && (entry >> 1u) == b.index {
        return select(CW, CCW, (entry & 1u) != 0u);
    }
    let sign = direction_sign(b.centre, q);
    if b.dn.distance <= b.rho0 {
        latch(latches, slot, b.index, sign == CCW);
    }
    return sign;
}

// Scene::body_margin(): a point's body is the disc of radius ρ_min.
fn body_margin(o: Obstacle) -> f32 {
    if o.shape == SHAPE_POINT {
        return model.rho_min;
    }
    return 0.0;
}

// Scene::obstacle_containing(), as a yes or no: a blocked map cell, or a geometric body.
fn inside_a_body(q: vec2<f32>) -> bool {
    if MAP && body_at(q) != NO_BODY {
        return true;
    }
    let v = visit(q);
    for (var k = v.first; k < v.end; k++) {
        let o = obstacles[visited_obstacle(v, k)];
        // Map cells come after every geometric obstacle, in a bin as in the records, and
        // body_at() has answered for them.
        if MAP && o.shape == SHAPE_CELL {
            break;
        }
        if distance_and_normal(o, q).distance < body_margin(o) {
            return true;
        }
    }
    return false;
}

// The planner's latch_signs() for one body, then its share of sample() with the latched sign.
// Only a body within ρ0 latches or contributes, so no other is looked up.
fn add_latching(s: ptr<function, Sample>, latches: ptr<function, Latches>, b: Body, q: vec2<f32>) {
    let r = repulsion(b.dn, b.rho0);
    let within = b.dn.distance <= b.rho0;
    if !contributes(r) && !(latching() && within) {
        return;
    }
    var sign = direction_sign(b.centre, q);
    if latching() {
        sign = latched_sign(latches, b, q);
    }
    if contributes(r) {
        add_share(s, r, sign);
    }
}

// The planner's latch_signs() then sample() at q, in one pass over q's records (the walk of
// field.wgsl's sample_at): a body not listed in q's bin is farther than its ρ0, so it neither
// latches nor contributes.
fn sample_latching(q: vec2<f32>, latches: ptr<function, Latches>) -> Sample {
    var s = start_sample(q);
    let own = body_at(q);
    var walk = no_nearest();
    let v = visit(q);
    for (var k = v.first; k < v.end; k++) {
        let i = visited_obstacle(v, k);
        let o = obstacles[i];
        if MAP && o.shape == SHAPE_CELL {
            if o.body != own {
                let done = walk_cell(&walk, o, q);
                if done.body != NO_BODY {
                    add_latching(&s, latches, component_body(done), q);
                }
            }
        } else {
            add_latching(&s, latches, obstacle_body(i, o, q), q);
        }
    }
    if MAP {
        if walk.body != NO_BODY {
            add_latching(&s, latches, component_body(walk), q);
        }
        if own != NO_BODY {
            add_latching(&s, latches, holding_body(own), q);
        }
    }
    return s;
}

// The ring of recent positions of one robot.
alias Ring = array<vec2<f32>, RING>;

// Keeps a robot's ring and latched signs in `saved` from u32 `at` on, for its next round.
fn save(at: u32, ring: ptr<function, Ring>, latches: ptr<function, Latches>) {
    for (var k = 0u; k <= run.stall_window; k++) {
        saved[at + 2u * k] = bitcast<u32>((*ring)[k].x);
        saved[at + 2u * k + 1u] = bitcast<u32>((*ring)[k].y);
    }
    if latching() {
        let list = at + 2u * (run.stall_window + 1u);
        saved[list] = (*latches).count;
        for (var k = 0u; k < (*latches).count; k++) {
            saved[list + 1u + k] = (*latches).entries[k];
        }
    }
}

fn restore(at: u32, ring: ptr<function, Ring>, latches: ptr<function, Latches>) {
    for (var k = 0u; k <= run.stall_window; k++) {
        let x = bitcast<f32>(saved[at + 2u * k]);
        let y = bitcast<f32>(saved[at + 2u * k + 1u]);
        (*ring)[k] = vec2<f32>(x, y);
    }
    if latching() {
        let list = at + 2u * (run.stall_window + 1u);
        (*latches).count = saved[list];
        for (var k = 0u; k < (*latches).count; k++) {
            (*latches).entries[k] = saved[list + 1u + k];
        }
    }
}

@compute @workgroup_size(8, 8)
fn basins(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= run.width || id.y >= run.rows {
        return;
    }
    let row = id.y + run.row0;
    let index = row * run.width + id.x;
    let at = (id.y * run.width + id.x) * run.saved_stride;
    let window = run.stall_window;
    var latches = empty_latches();
    var ring: Ring;
    var q: vec2<f32>;
    var steps = 0u;
    if run.first_round != 0u {
        q = run.grid_min + (vec2<f32>(f32(id.x), f32(row)) + 0.5) * run.cell;
        // A start inside a body is a collision before the first step.
        if inside_a_body(q) {
            results[index] = CellResult(q, COLLIDED, 0u);
            return;
        }
        ring[0] = q;
    } else {
        let before = results[index];
        if before.outcome != UNDECIDED {
            return;
        }
        q = before.end;
        steps = before.iterations;
        restore(at, &ring, &latches);
    }
    // plan_from()'s loop, for this round's steps.
    let last = steps + min(run.round_steps, run.max_iterations - steps);
    var outcome = UNDECIDED;
    while steps < last {
        if distance(q, model.goal) <= run.goal_tolerance {
            outcome = REACHED;
            break;
        }
        let s = sample_latching(q, &latches);
        if latches.overflowed {
            outcome = LATCH_OVERFLOW;
            break;
        }
        let f_t = total_force(s);
        if length(f_t) <= VANISHED_FORCE * length(s.f_a) {
            outcome = TRAPPED;
            break;
        }
        // glam's normalize(): times the reciprocal of the length.
        q += run.step * (f_t * (1.0 / length(f_t)));
        steps += 1u;
        ring[steps % (window + 1u)] = q;
        if inside_a_body(q) {
            outcome = COLLIDED;
            break;
        }
        // Tracer::stalled(): the path holds steps + 1 positions; compare with the one `window`
        // steps back.
        if steps >= window {
            let back = ring[(steps - window) % (window + 1u)];
            if distance(q, back) < STALL_DISPLACEMENT_IN_STEPS * run.step {
                outcome = TRAPPED;
                break;
            }
        }
    }
    if outcome == UNDECIDED && steps == run.max_iterations {
        outcome = select(ITERATION_LIMIT, REACHED, distance(q, model.goal) <= run.goal_tolerance);
    }
    results[index] = CellResult(q, outcome, steps);
    if outcome == UNDECIDED {
        save(at, &ring, &latches);
    }
}
