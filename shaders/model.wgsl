// The potential-field model of src/field.rs and src/geometry.rs in f32, shared by every kernel
// that evaluates it (field.wgsl, basins.wgsl): Rust prepends this file to each entry file.
//
// Same names and the same order of terms as the Rust model: attractive, then per obstacle
// repulsive (distance_and_normal → rho clamp → U_r, F_r) and vortex, then the mode's totals.
// A map's components (src/map/bodies.rs) are bodies too: each is walked as its boundary cells,
// keeping the nearest (see "map components" below).
// Every position is relative to a local origin chosen on the CPU (the bounds' centre), so the f32
// coordinates stay small wherever the scene sits in the plane.
//
// The scene's bindings live here (0–3); entry files add their own from binding 4 on.
//
// Mode, attractive law, direction and "are there polygons" are pipeline-overridable constants,
// not uniforms: a software rasteriser (lavapipe, llvmpipe) runs every lane through both sides
// of a branch it cannot prove uniform, so a uniform switch costs all of its cases; a constant
// lets the driver's compiler drop the unused ones.

// 0 conventional, 1 vortex, 2 hybrid, 4 ge-cui, 5 navigation (mirror.rs mode_code).
override MODE: u32;
// 0 quadratic, 1 conic, 2 hybrid.
override LAW: u32;
// 0 cw, 1 ccw, 2 auto.
override DIRECTION: u32;
// Whether any obstacle is a polygon (otherwise the polygon code is compiled out).
override POLYGONS: bool;
// Whether the scene has a map (otherwise the map code is compiled out).
override MAP: bool;
// Whether the scene is planned in time (only basins.wgsl reads it: its lockstep step is compiled
// out of every still scene's kernel, as the masked lanes of a software driver would otherwise
// run its loops and spend the invocation's loop budget).
override MOVING: bool;

struct Model {
    goal: vec2<f32>,
    // Lower-left corner of the obstacle bin grid and 1 / (size of one bin).
    bin_min: vec2<f32>,
    bin_inv_size: vec2<f32>,
    bin_count: vec2<u32>,
    // Records: the geometric obstacles, then on a map scene its boundary cells.
    obstacle_count: u32,
    k_a: f32,
    k_r: f32,
    d_star: f32,
    rho_min: f32,
    // The map, when MAP: ρ0 of every component, the lower-left corner of its cell (0, 0), its
    // cells along x and y and their side; where its cell labels start in `bins`, the body index
    // of component 0, and where the components' centroids start in `vertices`.
    map_rho0: f32,
    map_min: vec2<f32>,
    map_size: vec2<u32>,
    map_resolution: f32,
    labels_first: u32,
    first_component: u32,
    centroids_first: u32,
    // Ge & Cui's exponent n; the navigation function's exponent k and its world disc (centre
    // relative to the local origin, radius).
    ge_cui_n: f32,
    nav_k: f32,
    world: vec2<f32>,
    world_radius: f32,
    _pad0: u32,
}

// A geometric obstacle, or one boundary cell of a map component (`center` its centre, `radius`
// half its side). Records: the geometric obstacles in scene order, then the cells ordered by
// component, so every bin lists one component's cells one after another.
struct Obstacle {
    // The obstacle's centroid (the centre of a point or disc), relative to the local origin.
    center: vec2<f32>,
    // Disc radius; 0 for points; a polygon's rounding (the robot's radius it is grown by).
    radius: f32,
    rho0: f32,
    // 0 point, 1 circle, 2 polygon (vertices[first_vertex .. first_vertex + vertex_count], ccw),
    // 3 map cell.
    shape: u32,
    first_vertex: u32,
    vertex_count: u32,
    // The body: an obstacle's own index; first_component + c for a cell of component c.
    body: u32,
}

@group(0) @binding(0) var<uniform> model: Model;
@group(0) @binding(1) var<storage, read> obstacles: array<Obstacle>;
@group(0) @binding(2) var<storage, read> vertices: array<vec2<f32>>;
// Bin b's obstacles are bins[bins[b] .. bins[b + 1]] (offsets first, then the indices); on a
// map scene the component label of each map cell follows, row-major from the bottom, from
// model.labels_first on.
@group(0) @binding(3) var<storage, read> bins: array<u32>;

// Codes shared with the host: src/gpu/mirror.rs declares each under the same name, and its
// test checks the two agree. Keep them in step.
const SHAPE_POINT: u32 = 0u;
const SHAPE_CIRCLE: u32 = 1u;
const SHAPE_POLYGON: u32 = 2u;
const SHAPE_CELL: u32 = 3u;
// The label of a map cell that no component holds.
const NO_COMPONENT: u32 = 0xffffffffu;

