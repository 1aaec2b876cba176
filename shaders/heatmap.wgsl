// The scalar field as colour, with anti-aliased iso-contours, and the colorbar beside it.
// Values arrive already on the figure's scale (linear, log, asinh): the shader only interpolates
// them bilinearly between cell centres, maps them through the colormap and draws the levels.

struct Heatmap {
    grid_size: vec2<f32>,
    low: f32,
    high: f32,
    contour_first: f32,
    contour_spacing: f32,
    contour_width: f32,
    // bit 0: fill with colours; bit 1: draw contours; bit 2: the values are packed colours.
    flags: u32,
    contour_color: vec4<f32>,
    // The grid cell held in texel (0, 0): `values` may hold only the cells one tile shows.
    window_origin: vec2<i32>,
    _pad: vec2<u32>,
}

struct Quad {
    @location(0) min: vec2<f32>,
    @location(1) max: vec2<f32>,
    @location(2) is_colorbar: u32,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    // 0..1 across the quad, v = 0 at its top.
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat, either) is_colorbar: u32,
}

@group(1) @binding(0) var<uniform> heat: Heatmap;
@group(1) @binding(1) var values: texture_2d<f32>;
@group(1) @binding(2) var colormap: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, quad: Quad) -> Varyings {
    let corner = vec2<f32>(f32((vertex == 1u) || (vertex == 4u) || (vertex == 5u)),
                           f32((vertex == 2u) || (vertex == 3u) || (vertex == 5u)));
    var out: Varyings;
    out.clip = to_clip(mix(quad.min, quad.max, corner));
    out.uv = corner;
    out.is_colorbar = quad.is_colorbar;
    return out;
}

// The texel holding grid cell `cell` (clamped to the grid, then to the window it holds).
fn texel(cell: vec2<i32>) -> vec2<i32> {
    let held = vec2<i32>(textureDimensions(values)) - vec2<i32>(1);
    let inside = clamp(cell, vec2<i32>(0), vec2<i32>(heat.grid_size) - vec2<i32>(1));
    return clamp(inside - heat.window_origin, vec2<i32>(0), held);
}

// Bilinear between cell centres; row 0 of the grid is the bottom of the quad (world ymin).
fn sample_field(uv: vec2<f32>) -> f32 {
    let g = vec2<f32>(uv.x, 1.0 - uv.y) * heat.grid_size - vec2<f32>(0.5);
    let base = vec2<i32>(floor(g));
    let f = g - floor(g);
    let i0 = texel(base);
    let i1 = texel(base + vec2<i32>(1));
    let a = textureLoad(values, vec2<i32>(i0.x, i0.y), 0).r;
    let b = textureLoad(values, vec2<i32>(i1.x, i0.y), 0).r;
    let c = textureLoad(values, vec2<i32>(i0.x, i1.y), 0).r;
    let d = textureLoad(values, vec2<i32>(i1.x, i1.y), 0).r;
    return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}

fn lookup(t: f32) -> vec3<f32> {
    let n = f32(textureDimensions(colormap).x);
    let x = clamp(t, 0.0, 1.0) * (n - 1.0);
    let i = u32(floor(x));
    let j = min(i + 1u, u32(n) - 1u);
    let a = textureLoad(colormap, vec2<u32>(i, 0u), 0).rgb;
    let b = textureLoad(colormap, vec2<u32>(j, 0u), 0).rgb;
    return mix(a, b, x - floor(x));
}

// The colour packed as r·65536 + g·256 + b in the cell under `uv`, with no interpolation.
fn raster_color(uv: vec2<f32>) -> vec4<f32> {
    let cell = vec2<i32>(floor(vec2<f32>(uv.x, 1.0 - uv.y) * heat.grid_size));
    let packed = u32(textureLoad(values, texel(cell), 0).r);
    let rgb = vec3<f32>(f32((packed >> 16u) & 255u), f32((packed >> 8u) & 255u), f32(packed & 255u)) / 255.0;
    return vec4<f32>(rgb, 1.0);
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    if (heat.flags & 4u) != 0u {
        return output(raster_color(in.uv));
    }
    var s: f32;
    if in.is_colorbar == 1u {
        s = mix(heat.high, heat.low, in.uv.y);
    } else {
        s = sample_field(in.uv);
    }
    // Level index and its screen-space rate of change, in uniform control flow.
    let level = (s - heat.contour_first) / heat.contour_spacing;
    let rate = fwidth(level);
    let t = (s - heat.low) / (heat.high - heat.low);
    var color = vec4<f32>(0.0);
    if (heat.flags & 1u) != 0u {
        color = vec4<f32>(lookup(t), 1.0);
    }
    if (heat.flags & 2u) != 0u {
        // Distance in pixels to the nearest level line.
        let to_level = abs(fract(level + 0.5) - 0.5) / max(rate, 1e-6);
        var ink = clamp(0.5 * heat.contour_width + 0.5 - to_level, 0.0, 1.0);
        // Where levels crowd closer than ~3 pixels (the potential's spikes) they fade out
        // instead of merging into a blot.
        ink *= clamp(1.5 - 3.0 * rate, 0.0, 1.0);
        // Only the levels the colorbar shows: beyond its ends the colours saturate, and the
        // levels there (the spikes' flanks, the goal's bowl on a log scale) would only crowd.
        ink *= f32(s >= heat.low && s <= heat.high);
        let line = vec4<f32>(heat.contour_color.rgb, heat.contour_color.a * ink);
        let a = line.a + color.a * (1.0 - line.a);
        if a > 0.0 {
            color = vec4<f32>((line.rgb * line.a + color.rgb * color.a * (1.0 - line.a)) / a, a);
        }
    }
    return output(color);
}
