// The scalar field as colour, with anti-aliased iso-contours, and the colorbar beside it.
// Values arrive already on the figure's scale and normalised to the colorbar (0 at its low end,
// 1 at its high end), in a half-float texture the sampler interpolates bilinearly between cell
// centres; the shader maps them through the colormap and draws the levels. A categorical map
// (raster) arrives as one RGBA8 texel per cell instead.

struct Heatmap {
    grid_size: vec2<f32>,
    low: f32,
    high: f32,
    contour_first: f32,
    contour_spacing: f32,
    contour_width: f32,
    _pad0: u32,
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
// Linear filtering, clamped to the edge: the edge cells' values extend to the plot's border.
@group(1) @binding(3) var bilinear: sampler;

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

// Grid coordinates of `uv`: x and y in cells from the grid's bottom-left corner.
fn grid_position(uv: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(uv.x, 1.0 - uv.y) * heat.grid_size;
}

// The normalised value at `uv`, bilinear between cell centres. The texture holds the window of
// cells from `window_origin` on; its row 0 is the grid's lower row.
fn sample_field(uv: vec2<f32>) -> f32 {
    let held = vec2<f32>(textureDimensions(values));
    let at = (grid_position(uv) - vec2<f32>(heat.window_origin)) / held;
    return textureSampleLevel(values, bilinear, at, 0.0).r;
}

// The colormap at t (clamped to 0..1), interpolated between its entries by the sampler.
fn lookup(t: f32) -> vec3<f32> {
    let n = f32(textureDimensions(colormap).x);
    let x = (clamp(t, 0.0, 1.0) * (n - 1.0) + 0.5) / n;
    return textureSampleLevel(colormap, bilinear, vec2<f32>(x, 0.5), 0.0).rgb;
}

// The colour of the cell under `uv`, with no interpolation.
fn raster_color(uv: vec2<f32>) -> vec4<f32> {
    let held = vec2<i32>(textureDimensions(values)) - vec2<i32>(1);
    let cell = clamp(vec2<i32>(floor(grid_position(uv))), vec2<i32>(0), vec2<i32>(heat.grid_size) - vec2<i32>(1));
    let texel = clamp(cell - heat.window_origin, vec2<i32>(0), held);
    return vec4<f32>(textureLoad(values, texel, 0).rgb, 1.0);
}

// The normalised value under the fragment: the field's, or the colorbar's (0 at its foot).
fn value_at(in: Varyings) -> f32 {
    if in.is_colorbar == 1u {
        return 1.0 - in.uv.y;
    }
    return sample_field(in.uv);
}

// Opacity of the contour lines at normalised value t. Called in uniform control flow, for the
// screen-space rate of change of the level index.
fn contour_ink(t: f32) -> f32 {
    let level = (mix(heat.low, heat.high, t) - heat.contour_first) / heat.contour_spacing;
    let rate = fwidth(level);
    // Distance in pixels to the nearest level line.
    let to_level = abs(fract(level + 0.5) - 0.5) / max(rate, 1e-6);
    var ink = clamp(0.5 * heat.contour_width + 0.5 - to_level, 0.0, 1.0);
    // Where levels crowd closer than ~3 pixels (the potential's spikes) they fade out instead of
    // merging into a blot.
    ink *= clamp(1.5 - 3.0 * rate, 0.0, 1.0);
    // Only the levels the colorbar shows: beyond its ends the colours saturate, and the levels
    // there (the spikes' flanks, the goal's bowl on a log scale) would only crowd.
    ink *= f32(t >= 0.0 && t <= 1.0);
    return heat.contour_color.a * ink;
}

// One entry point per combination of layers, so that a software rasteriser runs only the code
// the figure needs.

@fragment
fn fs_fill(in: Varyings) -> @location(0) vec4<f32> {
    return output(vec4<f32>(lookup(value_at(in)), 1.0));
}

@fragment
fn fs_fill_contours(in: Varyings) -> @location(0) vec4<f32> {
    let t = value_at(in);
    let ink = contour_ink(t);
    return output(vec4<f32>(mix(lookup(t), heat.contour_color.rgb, ink), 1.0));
}

@fragment
fn fs_contours(in: Varyings) -> @location(0) vec4<f32> {
    let ink = contour_ink(value_at(in));
    return output(vec4<f32>(heat.contour_color.rgb, ink));
}

@fragment
fn fs_raster(in: Varyings) -> @location(0) vec4<f32> {
    return output(raster_color(in.uv));
}
