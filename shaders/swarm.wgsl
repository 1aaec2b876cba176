// A swarm's synchronous step (src/swarm/step.rs of the model crate) in f32, after model.wgsl:
// every robot reads the positions of step k from `robots_in` and writes step k + 1 to
// `robots_out`; the host swaps the two between steps.
//
// The robots are binned by cell on the GPU each step, a counting sort in five passes:
//   count_cells   each robot finds its cell and takes a rank in it (an atomic counter);
//   scan_blocks   each block of SCAN_BLOCK cells turns its counts into offsets (and clears the
//                 counts for the next step), writing the block's total;
//   scan_sums     one workgroup turns the block totals into the blocks' offsets;
//   scatter       each robot writes its index at its cell's start plus its rank;
//   sort_cells    each cell sorts its list by robot index, so the order in which a robot adds
//                 its neighbours, and so the rounding of its sum, is the same on every run;
//   gather        each robot's position is copied into `sorted`, in list order;
// then step_robots sums, for each robot, its goal's pull and the repulsion of every robot in the
// 3×3 cells around its own, and moves it. It takes the robots in list order and reads the
// neighbours from `sorted`, so nearby invocations read nearby memory. Cells are at least the repulsion's reach wide, so
// nothing within reach lies further out. Positions are relative to a local origin (the centre of
// the cell grid) so f32 keeps them precise.

// The host's SwarmParams (gpu/src/swarm.rs), tied by a naga test.
struct SwarmParams {
    grid_min: vec2<f32>,
    // 1 / the cells' side.
    inv_side: f32,
    count: u32,
    cells_x: u32,
    cells_y: u32,
    // ceil(cells / SCAN_BLOCK).
    blocks: u32,
    // 2 · the robots' radius, ρ0, the step length and the goal tolerance.
    diameter: f32,
    rho0: f32,
    step: f32,
    goal_tolerance: f32,
    _pad0: u32,
}

// The host's GpuRobot: position and goal relative to the origin, and whether it has arrived.
struct Robot {
    position: vec2<f32>,
    goal: vec2<f32>,
    arrived: u32,
    _pad0: u32,
}

// Robots per workgroup, and cells per block of the scan (one cell per invocation).
const SWARM_WORKGROUP: u32 = 256u;
const SCAN_BLOCK: u32 = 256u;
// The most robots a cell's list is sorted for (sort_cells).
const MAX_SORTED: u32 = 256u;
// The largest finite f32: a force of this size or more (or NaN) moves no robot.
const MAX_F32: f32 = 3.40282347e38;

@group(0) @binding(4) var<uniform> swarm: SwarmParams;
@group(0) @binding(5) var<storage, read> robots_in: array<Robot>;
@group(0) @binding(6) var<storage, read_write> robots_out: array<Robot>;
// Cell counts [0, C), cell offsets within their block [C, 2C), block offsets [2C, 2C + blocks).
@group(0) @binding(7) var<storage, read_write> cells: array<atomic<u32>>;
// Robot indices by cell [0, N), each robot's cell [N, 2N) and its rank in the cell [2N, 3N).
@group(0) @binding(8) var<storage, read_write> lists: array<u32>;
// The positions of the robots of lists[0 .. N], in the same order.
@group(0) @binding(9) var<storage, read_write> sorted: array<vec2<f32>>;

var<workgroup> partial: array<u32, SCAN_BLOCK>;

fn cell_total() -> u32 {
    return swarm.cells_x * swarm.cells_y;
}

// The cell holding q, clamped to the grid: clamping never moves two cells further apart, so a
// robot that left the grid still finds every neighbour in the 3×3 block around its cell.
fn cell_of(q: vec2<f32>) -> vec2<u32> {
    let c = floor((q - swarm.grid_min) * swarm.inv_side);
    let last = vec2<f32>(f32(swarm.cells_x - 1u), f32(swarm.cells_y - 1u));
    return vec2<u32>(clamp(c, vec2<f32>(0.0), last));
}

// Where cell c's robots start in `lists` (the robot count for c = C, the end of the last).
fn cell_start(c: u32) -> u32 {
    let total = cell_total();
    if c >= total {
        return swarm.count;
    }
    return atomicLoad(&cells[total + c]) + atomicLoad(&cells[2u * total + c / SCAN_BLOCK]);
}

@compute @workgroup_size(SWARM_WORKGROUP)
fn count_cells(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= swarm.count {
        return;
    }
    let c = cell_of(robots_in[i].position);
    let cell = c.y * swarm.cells_x + c.x;
    lists[swarm.count + i] = cell;
    lists[2u * swarm.count + i] = atomicAdd(&cells[cell], 1u);
}

// The exclusive prefix sum of `value` over the workgroup (Hillis–Steele in shared memory).
fn exclusive_scan(local: u32, value: u32) -> u32 {
    partial[local] = value;
    workgroupBarrier();
    for (var offset = 1u; offset < SCAN_BLOCK; offset = offset * 2u) {
        var add = 0u;
        if local >= offset {
            add = partial[local - offset];
        }
        workgroupBarrier();
        partial[local] += add;
        workgroupBarrier();
    }
    return partial[local] - value;
}

