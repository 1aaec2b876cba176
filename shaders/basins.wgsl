// The basin map (crates/vortex-apf-gpu/src/basins.rs): a robot started at every cell centre,
// stepped exactly as the planner's plan_from() steps it, until it reaches the goal, is trapped,
// collides or runs out of iterations (or, in a solved field, starts where the solve never
// reached). The model is model.wgsl, prepended by Rust; a solved (harmonic) field is descended
// on its grid, bound at 7 (solved_sample()), with the model's bodies for the collisions. A scene
// in time is stepped in lockstep with its bodies (crates/vortex-apf-gpu/src/basins_lockstep.rs):
// each dispatch is one step of every robot at the instant the model was uploaded for, binding 7
// holds how the bodies move over that step, and the step is swept against them as
// planner/moving.rs sweeps it.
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
    // then, when latching, its latch bits (2 · latch_words) or its latch table (latch_slots).
    saved_stride: u32,
    // Slots of a robot's latch table: at most LATCH_SLOTS, fewer in small scenes and in tests of
    // the overflow.
    latch_slots: u32,
    // Non-zero: latch in two bitsets of this many words instead (at most LATCH_WORDS, for scenes
    // of at most LATCH_WORDS · 32 bodies), kept in the invocation: faster than the table.
    latch_words: u32,
    // A solved field's grid (harmonic only): the lower-left corner of its cell (0, 0) relative
    // to the local origin, its cell side, and its cells across and up without the blocked ring.
    solved_origin: vec2<f32>,
    solved_cell: f32,
    solved_width: u32,
    solved_height: u32,
    // Parts each step is taken in: planner::sub_steps(), 1 in a closed-form field.
    sub_steps: u32,
    // In a scene in time (MOVING) this dispatch is the one step from the instant the model holds,
    // and `aux` says how the geometric obstacles, records 0 .. moving_bodies, move over it.
    moving_bodies: u32,
    // gains.k_v, and the step's duration (planner.step / planner.speed).
    k_v: f32,
    dt: f32,
    _pad0: u32,
    // The goal at the end of this step, relative to the local origin, and its velocity at the
    // step's start; gains.k_av.
    goal_after: vec2<f32>,
    goal_velocity: vec2<f32>,
    k_av: f32,
    // 1 for a unicycle (planner/drive.rs), stepped in lockstep (MOVING) with these limits, each
    // negative where there is none, from this heading (or toward the goal); 0 for a point robot.
    unicycle: u32,
    v_max: f32,
    w_max: f32,
    a_max: f32,
    alpha_max: f32,
    heading: f32,
    heading_to_goal: u32,
    // The step the stall rule measures a window's displacement in (planner::stall_rule()): a
    // unicycle's ring holds the positions it drove to, stall_window + 1 of them.
    stall_step: f32,
    _pad1: u32,
}

struct CellResult {
    // Where the robot stopped, relative to the local origin.
    end: vec2<f32>,
    // Index into Outcome::ALL: reached, trapped, collided, iteration_limit, unreachable (a solved
    // field only); or LATCH_OVERFLOW.
    outcome: u32,
    iterations: u32,
}

@group(0) @binding(4) var<uniform> run: Run;
@group(0) @binding(5) var<storage, read_write> results: array<CellResult>;
@group(0) @binding(6) var<storage, read_write> saved: array<u32>;
// What the step needs besides the model. In a solved field, its grid per padded cell (the blocked
// ring included, row-major from the bottom): the value the robot descends in x, 1 in y where the
// solve reached the cell (HarmonicField's padded_descent() and padded_reached()). In a scene in
// time, how the bodies move over this step (body_velocity(), swept_collision()). Otherwise one
// unused element.
@group(0) @binding(7) var<storage, read> aux: array<vec2<f32>>;

