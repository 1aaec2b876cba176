// U_t and F_t at every cell centre of a grid (src/gpu/field.rs); the model is model.wgsl,
// prepended by Rust.
//
// One dispatch computes one tile: a band of `rows` full grid rows starting at `row0`. Outputs are
// indexed within the tile, row-major, row = y index (row 0 = ymin), one vec4 per cell
// (U_t, F_t.x, F_t.y, unused): one store per cell instead of three, which on a software
// rasteriser (a store there is a loop over the lanes) is most of a cheap cell's cost.

struct Tile {
    // Lower-left corner of the grid and the size of one cell, relative to the local origin.
    grid_min: vec2<f32>,
    cell: vec2<f32>,
    width: u32,
    rows: u32,
    row0: u32,
    _pad: u32,
}

@group(0) @binding(4) var<uniform> tile: Tile;
@group(0) @binding(5) var<storage, read_write> cells: array<vec4<f32>>;

fn cell_position(id: vec2<u32>) -> vec2<f32> {
    let index = vec2<f32>(f32(id.x), f32(id.y + tile.row0));
    return tile.grid_min + (index + 0.5) * tile.cell;
}

fn add_obstacle(s: ptr<function, Sample>, o: Obstacle, q: vec2<f32>) {
    let r = repulsive(o, q);
    if contributes(r) {
        add_share(s, r, direction_sign(o, q));
    }
}

fn store(id: vec2<u32>, s: Sample) {
    let f_t = total_force(s);
    cells[id.y * tile.width + id.x] = vec4<f32>(total_potential(s), f_t, 0.0);
}

// Every obstacle for every cell: the reference kernel for `--all-pairs`.
@compute @workgroup_size(8, 8)
fn field_all_pairs(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= tile.width || id.y >= tile.rows {
        return;
    }
    let q = cell_position(id.xy);
    var s = start_sample(q);
    for (var k = 0u; k < model.obstacle_count; k++) {
        add_obstacle(&s, obstacles[k], q);
    }
    store(id.xy, s);
}

// Only the obstacles registered in the cell's bin: every obstacle whose support reaches the bin.
@compute @workgroup_size(8, 8)
fn field_binned(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= tile.width || id.y >= tile.rows {
        return;
    }
    let q = cell_position(id.xy);
    var s = start_sample(q);
    let v = visit(q);
    for (var k = v.first; k < v.end; k++) {
        add_obstacle(&s, obstacles[visited_obstacle(v, k)], q);
    }
    store(id.xy, s);
}
