// The potential-field model of src/field.rs and src/geometry.rs in f32, over a grid of cell centres.
//
// Same names and the same order of terms as the Rust model: attractive, then per obstacle
// repulsive (distance_and_normal → rho clamp → U_r, F_r) and vortex, then the mode's totals.
// Every position is relative to a local origin chosen on the CPU (the bounds' centre), so the f32
// coordinates stay small wherever the scene sits in the plane.
//
// One dispatch computes one tile: a band of `tile_rows` full grid rows starting at `row0`.
// Outputs are indexed within the tile, row-major, row = y index (row 0 = ymin).

struct Params {
    // Lower-left corner of the grid and the size of one cell, relative to the local origin.
    grid_min: vec2<f32>,
    cell: vec2<f32>,
    goal: vec2<f32>,
    // Lower-left corner of the obstacle bin grid and 1 / (size of one bin).
    bin_min: vec2<f32>,
    bin_inv_size: vec2<f32>,
    bin_count: vec2<u32>,
    width: u32,
    tile_rows: u32,
    row0: u32,
    obstacle_count: u32,
    k_a: f32,
    k_r: f32,
    d_star: f32,
    rho_min: f32,
    // 0 quadratic, 1 conic, 2 hybrid.
    law: u32,
    // 0 conventional, 1 vortex, 2 hybrid.
    mode: u32,
    // 0 cw, 1 ccw, 2 auto.
    direction: u32,
    _pad: u32,
}