// Outcome codes, named as Outcome::name in capitals: src/gpu/mirror.rs declares the same and
// its test checks them.
const REACHED: u32 = 0u;
const TRAPPED: u32 = 1u;
const COLLIDED: u32 = 2u;
const ITERATION_LIMIT: u32 = 3u;
// Only a solved (harmonic) field knows it, from the solve, before any step.
const UNREACHABLE: u32 = 4u;
const UNDECIDED: u32 = 5u;
// Stopped with no free slot for a latch: the host plans this robot again on the CPU.
const LATCH_OVERFLOW: u32 = 6u;

// planner.rs: |F_t| this small relative to |F_a| counts as a vanished force; a stall is a net
// displacement over the window below this many steps.
const VANISHED_FORCE: f32 = 1e-9;
const STALL_DISPLACEMENT_IN_STEPS: f32 = 2.0;

// The last stall_window + 1 positions, in a ring: src/gpu/basins.rs refuses larger windows.
const RING: u32 = 64u;
// `auto`'s latched vortex signs, per robot: a hash table in `saved`, after the robot's ring, of
// run.latch_slots slots (a power of two, at most LATCH_SLOTS), zeroed by the host before a band's
// first round. A slot holds 0, or (body index + 1) · 2 + 1 for ccw, + 0 for cw; bodies are
// obstacles, then map components (a storage binding holds far fewer than 2^31). A body sits
// within LATCH_PROBES slots of its hash, before any empty one (nothing is ever removed), so a
// lookup stops at its entry, an empty slot or the last probe. A robot whose body finds no free
// slot there stops with LATCH_OVERFLOW, and src/gpu/basins.rs plans it again on the CPU: exact
// for any number of bodies, and a robot meets few enough on its way that few overflow. A scene
// of at most LATCH_WORDS · 32 bodies latches in two bitsets in the invocation instead
// (run.latch_words), saved after the ring between rounds.
const LATCH_SLOTS: u32 = 2048u;
const LATCH_PROBES: u32 = 8u;
const NO_SLOT: u32 = 0xffffffffu;
// The bitsets of a small scene: one bit per body.
const LATCH_WORDS: u32 = 32u;

// `auto` latches each obstacle's turn the first time the robot comes within its ρ0; a fixed
// direction (or no vortex at all) has nothing to latch.
fn latching() -> bool {
    return has_vortex() && DIRECTION == DIRECTION_AUTO;
}

struct Latches {
    // Where the robot's table, or its saved bitsets, start in `saved`.
    table: u32,
    // With run.latch_words > 0, bit i: body i's sign is fixed, and in `ccw`, it is ccw.
    latched: array<u32, LATCH_WORDS>,
    ccw: array<u32, LATCH_WORDS>,
    // A body within ρ0 found no free slot.
    overflowed: bool,
}

// Probe `i` of `key`'s search from slot `first`, unless an earlier probe has found its slot.
fn probe(table: u32, first: u32, i: u32, key: u32, found: u32) -> u32 {
    if found != NO_SLOT {
        return found;
    }
    let slot = (first + i) & (run.latch_slots - 1u);
    let entry = saved[table + slot];
    if entry == 0u || (entry >> 1u) == key {
        return slot;
    }
    return NO_SLOT;
}

// The slot holding `key`, or the empty one it would take; NO_SLOT if neither is within
// LATCH_PROBES of its hash. Written out, not looped: every loop iteration counts against
// llvmpipe's cap (src/gpu/kernel.rs MAX_LOOP_ITERATIONS), and a robot looks up every body within
// ρ0 at every step. Eight probes, as LATCH_PROBES says.
fn latch_slot(table: u32, key: u32) -> u32 {
    // Fibonacci hashing: neighbouring indices spread over the table.
    let first = ((key * 2654435769u) >> 16u) & (run.latch_slots - 1u);
    var slot = probe(table, first, 0u, key, NO_SLOT);
    slot = probe(table, first, 1u, key, slot);
    slot = probe(table, first, 2u, key, slot);
    slot = probe(table, first, 3u, key, slot);
    slot = probe(table, first, 4u, key, slot);
    slot = probe(table, first, 5u, key, slot);
    slot = probe(table, first, 6u, key, slot);
    return probe(table, first, 7u, key, slot);
}

