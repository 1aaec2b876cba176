// Anti-aliased shapes, one instance each: segments, circles (discs and rings), triangles and
// rounded rectangles. Each instance draws a quad just big enough to hold it plus one pixel of
// fringe; the fragment stage turns a signed distance into coverage.

struct Shape {
    @location(0) p0: vec2<f32>,
    @location(1) p1: vec2<f32>,
    @location(2) p2: vec2<f32>,
    @location(3) size: vec2<f32>,
    @location(4) kind: u32,
    @location(5) flags: u32,
    @location(6) fill: vec4<f32>,
    @location(7) stroke: vec4<f32>,
}

// Kinds and flags, as src/render/draw_list.rs declares them (checked by shape_pass.rs's test).
const SEGMENT: u32 = 0u;
const CIRCLE: u32 = 1u;
const TRIANGLE: u32 = 2u;
const RECT: u32 = 3u;
const ROUND_CAPS: u32 = 1u;
// Pixels of fringe beyond each shape's edge, for the coverage ramp.
const FRINGE: f32 = 1.0;

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) px: vec2<f32>,
    @location(1) @interpolate(flat, either) p0: vec2<f32>,
    @location(2) @interpolate(flat, either) p1: vec2<f32>,
    @location(3) @interpolate(flat, either) p2: vec2<f32>,
    @location(4) @interpolate(flat, either) size: vec2<f32>,
    @location(5) @interpolate(flat, either) kind_flags: vec2<u32>,
    @location(6) @interpolate(flat, either) fill: vec4<f32>,
    @location(7) @interpolate(flat, either) stroke: vec4<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, shape: Shape) -> Varyings {
    // Two triangles: corners (0,0) (1,0) (0,1) (0,1) (1,0) (1,1).
    let corner = vec2<f32>(f32((vertex == 1u) || (vertex == 4u) || (vertex == 5u)),
                           f32((vertex == 2u) || (vertex == 3u) || (vertex == 5u)));
    var px: vec2<f32>;
    if shape.kind == SEGMENT {
        // An oriented box around the segment.
        let d = shape.p1 - shape.p0;
        let len = length(d);
        let u = select(vec2<f32>(1.0, 0.0), d / len, len > 1e-6);
        let v = vec2<f32>(-u.y, u.x);
        let grow = shape.size.x + FRINGE;
        let along = mix(-grow, len + grow, corner.x);
        let across = mix(-grow, grow, corner.y);
        px = shape.p0 + u * along + v * across;
    } else {
        var lo: vec2<f32>;
        var hi: vec2<f32>;
        if shape.kind == CIRCLE {
            let r = shape.size.x + 0.5 * shape.size.y;
            lo = shape.p0 - vec2<f32>(r);
            hi = shape.p0 + vec2<f32>(r);
        } else if shape.kind == TRIANGLE {
            lo = min(shape.p0, min(shape.p1, shape.p2));
            hi = max(shape.p0, max(shape.p1, shape.p2));
        } else {
            lo = shape.p0;
            hi = shape.p1;
        }
        px = mix(lo - vec2<f32>(FRINGE), hi + vec2<f32>(FRINGE), corner);
    }
    var out: Varyings;
    out.clip = to_clip(px);
    out.px = px;
    out.p0 = shape.p0;
    out.p1 = shape.p1;
    out.p2 = shape.p2;
    out.size = shape.size;
    out.kind_flags = vec2<u32>(shape.kind, shape.flags);
    out.fill = shape.fill;
    out.stroke = shape.stroke;
    return out;
}

// Coverage of a pixel whose centre is `d` pixels outside an edge (negative: inside).
fn coverage(d: f32) -> f32 {
    return clamp(0.5 - d, 0.0, 1.0);
}

// Signed distance from the line through a→b, along the normal (e.y, −e.x); the caller multiplies
// by the triangle's winding so that inside is negative.
fn edge_distance(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>) -> f32 {
    let e = b - a;
    let n = normalize(vec2<f32>(e.y, -e.x));
    return dot(p - a, n);
}