struct Obstacle {
    // The obstacle's centroid (the centre of a point or disc), relative to the local origin.
    center: vec2<f32>,
    // Disc radius; 0 for points and polygons.
    radius: f32,
    rho0: f32,
    // 0 point, 1 circle, 2 polygon (vertices[first_vertex .. first_vertex + vertex_count], ccw).
    shape: u32,
    first_vertex: u32,
    vertex_count: u32,
    _pad: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> obstacles: array<Obstacle>;
@group(0) @binding(2) var<storage, read> vertices: array<vec2<f32>>;
// Bin b's obstacles are bins[bins[b] .. bins[b + 1]] (offsets first, then the indices).
@group(0) @binding(3) var<storage, read> bins: array<u32>;
@group(0) @binding(4) var<storage, read_write> potential: array<f32>;
@group(0) @binding(5) var<storage, read_write> force_x: array<f32>;
@group(0) @binding(6) var<storage, read_write> force_y: array<f32>;

const SHAPE_POINT: u32 = 0u;
const SHAPE_CIRCLE: u32 = 1u;

const LAW_QUADRATIC: u32 = 0u;
const LAW_CONIC: u32 = 1u;

const MODE_CONVENTIONAL: u32 = 0u;
const MODE_VORTEX: u32 = 1u;

const DIRECTION_CW: u32 = 0u;
const DIRECTION_CCW: u32 = 1u;

const CCW: f32 = 1.0;
const CW: f32 = -1.0;

// ---- geometry.rs ----

struct DistanceNormal {
    distance: f32,
    normal: vec2<f32>,
}

fn distance_and_normal(o: Obstacle, q: vec2<f32>) -> DistanceNormal {
    if o.shape == SHAPE_POINT {
        return radial(q, o.center, 0.0);
    }
    if o.shape == SHAPE_CIRCLE {
        return radial(q, o.center, o.radius);
    }
    return polygon(o.first_vertex, o.vertex_count, q);
}

fn radial(q: vec2<f32>, center: vec2<f32>, radius: f32) -> DistanceNormal {
    let offset = q - center;
    let r = length(offset);
    var normal = vec2<f32>(0.0);
    if r > 0.0 {
        normal = offset / r;
    }
    return DistanceNormal(r - radius, normal);
}

fn polygon(first: u32, count: u32, q: vec2<f32>) -> DistanceNormal {
    var inside = true;
    var best_outside = 3.4e38;
    var best_outside_offset = vec2<f32>(0.0);
    var best_inside = 3.4e38;
    var best_inside_normal = vec2<f32>(0.0);
    for (var i = 0u; i < count; i++) {
        let a = vertices[first + i];
        let b = vertices[first + (i + 1u) % count];
        let edge = b - a;
        let outward = normalize(vec2<f32>(edge.y, -edge.x));
        let height = dot(q - a, outward);
        if height > 0.0 {
            inside = false;
        }
        let t = clamp(dot(q - a, edge) / dot(edge, edge), 0.0, 1.0);
        let offset = q - (a + edge * t);
        let d = length(offset);
        if d < best_outside {
            best_outside = d;
            best_outside_offset = offset;
        }
        if -height < best_inside {
            best_inside = -height;
            best_inside_normal = outward;
        }
    }
    // On the boundary itself (a vertex, by round-off "outside") the offset is zero and has no
    // direction: the nearest edge's normal does.
    if inside || best_outside == 0.0 {
        return DistanceNormal(-best_inside, best_inside_normal);
    }
    return DistanceNormal(best_outside, best_outside_offset / best_outside);
}

// ---- field.rs ----

struct Term {
    u: f32,
    f: vec2<f32>,
}

fn attractive(q: vec2<f32>) -> Term {
    let offset = q - params.goal;
    let d = length(offset);
    if params.law == LAW_QUADRATIC {
        return quadratic(offset, d);
    }
    if params.law == LAW_CONIC {
        return conic(offset, d, 1.0);
    }
    if d <= params.d_star {
        return quadratic(offset, d);
    }
    let c = conic(offset, d, params.d_star);
    return Term(c.u - 0.5 * params.k_a * params.d_star * params.d_star, c.f);
}

fn quadratic(offset: vec2<f32>, d: f32) -> Term {
    return Term(0.5 * params.k_a * d * d, -params.k_a * offset);
}

// Beyond the switch distance the pull has constant size k_a·d_star (continuous with the
// quadratic law at d = d_star); the conic law is the same with d_star = 1.
fn conic(offset: vec2<f32>, d: f32, d_star: f32) -> Term {
    var direction = vec2<f32>(0.0);
    if d > 0.0 {
        direction = offset / d;
    }
    return Term(params.k_a * d_star * d, -params.k_a * d_star * direction);
}

fn repulsive(o: Obstacle, q: vec2<f32>) -> Term {
    let dn = distance_and_normal(o, q);
    let rho = max(dn.distance, params.rho_min);
    if rho > o.rho0 {
        return Term(0.0, vec2<f32>(0.0));
    }
    let excess = 1.0 / rho - 1.0 / o.rho0;
    let u = 0.5 * params.k_r * excess * excess;
    let f = params.k_r * excess / (rho * rho) * dn.normal;
    return Term(u, f);
}

// glam's perp(): the vector turned by +90°.
fn vortex(f_r: vec2<f32>, sign: f32) -> vec2<f32> {
    return sign * vec2<f32>(-f_r.y, f_r.x);
}

fn side_sign(o: Obstacle, q: vec2<f32>) -> f32 {
    let to_robot = q - o.center;
    let to_goal = params.goal - o.center;
    let side = to_robot.x * to_goal.y - to_robot.y * to_goal.x;
    let tie = 1e-9 * length(to_robot) * length(to_goal);
    if side > tie {
        return CCW;
    }
    return CW;
}

fn direction_sign(o: Obstacle, q: vec2<f32>) -> f32 {
    if params.direction == DIRECTION_CW {
        return CW;
    }
    if params.direction == DIRECTION_CCW {
        return CCW;
    }
    return side_sign(o, q);
}

struct Sample {
    u_a: f32,
    u_r: f32,
    f_a: vec2<f32>,
    f_r: vec2<f32>,
    f_v: vec2<f32>,
}

// The loop body of evaluate_with_signs(): one obstacle's share.
fn add_obstacle(s: ptr<function, Sample>, o: Obstacle, q: vec2<f32>) {
    let r = repulsive(o, q);
    if r.u == 0.0 && all(r.f == vec2<f32>(0.0)) {
        return;
    }
    (*s).u_r += r.u;
    (*s).f_r += r.f;
    if params.mode != MODE_CONVENTIONAL {
        (*s).f_v += vortex(r.f, direction_sign(o, q));
    }
}

fn cell_position(id: vec2<u32>) -> vec2<f32> {
    let index = vec2<f32>(f32(id.x), f32(id.y + params.row0));
    return params.grid_min + (index + 0.5) * params.cell;
}

fn store(id: vec2<u32>, s: Sample) {
    let u_t = s.u_a + s.u_r;
    var f_t = s.f_a;
    if params.mode == MODE_CONVENTIONAL {
        f_t += s.f_r;
    } else if params.mode == MODE_VORTEX {
        f_t += s.f_v;
    } else {
        f_t += s.f_r + s.f_v;
    }
    let i = id.y * params.width + id.x;
    potential[i] = u_t;
    force_x[i] = f_t.x;
    force_y[i] = f_t.y;
}

fn start(q: vec2<f32>) -> Sample {
    let a = attractive(q);
    return Sample(a.u, 0.0, a.f, vec2<f32>(0.0), vec2<f32>(0.0));
}

// Every obstacle for every cell: the reference kernel for `--all-pairs`.
@compute @workgroup_size(16, 16)
fn field_all_pairs(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.tile_rows {
        return;
    }
    let q = cell_position(id.xy);
    var s = start(q);
    for (var k = 0u; k < params.obstacle_count; k++) {
        add_obstacle(&s, obstacles[k], q);
    }
    store(id.xy, s);
}

// Only the obstacles registered in the cell's bin: every obstacle whose support reaches the bin.
@compute @workgroup_size(16, 16)
fn field_binned(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.tile_rows {
        return;
    }
    let q = cell_position(id.xy);
    var s = start(q);
    let b = clamp(
        vec2<i32>(floor((q - params.bin_min) * params.bin_inv_size)),
        vec2<i32>(0),
        vec2<i32>(params.bin_count) - 1
    );
    let bin = u32(b.y) * params.bin_count.x + u32(b.x);
    let end = bins[bin + 1u];
    for (var k = bins[bin]; k < end; k++) {
        add_obstacle(&s, obstacles[bins[k]], q);
    }
    store(id.xy, s);
}