// The turn body b latches when the robot at q comes within its ρ0: in a scene in time, a
// geometric body's is the one that passes behind it (behind_sign()); otherwise, and for map
// components, which never move, the direction's. Elsewhere it is what the direction says, and
// beyond ρ0 it adds nothing.
fn turn_at(b: Body, q: vec2<f32>) -> f32 {
    if MOVING && b.index < run.moving_bodies && b.dn.distance <= b.rho0 {
        return behind_sign(b, q);
    }
    return direction_sign(b.centre, q);
}

// latched_sign() in the bitsets.
fn latched_bit(latches: ptr<function, Latches>, b: Body, q: vec2<f32>) -> f32 {
    let word = b.index / 32u;
    let bit = 1u << (b.index % 32u);
    if ((*latches).latched[word] & bit) != 0u {
        return select(CW, CCW, ((*latches).ccw[word] & bit) != 0u);
    }
    let sign = turn_at(b, q);
    if b.dn.distance <= b.rho0 {
        (*latches).latched[word] |= bit;
        if sign == CCW {
            (*latches).ccw[word] |= bit;
        }
    }
    return sign;
}

// Body b's sign at q: its latched one, else the direction's, which latches if b is within ρ0
// (the planner's latch_signs()).
fn latched_sign(latches: ptr<function, Latches>, b: Body, q: vec2<f32>) -> f32 {
    if run.latch_words != 0u {
        return latched_bit(latches, b, q);
    }
    let key = b.index + 1u;
    let slot = latch_slot((*latches).table, key);
    let at = (*latches).table + slot;
    if slot != NO_SLOT && saved[at] != 0u {
        return select(CW, CCW, (saved[at] & 1u) != 0u);
    }
    let sign = turn_at(b, q);
    if b.dn.distance <= b.rho0 {
        if slot == NO_SLOT {
            (*latches).overflowed = true;
        } else {
            saved[at] = key * 2u + select(0u, 1u, sign == CCW);
        }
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
    let r = repulsion(b.dn, b.rho0, q);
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
    if MODE == MODE_NAVIGATION {
        return navigation_sample(q);
    }
    if MODE == MODE_HARMONIC {
        return solved_sample(q);
    }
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

// ---- harmonic/sample.rs: a solved field, by bilinear interpolation between cell centres ----

// vortex_apf_model::harmonic::LN_4.
const LN_4: f32 = 1.3862944;

struct SolvedCorners {
    // Padded index of the lower-left interpolation corner, and of the one above it.
    k: u32,
    above: u32,
    // The position between them.
    t: vec2<f32>,
}

// HarmonicField::corners(): clamped onto the padded grid.
fn solved_corners(q: vec2<f32>) -> SolvedCorners {
    let w = run.solved_width + 2u;
    let top = vec2<f32>(f32(run.solved_width), f32(run.solved_height));
    let f = clamp((q - run.solved_origin) / run.solved_cell + 0.5, vec2<f32>(0.0), top);
    let base = max(min(floor(f), top - 1.0), vec2<f32>(0.0));
    let k = u32(base.y) * w + u32(base.x);
    return SolvedCorners(k, k + w, f - base);
}

// HarmonicField::sample(): U = −v and F = −∇U, reported as the attraction; within one cell of
// the goal F points at the goal itself.
fn solved_sample(q: vec2<f32>) -> Sample {
    let c = solved_corners(q);
    let t = c.t;
    let d00 = aux[c.k].x;
    let d10 = aux[c.k + 1u].x;
    let d01 = aux[c.above].x;
    let d11 = aux[c.above + 1u].x;
    let v = (1.0 - t.y) * ((1.0 - t.x) * d00 + t.x * d10) + t.y * ((1.0 - t.x) * d01 + t.x * d11);
    let dx = (1.0 - t.y) * (d10 - d00) + t.y * (d11 - d01);
    let dy = (1.0 - t.x) * (d01 - d00) + t.x * (d11 - d10);
    let h = run.solved_cell;
    let to_goal = model.goal - q;
    var f = vec2<f32>(dx, dy) / h;
    if length(to_goal) < h {
        f = to_goal * (LN_4 / (h * h));
    }
    return Sample(-v, 0.0, f, vec2<f32>(0.0), vec2<f32>(0.0));
}

// HarmonicField::reaches(): one of the four corners is a cell the solve reached.
fn solved_reaches(q: vec2<f32>) -> bool {
    let c = solved_corners(q);
    let reached = aux[c.k].y + aux[c.k + 1u].y + aux[c.above].y + aux[c.above + 1u].y;
    return reached > 0.0;
}

// The planner's step_from(): one step of run.step along f_t, in run.sub_steps parts, each along
// the force where it starts; it ends early at a part inside a body, or where the force vanishes.
struct Moved {
    q: vec2<f32>,
    collided: bool,
}

fn step_from(start: vec2<f32>, f_t: vec2<f32>, latches: ptr<function, Latches>) -> Moved {
    let part = run.step / f32(run.sub_steps);
    // glam's normalize(): times the reciprocal of the length.
    var heading = f_t * (1.0 / length(f_t));
    var q = start + part * heading;
    for (var k = 1u; k < run.sub_steps; k++) {
        if inside_a_body(q) {
            return Moved(q, true);
        }
        let s = sample_latching(q, latches);
        let f = total_force(s);
        if length(f) <= VANISHED_FORCE * length(s.f_a) {
            break;
        }
        heading = along_crease(heading, f * (1.0 / length(f)));
        q += part * heading;
    }
    return Moved(q, inside_a_body(q));
}

// planner::along_crease(): the unit force, or, where it turned back from the last part's heading
// by more than a right angle (a crease crossed), the two's bisector.
const OPPOSITE: f32 = 1e-12;

fn along_crease(last: vec2<f32>, force: vec2<f32>) -> vec2<f32> {
    let bisector = last + force;
    if dot(last, force) >= 0.0 || dot(bisector, bisector) < OPPOSITE {
        return force;
    }
    return bisector * (1.0 / length(bisector));
}

// The ring of recent positions of one robot.
alias Ring = array<vec2<f32>, RING>;

// ---- planner/moving.rs: a step in a scene in time ----
//
// `aux` in a moving step: per geometric body i, at 2i its velocity at the step's start and at
// 2i + 1 where its pieces start in `aux` and how many there are (as f32 integers); each piece
// boundary then takes two entries, (the fraction of the step it falls at, 0) and the body's
// displacement there since the step's start. Between two boundaries the body moves linearly.

fn body_velocity(i: u32) -> vec2<f32> {
    return aux[2u * i];
}

// planner::moving::HEAD_ON.
const HEAD_ON: f32 = 1e-9;

// planner::moving::behind_sign(): the turn whose tangent at q runs against the body's own
// velocity; the still side rule for a still body or one moving along the line to the robot.
fn behind_sign(b: Body, q: vec2<f32>) -> f32 {
    let v = body_velocity(b.index);
    let r = q - b.centre;
    let tangent = vec2<f32>(-r.y, r.x);
    let along = dot(tangent, v);
    if abs(along) <= HEAD_ON * length(tangent) * length(v) {
        return side_sign(b.centre, q);
    }
    return select(CCW, CW, along > 0.0);
}

// planner::moving velocity_term(): the velocity-aware push of every geometric body within its ρ0
// of q (listed in q's bin), the robot having moved at `robot` over its last step.
fn velocity_force(q: vec2<f32>, robot: vec2<f32>) -> vec2<f32> {
    var f = vec2<f32>(0.0);
    let v = visit(q);
    for (var k = v.first; k < v.end; k++) {
        let i = visited_obstacle(v, k);
        let o = obstacles[i];
        // A bin lists its records in order: map cells after every geometric body.
        if o.shape == SHAPE_CELL {
            break;
        }
        let dn = distance_and_normal(o, q);
        let d = max(dn.distance, model.rho_min);
        let closing = -dot(robot - body_velocity(i), dn.normal);
        if d < o.rho0 && closing > 0.0 {
            f += run.k_v * closing * (1.0 / d - 1.0 / o.rho0) * dn.normal;
        }
    }
    return f;
}

// The velocity terms at q, the robot's `steps`-th position (planner::moving velocity_term()):
// the bodies' velocity-aware push and the goal's velocity attraction, the robot's velocity that
// of its last step, from `before`; none before its first step, or with both gains 0.
fn moving_force(q: vec2<f32>, steps: u32, before: vec2<f32>) -> vec2<f32> {
    if (run.k_v == 0.0 && run.k_av == 0.0) || steps == 0u {
        return vec2<f32>(0.0);
    }
    let robot = (q - before) / run.dt;
    return velocity_force(q, robot) + run.k_av * (run.goal_velocity - robot);
}

// Golden-section iterations of least_distance(): f32 has converged after about 32.
const GOLDEN_ITERATIONS: u32 = 32u;
const GOLDEN_RATIO: f32 = 0.618034;

// planner::moving least_distance(): the least distance from body o to a point moving linearly
// from a to b in the body's frame (convex along the line, so a golden-section search finds it).
fn least_distance(o: Obstacle, a: vec2<f32>, b: vec2<f32>) -> f32 {
    var lo = 0.0;
    var hi = 1.0;
    for (var k = 0u; k < GOLDEN_ITERATIONS; k++) {
        let m1 = hi - GOLDEN_RATIO * (hi - lo);
        let m2 = lo + GOLDEN_RATIO * (hi - lo);
        let d1 = distance_and_normal(o, mix(a, b, m1)).distance;
        let d2 = distance_and_normal(o, mix(a, b, m2)).distance;
        if d1 <= d2 {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    let ends = min(distance_and_normal(o, a).distance, distance_and_normal(o, b).distance);
    return min(ends, distance_and_normal(o, mix(a, b, 0.5 * (lo + hi))).distance);
}

// planner::moving advance(): whether the step from `start` to `next` touches a geometric body
// as both move over the step's pieces, or ends on a blocked map cell (cells never move).
fn swept_collision(start: vec2<f32>, next: vec2<f32>) -> bool {
    for (var i = 0u; i < run.moving_bodies; i++) {
        let o = obstacles[i];
        let pieces = aux[2u * i + 1u];
        let first = u32(pieces.x);
        for (var p = 0u; p < u32(pieces.y); p++) {
            let at = first + 2u * p;
            let a = mix(start, next, aux[at].x) - aux[at + 1u];
            let b = mix(start, next, aux[at + 2u].x) - aux[at + 3u];
            if least_distance(o, a, b) < body_margin(o) {
                return true;
            }
        }
    }
    return MAP && body_at(next) != NO_BODY;
}

// The step in a scene in time: the whole step along f_t, swept against the moving bodies.
fn moving_step(start: vec2<f32>, f_t: vec2<f32>) -> Moved {
    let next = start + run.step * (f_t * (1.0 / length(f_t)));
    return Moved(next, swept_collision(start, next));
}

// ---- planner/drive.rs: a unicycle, stepped in lockstep (MOVING) like a robot in time ----

// What a unicycle keeps from period to period: its heading, the speed and turn rate it last
// held, where it was before its last period (its velocity for the velocity terms) and how many
// periods it drove rather than turned in place (its stall ring's count).
struct Drive {
    heading: f32,
    v: f32,
    w: f32,
    before: vec2<f32>,
    driven: u32,
}

// u32s a Drive takes in `saved`, after the ring (DRIVE_WORDS in src/gpu/basins.rs).
const DRIVE_WORDS: u32 = 6u;
const PI: f32 = 3.14159265;
const TAU: f32 = 6.28318531;

// drive::wrap(): an angle in (−π, π].
fn wrap(angle: f32) -> f32 {
    let a = angle - TAU * floor((angle + PI) / TAU);
    return select(a, PI, a <= -PI);
}

// A unicycle at q at its start: still, facing the goal unless the scene gives a heading.
fn start_drive(q: vec2<f32>) -> Drive {
    var heading = run.heading;
    if run.heading_to_goal != 0u {
        let to_goal = model.goal - q;
        heading = atan2(to_goal.y, to_goal.x);
    }
    return Drive(heading, 0.0, 0.0, q, 0u);
}

// drive::stopping_speed(): the fastest speed from which braking at a_max still stops within d.
fn stopping_speed(d: f32) -> f32 {
    let dt = run.dt;
    if run.a_max < 0.0 {
        return d / dt;
    }
    let a = run.a_max;
    return sqrt(a * a * dt * dt + 2.0 * a * d) - a * dt;
}

// drive::command(): the next period's (v, ω) toward the force, within the limits (a negative
// limit is none).
fn drive_command(d: Drive, force: vec2<f32>, to_goal: f32) -> vec2<f32> {
    let dt = run.dt;
    let error = wrap(atan2(force.y, force.x) - d.heading);
    var w = error / dt;
    if run.w_max >= 0.0 {
        w = clamp(w, -run.w_max, run.w_max);
    }
    if run.alpha_max >= 0.0 {
        w = clamp(w, d.w - run.alpha_max * dt, d.w + run.alpha_max * dt);
    }
    var v = min(run.v_max * max(0.0, cos(error)), stopping_speed(to_goal));
    if run.a_max >= 0.0 {
        v = clamp(v, d.v - run.a_max * dt, d.v + run.a_max * dt);
    }
    return vec2<f32>(clamp(v, 0.0, run.v_max), w);
}

// One period of a unicycle: drive::integrate()'s arc, written as its chord (length
// v·dt·sinc(turn/2), along the heading half-way round the turn), which f32 evaluates without
// the cancellation of the circle's form at small turns; swept against the bodies as a step is.
fn drive_step(q: vec2<f32>, f_t: vec2<f32>, d: ptr<function, Drive>) -> Moved {
    let c = drive_command(*d, f_t, distance(q, model.goal));
    let turn = c.y * run.dt;
    let half = 0.5 * turn;
    var sinc = 1.0 - half * half / 6.0;
    if abs(half) > 1e-2 {
        sinc = sin(half) / half;
    }
    let along = (*d).heading + half;
    let next = q + c.x * run.dt * sinc * vec2<f32>(cos(along), sin(along));
    *d = Drive(wrap((*d).heading + turn), c.x, c.y, q, (*d).driven);
    return Moved(next, swept_collision(q, next));
}

// The robot's position before its last step, `steps` steps in: a unicycle's own, a point
// robot's from its ring.
fn position_before(steps: u32, ring: ptr<function, Ring>, d: Drive) -> vec2<f32> {
    if run.unicycle != 0u {
        return d.before;
    }
    return (*ring)[(steps - 1u) % (run.stall_window + 1u)];
}

fn save_drive(at: u32, d: Drive) {
    saved[at] = bitcast<u32>(d.heading);
    saved[at + 1u] = bitcast<u32>(d.v);
    saved[at + 2u] = bitcast<u32>(d.w);
    saved[at + 3u] = bitcast<u32>(d.before.x);
    saved[at + 4u] = bitcast<u32>(d.before.y);
    saved[at + 5u] = d.driven;
}

fn restore_drive(at: u32) -> Drive {
    let before = vec2<f32>(bitcast<f32>(saved[at + 3u]), bitcast<f32>(saved[at + 4u]));
    return Drive(
        bitcast<f32>(saved[at]),
        bitcast<f32>(saved[at + 1u]),
        bitcast<f32>(saved[at + 2u]),
        before,
        saved[at + 5u],
    );
}

// The goal the robot's position is checked against after its last step.
fn goal_after_step() -> vec2<f32> {
    if MOVING {
        return run.goal_after;
    }
    return model.goal;
}

// Keeps a robot's ring and latch bits in `saved` from u32 `at` on, for its next round (a latch
// table lives there).
fn save(at: u32, ring: ptr<function, Ring>, latches: ptr<function, Latches>) {
    for (var k = 0u; k <= run.stall_window; k++) {
        saved[at + 2u * k] = bitcast<u32>((*ring)[k].x);
        saved[at + 2u * k + 1u] = bitcast<u32>((*ring)[k].y);
    }
    for (var w = 0u; w < run.latch_words; w++) {
        saved[(*latches).table + w] = (*latches).latched[w];
        saved[(*latches).table + run.latch_words + w] = (*latches).ccw[w];
    }
}

fn restore(at: u32, ring: ptr<function, Ring>, latches: ptr<function, Latches>) {
    for (var k = 0u; k <= run.stall_window; k++) {
        let x = bitcast<f32>(saved[at + 2u * k]);
        let y = bitcast<f32>(saved[at + 2u * k + 1u]);
        (*ring)[k] = vec2<f32>(x, y);
    }
    for (var w = 0u; w < run.latch_words; w++) {
        (*latches).latched[w] = saved[(*latches).table + w];
        (*latches).ccw[w] = saved[(*latches).table + run.latch_words + w];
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
    // A robot's saved state: its ring, a unicycle's drive, then its latches.
    let drive_at = at + 2u * (window + 1u);
    var latches: Latches;
    latches.table = drive_at + run.unicycle * DRIVE_WORDS;
    var ring: Ring;
    var drive: Drive;
    var q: vec2<f32>;
    var steps = 0u;
    if run.first_round != 0u {
        q = run.grid_min + (vec2<f32>(f32(id.x), f32(row)) + 0.5) * run.cell;
        // A start inside a body is a collision before the first step.
        if inside_a_body(q) {
            results[index] = CellResult(q, COLLIDED, 0u);
            return;
        }
        // A start the solve never reached cannot reach the goal: known before any step.
        if MODE == MODE_HARMONIC && !solved_reaches(q) {
            results[index] = CellResult(q, UNREACHABLE, 0u);
            return;
        }
        ring[0] = q;
        drive = start_drive(q);
    } else {
        let before = results[index];
        if before.outcome != UNDECIDED {
            return;
        }
        q = before.end;
        steps = before.iterations;
        restore(at, &ring, &latches);
        if run.unicycle != 0u {
            drive = restore_drive(drive_at);
        }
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
        var f_t = total_force(s);
        if MOVING {
            f_t += moving_force(q, steps, position_before(steps, &ring, drive));
        }
        if length(f_t) <= VANISHED_FORCE * length(s.f_a) {
            outcome = TRAPPED;
            break;
        }
        var moved: Moved;
        if MOVING && run.unicycle != 0u {
            moved = drive_step(q, f_t, &drive);
        } else if MOVING {
            moved = moving_step(q, f_t);
        } else {
            moved = step_from(q, f_t, &latches);
        }
        q = moved.q;
        steps += 1u;
        if moved.collided {
            outcome = COLLIDED;
            break;
        }
        // The ring holds a point robot's every position, a unicycle's only those it drove to.
        var counted = steps;
        if MOVING && run.unicycle != 0u {
            if drive.v <= 0.0 {
                continue;
            }
            drive.driven += 1u;
            counted = drive.driven;
        }
        ring[counted % (window + 1u)] = q;
        // Tracer::stalled(): the ring's last `counted` + 1 positions; compare with the one
        // `window` back.
        if counted >= window {
            let back = ring[(counted - window) % (window + 1u)];
            if distance(q, back) < STALL_DISPLACEMENT_IN_STEPS * run.stall_step {
                outcome = TRAPPED;
                break;
            }
        }
    }
    if outcome == UNDECIDED && steps == run.max_iterations {
        let reached = distance(q, goal_after_step()) <= run.goal_tolerance;
        outcome = select(ITERATION_LIMIT, REACHED, reached);
    }
    results[index] = CellResult(q, outcome, steps);
    if outcome == UNDECIDED {
        save(at, &ring, &latches);
        if run.unicycle != 0u {
            save_drive(drive_at, drive);
        }
    }
}