const LAW_QUADRATIC: u32 = 0u;
const LAW_CONIC: u32 = 1u;
const LAW_HYBRID: u32 = 2u;

const MODE_CONVENTIONAL: u32 = 0u;
const MODE_VORTEX: u32 = 1u;
const MODE_HYBRID: u32 = 2u;
// A solved field: only basins.wgsl runs it (its solved_sample()).
const MODE_HARMONIC: u32 = 3u;
const MODE_GE_CUI: u32 = 4u;
const MODE_NAVIGATION: u32 = 5u;

const DIRECTION_CW: u32 = 0u;
const DIRECTION_CCW: u32 = 1u;
const DIRECTION_AUTO: u32 = 2u;

const CCW: f32 = 1.0;
const CW: f32 = -1.0;

// ---- geometry.rs ----

struct DistanceNormal {
    distance: f32,
    normal: vec2<f32>,
}

fn distance_and_normal(o: Obstacle, q: vec2<f32>) -> DistanceNormal {
    if POLYGONS && o.shape == SHAPE_POLYGON {
        var dn = polygon(o.first_vertex, o.vertex_count, q);
        dn.distance -= o.radius;
        return dn;
    }
    // A point is a disc of radius 0: r − 0 is r exactly, as the CPU's radial(q, c, 0.0).
    return radial(q, o.center, o.radius);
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
    return attractive_to(model.goal, q);
}

// field.rs attractive(gains, goal, q): the pull toward any goal (a swarm's robots each have one).
fn attractive_to(goal: vec2<f32>, q: vec2<f32>) -> Term {
    let offset = q - goal;
    let d = length(offset);
    if LAW == LAW_QUADRATIC {
        return quadratic(offset, d);
    }
    if LAW == LAW_CONIC {
        return conic(offset, d, 1.0);
    }
    if d <= model.d_star {
        return quadratic(offset, d);
    }
    let c = conic(offset, d, model.d_star);
    return Term(c.u - 0.5 * model.k_a * model.d_star * model.d_star, c.f);
}

fn quadratic(offset: vec2<f32>, d: f32) -> Term {
    return Term(0.5 * model.k_a * d * d, -model.k_a * offset);
}

// Beyond the switch distance the pull has constant size k_a·d_star (continuous with the
// quadratic law at d = d_star); the conic law is the same with d_star = 1.
fn conic(offset: vec2<f32>, d: f32, d_star: f32) -> Term {
    var direction = vec2<f32>(0.0);
    if d > 0.0 {
        direction = offset / d;
    }
    return Term(model.k_a * d_star * d, -model.k_a * d_star * direction);
}

// The mode's repulsion of one body at q (field.rs evaluate_among's `law`).
fn repulsion(dn: DistanceNormal, rho0: f32, q: vec2<f32>) -> Term {
    if MODE == MODE_GE_CUI {
        return ge_cui_repulsion(dn, rho0, q);
    }
    return conventional_repulsion(dn, rho0);
}

// field.rs repulsion(): eq. 3 and 6 from a body's distance, normal and ρ0, whatever the body.
fn conventional_repulsion(dn: DistanceNormal, rho0: f32) -> Term {
    let rho = max(dn.distance, model.rho_min);
    if rho > rho0 {
        return Term(0.0, vec2<f32>(0.0));
    }
    let excess = 1.0 / rho - 1.0 / rho0;
    let u = 0.5 * model.k_r * excess * excess;
    let f = model.k_r * excess / (rho * rho) * dn.normal;
    return Term(u, f);
}

// remedies.rs ge_cui_repulsion(): the conventional repulsion times dⁿ, plus the pull toward
// the goal that dⁿ's gradient adds (Ge & Cui 2000).
fn ge_cui_repulsion(dn: DistanceNormal, rho0: f32, q: vec2<f32>) -> Term {
    let rho = max(dn.distance, model.rho_min);
    if rho > rho0 {
        return Term(0.0, vec2<f32>(0.0));
    }
    let n = model.ge_cui_n;
    let to_goal = model.goal - q;
    let d = length(to_goal);
    let excess = 1.0 / rho - 1.0 / rho0;
    let dn_factor = pow(d, n);
    let u = 0.5 * model.k_r * excess * excess * dn_factor;
    let f1 = model.k_r * excess * dn_factor / (rho * rho);
    var f2 = 0.0;
    var toward_goal = vec2<f32>(0.0);
    if d > 0.0 {
        f2 = 0.5 * n * model.k_r * excess * excess * pow(d, n - 1.0);
        toward_goal = to_goal / d;
    }
    return Term(u, f1 * dn.normal + f2 * toward_goal);
}

