// Line integral convolution over the plot: each pixel follows the field's direction a number of
// steps forwards and backwards and averages a value noise along the way, so noise smears into
// streaks along the flow. The noise is a hash of figure-pixel lattice points and the seed, and the
// pixel is found from the fragment's own position in the figure, so every tile of a figure draws
// the same texture and any two runs give the same pixels.

struct Lic {
    // The plot rectangle, figure pixels.
    rect_min: vec2<f32>,
    rect_size: vec2<f32>,
    // Pixels per world unit along x and y (world y runs up, pixel y down).
    px_per_world: vec2<f32>,
    // Integration step in pixels and the steps taken each way.
    step: f32,
    steps: u32,
    // The noise's cell side in pixels, and how much the averaged noise is stretched.
    grain: f32,
    contrast: f32,
    seed: u32,
    _pad: u32,
}

struct Quad {
    @location(0) min: vec2<f32>,
    @location(1) max: vec2<f32>,
}

@group(1) @binding(0) var<uniform> lic: Lic;
// Per grid cell: the unit direction (world) in rg, the contrast weight in b, the coverage in a
// (0 inside bodies, where no texture is drawn); row 0 at world ymin.
@group(1) @binding(1) var field: texture_2d<f32>;
@group(1) @binding(2) var bilinear: sampler;

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, quad: Quad) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((vertex == 1u) || (vertex == 4u) || (vertex == 5u)),
                           f32((vertex == 2u) || (vertex == 3u) || (vertex == 5u)));
    return to_clip(mix(quad.min, quad.max, corner));
}

// A 32-bit integer hash with good avalanche (Chris Wellons' "lowbias32").
fn mix32(v: u32) -> u32 {
    var x = v;
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    x ^= x >> 16u;
    return x;
}

fn lattice(p: vec2<i32>) -> f32 {
    let h = mix32(bitcast<u32>(p.x) ^ mix32(bitcast<u32>(p.y) ^ lic.seed));
    return f32(h >> 8u) / 16777215.0;
}

// Value noise at figure pixel `px`: the hashed lattice values, bilinear between lattice points.
fn noise(px: vec2<f32>) -> f32 {
    let g = px / lic.grain;
    let i = vec2<i32>(floor(g));
    let f = g - floor(g);
    let a = mix(lattice(i), lattice(i + vec2<i32>(1, 0)), f.x);
    let b = mix(lattice(i + vec2<i32>(0, 1)), lattice(i + vec2<i32>(1, 1)), f.x);
    return mix(a, b, f.y);
}

// The field's texel (direction, weight) under figure pixel `px`.
fn field_at(px: vec2<f32>) -> vec4<f32> {
    let uv = (px - lic.rect_min) / lic.rect_size;
    return textureSampleLevel(field, bilinear, vec2<f32>(uv.x, 1.0 - uv.y), 0.0);
}

// The unit direction in pixels at `px`, zero where the field has none or where `px` lies
// inside a body: a streak ends at a wall, as a streamline does.
fn pixel_direction(px: vec2<f32>) -> vec2<f32> {
    let texel = field_at(px);
    let d = texel.xy * vec2<f32>(lic.px_per_world.x, -lic.px_per_world.y);
    let n = length(d);
    return select(vec2<f32>(0.0), d / n, n > 1e-6 && texel.w >= 0.5);
}

// Noise summed along the streamline from `start` in direction `sense` (+1 or -1), each sample
// weighted by a Hann window over the streak, as (weighted sum, total weight).
fn half_streak(start: vec2<f32>, sense: f32) -> vec2<f32> {
    var p = start;
    var acc = vec2<f32>(0.0);
    let lo = lic.rect_min;
    let hi = lic.rect_min + lic.rect_size;
    for (var k = 1u; k <= lic.steps; k++) {
        let d = pixel_direction(p);
        if all(d == vec2<f32>(0.0)) {
            break;
        }
        p = p + sense * lic.step * d;
        if any(p < lo) || any(p > hi) {
            break;
        }
        let w = 0.5 + 0.5 * cos(3.14159265 * f32(k) / f32(lic.steps + 1u));
        acc += vec2<f32>(w * noise(p), w);
    }
    return acc;
}

// The LIC value at the fragment, 0..1, pulled to mid-grey where the field's weight is low.
fn lic_value(frag: vec4<f32>) -> f32 {
    let px = frag.xy + viewport.origin;
    let forward = half_streak(px, 1.0);
    let backward = half_streak(px, -1.0);
    let total = forward + backward + vec2<f32>(noise(px), 1.0);
    let mean = total.x / total.y;
    let stretched = clamp(0.5 + (mean - 0.5) * lic.contrast, 0.0, 1.0);
    return mix(0.5, stretched, field_at(px).z);
}

// How much of the texture the fragment shows: none inside bodies.
fn coverage(frag: vec4<f32>) -> f32 {
    return field_at(frag.xy + viewport.origin).w;
}

// Over the heatmap: the colours below are multiplied by this (the pipeline blends by the
// destination colour), darkening them along the streaks; by 1 (no change) inside bodies.
fn tint(frag: vec4<f32>) -> vec4<f32> {
    let f = mix(1.0, 0.42 + 0.58 * lic_value(frag), coverage(frag));
    return output(vec4<f32>(f, f, f, 1.0));
}

// Alone: the texture in grey, clear inside bodies.
fn grey(frag: vec4<f32>) -> vec4<f32> {
    let g = 0.12 + 0.82 * lic_value(frag);
    return output(vec4<f32>(g, g, g, coverage(frag)));
}

@fragment
fn fs_tint(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return tint(frag);
}

@fragment
fn fs_grey(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return grey(frag);
}

// An animation keeps its texture from frame to frame (crates/vortex-apf-render/src/lic_kept.rs):
// fs_tint_kept or fs_grey_kept draws into a figure-sized texture where the field changed, and
// every frame composites that texture with fs_kept, blended as fs_tint or fs_grey blends. The
// texels hold the bits of what those two output (a 32-bit integer texture: every adapter
// renders to one, not every one to 32-bit floats), so a frame gets the pixels it would get from
// them directly.
@group(1) @binding(3) var kept: texture_2d<u32>;

@fragment
fn fs_tint_kept(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<u32> {
    return bitcast<vec4<u32>>(tint(frag));
}

@fragment
fn fs_grey_kept(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<u32> {
    return bitcast<vec4<u32>>(grey(frag));
}

@fragment
fn fs_kept(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return bitcast<vec4<f32>>(textureLoad(kept, vec2<i32>(frag.xy + viewport.origin), 0));
}