// "Over" for two straight-alpha colours.
fn over(top: vec4<f32>, bottom: vec4<f32>) -> vec4<f32> {
    let a = top.a + bottom.a * (1.0 - top.a);
    if a <= 0.0 {
        return vec4<f32>(0.0);
    }
    return vec4<f32>((top.rgb * top.a + bottom.rgb * bottom.a * (1.0 - top.a)) / a, a);
}

// One entry point per kind, each drawing a run of consecutive instances of that kind (see
// src/render/shape_pass.rs): a software rasteriser pays for every branch a shader holds, taken
// or not.

@fragment
fn fs_segment(in: Varyings) -> @location(0) vec4<f32> {
    let p = in.px;
    let d = in.p1 - in.p0;
    let len = length(d);
    let u = select(vec2<f32>(1.0, 0.0), d / len, len > 1e-6);
    let t = dot(p - in.p0, u);
    let across = abs(dot(p - in.p0, vec2<f32>(-u.y, u.x)));
    var dist: f32;
    if (in.kind_flags.y & ROUND_CAPS) != 0u {
        let closest = in.p0 + u * clamp(t, 0.0, len);
        dist = distance(p, closest) - in.size.x;
    } else {
        dist = max(across - in.size.x, max(-t, t - len));
    }
    return finish(vec4<f32>(in.fill.rgb, in.fill.a * coverage(dist)));
}

@fragment
fn fs_circle(in: Varyings) -> @location(0) vec4<f32> {
    let r = distance(in.px, in.p0);
    let body = vec4<f32>(in.fill.rgb, in.fill.a * coverage(r - in.size.x));
    let ring = vec4<f32>(in.stroke.rgb, in.stroke.a * coverage(abs(r - in.size.x) - 0.5 * in.size.y));
    return finish(select(body, over(ring, body), in.size.y > 0.0));
}

@fragment
fn fs_triangle(in: Varyings) -> @location(0) vec4<f32> {
    let p = in.px;
    let flags = in.kind_flags.y;
    // Orient the edges so that positive distance is outside, whichever way the corners run.
    let winding = sign((in.p1.x - in.p0.x) * (in.p2.y - in.p0.y) - (in.p1.y - in.p0.y) * (in.p2.x - in.p0.x));
    let d0 = winding * edge_distance(p, in.p0, in.p1);
    let d1 = winding * edge_distance(p, in.p1, in.p2);
    let d2 = winding * edge_distance(p, in.p2, in.p0);
    // An inner edge of a fan cuts hard at the pixel centre, so neighbours tile exactly.
    let c0 = select(f32(d0 <= 0.0), coverage(d0), (flags & 1u) != 0u);
    let c1 = select(f32(d1 <= 0.0), coverage(d1), (flags & 2u) != 0u);
    let c2 = select(f32(d2 <= 0.0), coverage(d2), (flags & 4u) != 0u);
    return finish(vec4<f32>(in.fill.rgb, in.fill.a * min(c0, min(c1, c2))));
}

@fragment
fn fs_rect(in: Varyings) -> @location(0) vec4<f32> {
    let center = 0.5 * (in.p0 + in.p1);
    let half = 0.5 * (in.p1 - in.p0);
    let radius = min(in.size.y, min(half.x, half.y));
    let q = abs(in.px - center) - half + vec2<f32>(radius);
    let dist = length(max(q, vec2<f32>(0.0))) + min(max(q.x, q.y), 0.0) - radius;
    let body = vec4<f32>(in.fill.rgb, in.fill.a * coverage(dist));
    let ring = vec4<f32>(in.stroke.rgb, in.stroke.a * coverage(abs(dist + 0.5 * in.size.x) - 0.5 * in.size.x));
    return finish(select(body, over(ring, body), in.size.x > 0.0));
}

// Fully transparent fragments write nothing.
fn finish(color: vec4<f32>) -> vec4<f32> {
    if color.a <= 0.0 {
        discard;
    }
    return output(color);
}
