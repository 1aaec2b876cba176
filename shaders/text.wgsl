// Glyphs: one quad per glyph, its coverage sampled from the frame's R8 atlas.

struct Glyph {
    @location(0) origin: vec2<f32>,
    @location(1) axis_x: vec2<f32>,
    @location(2) axis_y: vec2<f32>,
    @location(3) uv_min: vec2<f32>,
    @location(4) uv_max: vec2<f32>,
    @location(5) color: vec4<f32>,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat, either) color: vec4<f32>,
}

@group(1) @binding(0) var atlas: texture_2d<f32>;
@group(1) @binding(1) var atlas_sampler: sampler;

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, glyph: Glyph) -> Varyings {
    let corner = vec2<f32>(f32((vertex == 1u) || (vertex == 4u) || (vertex == 5u)),
                           f32((vertex == 2u) || (vertex == 3u) || (vertex == 5u)));
    var out: Varyings;
    out.clip = to_clip(glyph.origin + corner.x * glyph.axis_x + corner.y * glyph.axis_y);
    out.uv = mix(glyph.uv_min, glyph.uv_max, corner);
    out.color = glyph.color;
    return out;
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let c = textureSample(atlas, atlas_sampler, in.uv).r;
    return output(vec4<f32>(in.color.rgb, in.color.a * c));
}
