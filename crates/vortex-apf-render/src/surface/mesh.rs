//! The height-field mesh (one vertex per grid cell centre, two triangles per square of four) and
//! polylines draped over it.

use glam::{DVec2, Vec3};

use super::super::style::{Colormap, ColormapColors, Rgba};
use super::pass::{LineInstance, MeshVertex};
use super::SurfaceBox;
use vortex_apf_model::grid::GridSpec;

/// The lit, colour-mapped mesh of `fractions` (0 floor .. 1 top, one per cell, row 0 = ymin).
pub(super) fn height_field(
    spec: &GridSpec,
    fractions: &[f32],
    sbox: &SurfaceBox,
    colormap: Colormap,
) -> (Vec<MeshVertex>, Vec<u32>) {
    let (w, h) = (spec.width as usize, spec.height as usize);
    let at =
        |i: usize, j: usize| sbox.point(spec.position(i as u32, j as u32), fractions[j * w + i]);
    let mut vertices = Vec::with_capacity(w * h);
    for j in 0..h {
        for i in 0..w {
            let p = at(i, j);
            // Central differences (one-sided at the border) of the box-space surface.
            let dx = at((i + 1).min(w - 1), j) - at(i.saturating_sub(1), j);
            let dy = at(i, (j + 1).min(h - 1)) - at(i, j.saturating_sub(1));
            let normal = dx.cross(dy).normalize_or(Vec3::Z);
            vertices.push(MeshVertex {
                position: p.to_array(),
                normal: normal.to_array(),
                lit: 1.0,
                color: colormap.eval(fractions[j * w + i] as f64),
            });
        }
    }
    let mut indices = Vec::with_capacity((w - 1) * (h - 1) * 6);
    for j in 0..h - 1 {
        for i in 0..w - 1 {
            let k = (j * w + i) as u32;
            let (right, up) = (k + 1, k + w as u32);
            indices.extend_from_slice(&[k, right, up + 1, k, up + 1, up]);
        }
    }
    (vertices, indices)
}

/// The surface's fraction at `p`, bilinear between cell centres like the mesh (clamped at the
/// border).
pub(super) fn sample(spec: &GridSpec, fractions: &[f32], p: DVec2) -> f32 {
    let g = (p - spec.bounds.min) / spec.cell_size() - DVec2::splat(0.5);
    let (w, h) = (spec.width as i64, spec.height as i64);
    let (gx, gy) = (
        g.x.clamp(0.0, (w - 1) as f64),
        g.y.clamp(0.0, (h - 1) as f64),
    );
    let (i0, j0) = (gx.floor() as i64, gy.floor() as i64);
    let (i1, j1) = ((i0 + 1).min(w - 1), (j0 + 1).min(h - 1));
    let (fx, fy) = ((gx - i0 as f64) as f32, (gy - j0 as f64) as f32);
    let at = |i: i64, j: i64| fractions[(j * w + i) as usize];
    let bottom = at(i0, j0) + (at(i1, j0) - at(i0, j0)) * fx;
    let top = at(i0, j1) + (at(i1, j1) - at(i0, j1)) * fx;
    bottom + (top - bottom) * fy
}

/// `points` (world x, y) on the surface, resampled every half cell so the line follows the
/// surface's folds, and lifted by `lift` (box units) so it is not buried in the mesh.
pub(super) fn drape(
    spec: &GridSpec,
    fractions: &[f32],
    sbox: &SurfaceBox,
    points: &[DVec2],
    lift: f32,
) -> Vec<Vec3> {
    let step = 0.5 * spec.cell_size().min_element();
    let mut resampled: Vec<DVec2> = Vec::new();
    for pair in points.windows(2) {
        let n = (pair[0].distance(pair[1]) / step).ceil().max(1.0) as usize;
        resampled.extend((0..n).map(|k| pair[0].lerp(pair[1], k as f64 / n as f64)));
    }
    resampled.extend(points.last());
    resampled
        .into_iter()
        .map(|p| sbox.point(p, sample(spec, fractions, p)) + Vec3::Z * lift)
        .collect()
}

/// A depth-tested segment `width` pixels wide, pulled `lift` depth units towards the camera.
pub(super) fn line(a: Vec3, b: Vec3, color: Rgba, width: f32, lift: f32) -> LineInstance {
    LineInstance {
        p0: a.to_array(),
        p1: b.to_array(),
        color,
        width_lift: [width, lift],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::scene::Bounds;

    #[test]
    fn samples_match_cell_centres_and_interpolate_between() {
        let bounds = Bounds {
            min: DVec2::ZERO,
            max: DVec2::new(4.0, 2.0),
        };
        let spec = GridSpec::new(bounds, 4, 2).unwrap();
        let fractions = [0.0, 0.2, 0.4, 0.6, 1.0, 1.0, 1.0, 1.0];
        assert_eq!(sample(&spec, &fractions, DVec2::new(1.5, 0.5)), 0.2);
        assert!((sample(&spec, &fractions, DVec2::new(1.0, 0.5)) - 0.1).abs() < 1e-6);
        assert!((sample(&spec, &fractions, DVec2::new(0.5, 1.0)) - 0.5).abs() < 1e-6);
        // Outside the centres, the border value.
        assert_eq!(sample(&spec, &fractions, DVec2::new(-3.0, 0.0)), 0.0);
    }
}
