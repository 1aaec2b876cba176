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

fn add_body(s: ptr<function, Sample>, b: Body, q: vec2<f32>) {
    let r = repulsion(b.dn, b.rho0, q);
    if contributes(r) {
        add_share(s, r, direction_sign(b.centre, q));
    }
}

// evaluate_with_signs() at q over the records `v` lists, `auto` by the static side rule: each
// geometric obstacle, then each map component once, at its nearest listed cell.
fn sample_at(q: vec2<f32>, v: Visit) -> Sample {
    if MODE == MODE_NAVIGATION {
        return navigation_sample(q);
    }
    var s = start_sample(q);
    let own = body_at(q);
    var walk = no_nearest();
    for (var k = v.first; k < v.end; k++) {
        let i = visited_obstacle(v, k);
        let o = obstacles[i];
        if MAP && o.shape == SHAPE_CELL {
            // The component holding q is added once, below, at ρ = 0.
            if o.body != own {
                let done = walk_cell(&walk, o, q);
                if done.body != NO_BODY {
                    add_body(&s, component_body(done), q);
                }
            }
        } else {
            add_body(&s, obstacle_body(i, o, q), q);
        }
    }
    if MAP {
        if walk.body != NO_BODY {
            add_body(&s, component_body(walk), q);
        }
        if own != NO_BODY {
            add_body(&s, holding_body(own), q);
        }
    }
    return s;
}

fn store(id: vec2<u32>, s: Sample) {
    let f_t = total_force(s);
    cells[id.y * tile.width + id.x] = vec4<f32>(total_potential(s), f_t, 0.0);
}

// Every obstacle (and every map cell) for every cell: the reference kernel for `--all-pairs`.
@compute @workgroup_size(8, 8)
fn field_all_pairs(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= tile.width || id.y >= tile.rows {
        return;
    }
    let q = cell_position(id.xy);
    store(id.xy, sample_at(q, Visit(0u, model.obstacle_count, true)));
}

// Only the records registered in the cell's bin: every obstacle and map cell whose support
// reaches the bin.
@compute @workgroup_size(8, 8)
fn field_binned(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= tile.width || id.y >= tile.rows {
        return;
    }
    let q = cell_position(id.xy);
    store(id.xy, sample_at(q, visit(q)));
}