// glam's perp(): the vector turned by +90°.
fn vortex(f_r: vec2<f32>, sign: f32) -> vec2<f32> {
    return sign * vec2<f32>(-f_r.y, f_r.x);
}

// About a body's centre: a geometric obstacle's centroid, a map component's mean cell centre.
fn side_sign(centre: vec2<f32>, q: vec2<f32>) -> f32 {
    let to_robot = q - centre;
    let to_goal = model.goal - centre;
    let side = to_robot.x * to_goal.y - to_robot.y * to_goal.x;
    let tie = 1e-9 * length(to_robot) * length(to_goal);
    if side > tie {
        return CCW;
    }
    return CW;
}

fn direction_sign(centre: vec2<f32>, q: vec2<f32>) -> f32 {
    if DIRECTION == DIRECTION_CW {
        return CW;
    }
    if DIRECTION == DIRECTION_CCW {
        return CCW;
    }
    return side_sign(centre, q);
}

struct Sample {
    u_a: f32,
    u_r: f32,
    f_a: vec2<f32>,
    f_r: vec2<f32>,
    f_v: vec2<f32>,
}

fn start_sample(q: vec2<f32>) -> Sample {
    let a = attractive(q);
    return Sample(a.u, 0.0, a.f, vec2<f32>(0.0), vec2<f32>(0.0));
}

// The loop body of evaluate_with_signs(), split where the CPU calls its sign closure: only an
// obstacle that contributes asks for its vortex sign.
fn contributes(r: Term) -> bool {
    return !(r.u == 0.0 && all(r.f == vec2<f32>(0.0)));
}

// FieldMode::has_vortex().
fn has_vortex() -> bool {
    return MODE == MODE_VORTEX || MODE == MODE_HYBRID;
}

fn add_share(s: ptr<function, Sample>, r: Term, sign: f32) {
    (*s).u_r += r.u;
    (*s).f_r += r.f;
    if has_vortex() {
        (*s).f_v += vortex(r.f, sign);
    }
}

fn total_potential(s: Sample) -> f32 {
    return s.u_a + s.u_r;
}

fn total_force(s: Sample) -> vec2<f32> {
    if MODE == MODE_VORTEX {
        return s.f_a + s.f_v;
    }
    if MODE == MODE_HYBRID {
        return s.f_a + (s.f_r + s.f_v);
    }
    return s.f_a + s.f_r;
}

// ---- remedies.rs navigation(): Rimon & Koditschek's navigation function, in log form ----

// ln(eᵃ + eᵇ) without overflow.
fn log_add_exp(a: f32, b: f32) -> f32 {
    let m = max(a, b);
    return m + log(1.0 + exp(-abs(a - b)));
}

// ln β and ∇β/β over the world disc and every obstacle as a disc (a point's radius ρ_min).
struct LogBeta {
    ln_beta: f32,
    grad: vec2<f32>,
}

fn log_beta(q: vec2<f32>) -> LogBeta {
    let rho_w = max(model.world_radius - distance(q, model.world), model.rho_min);
    let beta_w = rho_w * (2.0 * model.world_radius - rho_w);
    var b = LogBeta(log(beta_w), -2.0 * (q - model.world) / beta_w);
    for (var i = 0u; i < model.obstacle_count; i++) {
        let o = obstacles[i];
        var radius = o.radius;
        if o.shape == SHAPE_POINT {
            radius = model.rho_min;
        }
        let rho = max(distance(q, o.center) - radius, model.rho_min);
        let beta = rho * (rho + 2.0 * radius);
        b.ln_beta += log(beta);
        b.grad += 2.0 * (q - o.center) / beta;
    }
    return b;
}

// φ as U_a, the goal's share of −∇φ as F_a and the obstacles' as F_r.
fn navigation_sample(q: vec2<f32>) -> Sample {
    let k = model.nav_k;
    let offset = q - model.goal;
    let gamma = dot(offset, offset);
    if gamma == 0.0 {
        return Sample(0.0, 0.0, vec2<f32>(0.0), vec2<f32>(0.0), vec2<f32>(0.0));
    }
    let ln_gamma = log(gamma);
    let b = log_beta(q);
    let l = log_add_exp(k * ln_gamma, b.ln_beta);
    let phi = exp(ln_gamma - l / k);
    let one_minus_w = exp(b.ln_beta - l);
    let f_a = -one_minus_w * exp(-l / k) * 2.0 * offset;
    let f_r = one_minus_w * phi / k * b.grad;
    return Sample(phi, 0.0, f_a, f_r, vec2<f32>(0.0));
}

