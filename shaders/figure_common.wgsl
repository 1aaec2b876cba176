// Shared by the figure passes (heatmap, shapes, text); Rust prepends it to each of them.
// Positions are figure pixels, y down. A tile of the figure is drawn at a time: `origin` is the
// tile's top-left corner in figure pixels and `size` its size, so every pass tiles for free.

struct Viewport {
    origin: vec2<f32>,
    size: vec2<f32>,
    // 1 when the target stores sRGB-encoded colours itself (an *Srgb format): colours, which
    // are sRGB values throughout, are then decoded to linear before output.
    linear_output: u32,
    _pad0: u32,
    _pad1: vec2<u32>,
}

@group(0) @binding(0) var<uniform> viewport: Viewport;

fn to_clip(px: vec2<f32>) -> vec4<f32> {
    let n = (px - viewport.origin) / viewport.size;
    return vec4<f32>(n.x * 2.0 - 1.0, 1.0 - n.y * 2.0, 0.0, 1.0);
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

// Straight-alpha sRGB in, premultiplied out (the passes blend with PREMULTIPLIED_ALPHA).
fn output(color: vec4<f32>) -> vec4<f32> {
    var rgb = color.rgb;
    if viewport.linear_output == 1u {
        rgb = srgb_to_linear(rgb);
    }
    return vec4<f32>(rgb * color.a, color.a);
}
