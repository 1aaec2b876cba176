// A picture of cells (a map's occupancy) over a rectangle of the figure, one texel per cell and
// no filtering: each pixel takes the texel its centre falls in, so neighbouring cells meet
// without a seam whatever the scale. The texel is found from the fragment's own position in the
// figure, not from an interpolated coordinate, so every tile of a figure picks the same texels.

struct Quad {
    // The part of the figure drawn: the picture's rectangle clipped to the plot.
    @location(0) min: vec2<f32>,
    @location(1) max: vec2<f32>,
    // Where the whole picture lies, figure pixels.
    @location(2) image_min: vec2<f32>,
    @location(3) image_size: vec2<f32>,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat, either) image_min: vec2<f32>,
    @location(1) @interpolate(flat, either) image_size: vec2<f32>,
}

// Straight-alpha sRGB texels, row 0 at the top.
@group(1) @binding(0) var picture: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, quad: Quad) -> Varyings {
    let corner = vec2<f32>(f32((vertex == 1u) || (vertex == 4u) || (vertex == 5u)),
                           f32((vertex == 2u) || (vertex == 3u) || (vertex == 5u)));
    var out: Varyings;
    out.clip = to_clip(mix(quad.min, quad.max, corner));
    out.image_min = quad.image_min;
    out.image_size = quad.image_size;
    return out;
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let px = in.clip.xy + viewport.origin;
    let size = vec2<i32>(textureDimensions(picture));
    let at = (px - in.image_min) / in.image_size * vec2<f32>(size);
    let texel = clamp(vec2<i32>(floor(at)), vec2<i32>(0), size - vec2<i32>(1));
    return output(textureLoad(picture, texel, 0));
}
