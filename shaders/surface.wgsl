// 3-D surfaces: a lit, colour-mapped height-field mesh (also the flat panes behind it) and
// depth-tested lines a fixed number of pixels wide (grid lines, box edges, paths on the surface).
// Positions are in "box space": x and y span the plot's world bounds scaled into [-1, 1], z is
// the scaled height. Colours are sRGB values, stored as they are (the target is Rgba8Unorm).

struct Camera {
    // Box space to this tile's clip space.
    to_clip: mat4x4<f32>,
    // Towards the light, in box space (xyz), and the share of ambient light (w).
    light: vec4<f32>,
    // The tile's size in pixels.
    tile_size: vec2<f32>,
    _pad: vec2<f32>,
}

@group(0) @binding(0) var<uniform> camera: Camera;

struct MeshVertex {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // 1 shades the colour by the light, 0 keeps it flat (the panes).
    @location(2) lit: f32,
    @location(3) color: vec4<f32>,
}

struct MeshVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) lit: f32,
    @location(2) color: vec4<f32>,
}

@vertex
fn vs_mesh(v: MeshVertex) -> MeshVaryings {
    var out: MeshVaryings;
    out.clip = camera.to_clip * vec4<f32>(v.position, 1.0);
    out.normal = v.normal;
    out.lit = v.lit;
    out.color = v.color;
    return out;
}

@fragment
fn fs_mesh(in: MeshVaryings) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    // Two-sided, so a wall seen from behind is not black.
    let diffuse = abs(dot(n, camera.light.xyz));
    let shade = mix(1.0, camera.light.w + (1.0 - camera.light.w) * diffuse, in.lit);
    return vec4<f32>(in.color.rgb * shade, 1.0);
}

struct Line {
    @location(0) p0: vec3<f32>,
    @location(1) p1: vec3<f32>,
    @location(2) color: vec4<f32>,
    // Width in pixels (x); how far towards the camera the line is pulled, in depth units (y),
    // so that it wins against the surface or pane it lies on.
    @location(3) width_lift: vec2<f32>,
}

struct LineVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat, either) color: vec4<f32>,
}

@vertex
fn vs_line(@builtin(vertex_index) vertex: u32, line: Line) -> LineVaryings {
    // Two triangles: corner.x runs along the segment, corner.y across it.
    let corner = vec2<f32>(f32((vertex == 1u) || (vertex == 4u) || (vertex == 5u)),
                           f32((vertex == 2u) || (vertex == 3u) || (vertex == 5u)));
    let a = camera.to_clip * vec4<f32>(line.p0, 1.0);
    let b = camera.to_clip * vec4<f32>(line.p1, 1.0);
    let half_tile = 0.5 * camera.tile_size;
    let pa = a.xy / a.w * half_tile;
    let pb = b.xy / b.w * half_tile;
    let d = pb - pa;
    let length_px = length(d);
    var along = vec2<f32>(1.0, 0.0);
    if length_px > 1e-6 {
        along = d / length_px;
    }
    let across = vec2<f32>(-along.y, along.x);
    let half_width = 0.5 * line.width_lift.x;
    // Square ends half a width long, so consecutive segments of a polyline join without gaps.
    let offset_px = across * (2.0 * corner.y - 1.0) * half_width
        + along * (2.0 * corner.x - 1.0) * half_width;
    var clip = select(a, b, corner.x > 0.5);
    clip = vec4<f32>(clip.xy + offset_px / half_tile * clip.w, clip.z - line.width_lift.y * clip.w, clip.w);
    var out: LineVaryings;
    out.clip = clip;
    out.color = line.color;
    return out;
}

@fragment
fn fs_line(in: LineVaryings) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color.rgb, 1.0);
}