// ---- bodies: what one obstacle or map component adds ----

// One body as the sum sees it: its index (obstacles, then map components, as the planner latches
// them), its distance and normal from q, its ρ0 and the centre `auto` measures sides about.
struct Body {
    index: u32,
    dn: DistanceNormal,
    rho0: f32,
    centre: vec2<f32>,
}

fn obstacle_body(i: u32, o: Obstacle, q: vec2<f32>) -> Body {
    return Body(i, distance_and_normal(o, q), o.rho0, o.center);
}

// ---- map components (src/map/bodies.rs MapBodies::near) ----

// No body: what body_at() gives off the map's blocked cells, and a walk before its first cell.
const NO_BODY: u32 = 0xffffffffu;

// The body index of the map component whose cell holds q (MapBodies::component_at), or NO_BODY.
fn body_at(q: vec2<f32>) -> u32 {
    if !MAP {
        return NO_BODY;
    }
    let c = floor((q - model.map_min) / model.map_resolution);
    if any(c < vec2<f32>(0.0)) || any(c >= vec2<f32>(model.map_size)) {
        return NO_BODY;
    }
    let label = bins[model.labels_first + u32(c.y) * model.map_size.x + u32(c.x)];
    if label == NO_COMPONENT {
        return NO_BODY;
    }
    return model.first_component + label;
}

// A walk over q's records keeps the nearest cell of the component it is in, one at a time: a
// bin lists each component's cells consecutively, so a component is done when the next starts.
struct Nearest {
    body: u32,
    distance: f32,
    // q minus the nearest point of the nearest cell's square.
    offset: vec2<f32>,
}

fn no_nearest() -> Nearest {
    return Nearest(NO_BODY, 3.4e38, vec2<f32>(0.0));
}

// Takes map cell o into the walk; returns the component o ends (body NO_BODY when none ends:
// o continues the one walked, or is the first cell).
fn walk_cell(n: ptr<function, Nearest>, o: Obstacle, q: vec2<f32>) -> Nearest {
    var done = no_nearest();
    if o.body != (*n).body {
        done = *n;
        *n = Nearest(o.body, 3.4e38, vec2<f32>(0.0));
    }
    let half = vec2<f32>(o.radius);
    let offset = q - clamp(q, o.center - half, o.center + half);
    let d = length(offset);
    if d < (*n).distance {
        (*n).distance = d;
        (*n).offset = offset;
    }
    return done;
}

// A component as a body: ρ its nearest cell's distance, ∇ρ the unit vector from that cell to q
// (zero on the cell), ρ0 the scene's, and its centroid.
fn component_body(n: Nearest) -> Body {
    var normal = vec2<f32>(0.0);
    if n.distance > 0.0 {
        normal = n.offset / n.distance;
    }
    let centroid = vertices[model.centroids_first + (n.body - model.first_component)];
    return Body(n.body, DistanceNormal(n.distance, normal), model.map_rho0, centroid);
}

// The component holding q: ρ = 0 and no direction, however deep q is inside.
fn holding_body(own: u32) -> Body {
    return component_body(Nearest(own, 0.0, vec2<f32>(0.0)));
}

// ---- the bins (src/gpu/bins.rs) ----

// The records to visit: positions [first, end) of the bin table, or with `all` set (the
// all-pairs kernel) the record indices themselves.
struct Visit {
    first: u32,
    end: u32,
    all: bool,
}

// q's bin. The bins cover every record's support (src/gpu/bins.rs): outside them (a robot that
// left the bounds) nothing is felt, and nothing is visited.
fn visit(q: vec2<f32>) -> Visit {
    let b = floor((q - model.bin_min) * model.bin_inv_size);
    if any(b < vec2<f32>(0.0)) || any(b >= vec2<f32>(model.bin_count)) {
        return Visit(0u, 0u, false);
    }
    let bin = u32(b.y) * model.bin_count.x + u32(b.x);
    return Visit(bins[bin], bins[bin + 1u], false);
}

fn visited_obstacle(v: Visit, k: u32) -> u32 {
    if v.all {
        return k;
    }
    return bins[k];
}