@compute @workgroup_size(SCAN_BLOCK)
fn scan_blocks(
    @builtin(local_invocation_id) local: vec3<u32>,
    @builtin(workgroup_id) group: vec3<u32>,
) {
    let total = cell_total();
    let c = group.x * SCAN_BLOCK + local.x;
    var n = 0u;
    if c < total {
        n = atomicLoad(&cells[c]);
        atomicStore(&cells[c], 0u);
    }
    let before = exclusive_scan(local.x, n);
    if c < total {
        atomicStore(&cells[total + c], before);
    }
    if local.x == SCAN_BLOCK - 1u {
        atomicStore(&cells[2u * total + group.x], before + n);
    }
}

// One workgroup: each invocation adds up a run of consecutive block totals, the runs are
// scanned together, and each invocation writes its run's offsets.
@compute @workgroup_size(SCAN_BLOCK)
fn scan_sums(@builtin(local_invocation_id) local: vec3<u32>) {
    let base = 2u * cell_total();
    let per = (swarm.blocks + SCAN_BLOCK - 1u) / SCAN_BLOCK;
    let first = local.x * per;
    let last = min(first + per, swarm.blocks);
    var run = 0u;
    for (var b = first; b < last; b++) {
        run += atomicLoad(&cells[base + b]);
    }
    var offset = exclusive_scan(local.x, run);
    for (var b = first; b < last; b++) {
        let size = atomicLoad(&cells[base + b]);
        atomicStore(&cells[base + b], offset);
        offset += size;
    }
}

@compute @workgroup_size(SWARM_WORKGROUP)
fn scatter(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= swarm.count {
        return;
    }
    let cell = lists[swarm.count + i];
    lists[cell_start(cell) + lists[2u * swarm.count + i]] = i;
}

// Insertion sort of one cell's list: the ranks come from atomics, in whatever order the robots
// reached them. A cell of more than MAX_SORTED robots (a crowd much denser than ρ0 apart) is
// left in that order: its sort would cost the square of its size and could pass a software
// driver's loop limit. Only the rounding of the sums then varies from run to run.
@compute @workgroup_size(SWARM_WORKGROUP)
fn sort_cells(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = id.x;
    if c >= cell_total() {
        return;
    }
    let begin = cell_start(c);
    let end = cell_start(c + 1u);
    if end - begin > MAX_SORTED {
        return;
    }
    for (var k = begin + 1u; k < end; k++) {
        let robot = lists[k];
        var m = k;
        while m > begin && lists[m - 1u] > robot {
            lists[m] = lists[m - 1u];
            m -= 1u;
        }
        lists[m] = robot;
    }
}

@compute @workgroup_size(SWARM_WORKGROUP)
fn gather(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if k < swarm.count {
        sorted[k] = robots_in[lists[k]].position;
    }
}

// The repulsion on the robot at q, listed at `own`, of every other robot listed in
// lists[first .. last].
fn add_neighbours(s: ptr<function, Sample>, own: u32, q: vec2<f32>, first: u32, last: u32) {
    let sign = direction_sign(vec2<f32>(0.0), q);
    for (var k = first; k < last; k++) {
        if k == own {
            continue;
        }
        let offset = q - sorted[k];
        let centre = length(offset);
        let distance = centre - swarm.diameter;
        if distance >= swarm.rho0 {
            continue;
        }
        var away = vec2<f32>(0.0);
        if centre > 0.0 {
            away = offset / centre;
        }
        let r = conventional_repulsion(DistanceNormal(distance, away), swarm.rho0);
        add_share(s, r, sign);
    }
}

// F at q: the pull to the robot's goal and the mode's share of each neighbour's repulsion,
// from the 3×3 cells around q's (each row of three cells is one run of `lists`).
fn swarm_force(own: u32, q: vec2<f32>, goal: vec2<f32>) -> vec2<f32> {
    let a = attractive_to(goal, q);
    var s = Sample(a.u, 0.0, a.f, vec2<f32>(0.0), vec2<f32>(0.0));
    let c = cell_of(q);
    let x0 = select(c.x - 1u, 0u, c.x == 0u);
    let x1 = min(c.x + 1u, swarm.cells_x - 1u);
    let y0 = select(c.y - 1u, 0u, c.y == 0u);
    let y1 = min(c.y + 1u, swarm.cells_y - 1u);
    for (var y = y0; y <= y1; y++) {
        let row = y * swarm.cells_x;
        add_neighbours(&s, own, q, cell_start(row + x0), cell_start(row + x1 + 1u));
    }
    return total_force(s);
}

@compute @workgroup_size(SWARM_WORKGROUP)
fn step_robots(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if k >= swarm.count {
        return;
    }
    let i = lists[k];
    var robot = robots_in[i];
    if robot.arrived != 0u || length(robot.position - robot.goal) <= swarm.goal_tolerance {
        robot.arrived = 1u;
        robots_out[i] = robot;
        return;
    }
    let f = swarm_force(k, robot.position, robot.goal);
    let size = length(f);
    if size > 0.0 && size <= MAX_F32 {
        robot.position += swarm.step * (f / size);
        robot.arrived = select(0u, 1u, length(robot.position - robot.goal) <= swarm.goal_tolerance);
    }
    robots_out[i] = robot;
}
