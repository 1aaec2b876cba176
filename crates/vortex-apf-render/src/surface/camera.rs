//! Where the camera looks from, and the one transform from box space to figure pixels: a
//! perspective view of the box, then scaled and moved so the box's outline fills a rectangle of
//! the figure.

use glam::camera::rh::{proj, view};
use glam::{Mat4, Vec3, Vec4};

use super::super::layout::Rect;
use super::super::RenderError;

/// The viewing direction, in degrees: azimuth counter-clockwise from the +x axis (seen from
/// above), elevation above the x–y plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    pub azimuth: f64,
    pub elevation: f64,
}

impl Default for View {
    /// From the front right and above, the common default of 3-D plotting tools.
    fn default() -> View {
        View {
            azimuth: -60.0,
            elevation: 30.0,
        }
    }
}

impl View {
    /// Refuses angles the camera cannot take: looking up from below the floor or straight down
    /// (where "up" on the picture is undefined).
    pub fn checked(azimuth: f64, elevation: f64) -> Result<View, RenderError> {
        if !azimuth.is_finite() {
            return Err(RenderError::BadInput(format!(
                "azimuth {azimuth}: expected a finite angle in degrees"
            )));
        }
        if !(1.0..=89.0).contains(&elevation) {
            return Err(RenderError::BadInput(format!(
                "elevation {elevation}: expected degrees between 1 and 89"
            )));
        }
        Ok(View { azimuth, elevation })
    }

    /// Unit vector from the box's centre towards the camera.
    pub(crate) fn towards_camera(&self) -> Vec3 {
        let (az, el) = (
            self.azimuth.to_radians() as f32,
            self.elevation.to_radians() as f32,
        );
        Vec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin())
    }
}

/// Vertical field of view: narrow enough that the box is not distorted much, wide enough that
/// near edges still look nearer.
const FOV_Y_DEGREES: f32 = 28.0;
/// Camera distance from the box centre, in units of the box's half diagonal.
const DISTANCE: f32 = 4.0;

/// Box space to figure pixels (and to the figure's clip space, for the GPU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Box space to figure clip space.
    pub to_clip: Mat4,
    /// Figure clip space to figure pixels (y down).
    clip_to_px: Mat4,
    /// Where the camera is, in box space.
    pub eye: Vec3,
}

impl Projection {
    /// A perspective view of the box `[-half.x, half.x] × [-half.y, half.y] × [0, 2·half.z]`
    /// from `view`, fitted so the projected box fills `target` (figure pixels) as far as its
    /// shape allows, centred in it.
    pub fn fit(view: &View, half: Vec3, target: Rect, figure: [u32; 2]) -> Projection {
        let centre = Vec3::new(0.0, 0.0, half.z);
        let radius = half.length();
        let eye = centre + view.towards_camera() * DISTANCE * radius;
        let aspect = figure[0] as f32 / figure[1] as f32;
        // WebGPU's clip space is DirectX's: depth 0..1, y up.
        let camera = proj::directx::perspective(
            FOV_Y_DEGREES.to_radians(),
            aspect,
            (DISTANCE - 1.5) * radius,
            (DISTANCE + 1.5) * radius,
        ) * view::look_at_mat4(eye, centre, Vec3::Z);
        let clip_to_px = clip_to_pixels(figure);

        // The corners' outline on the figure before fitting.
        let corners = box_corners(half).map(|c| project(clip_to_px * camera, c));
        let (mut min, mut max) = ([f32::MAX; 2], [f32::MIN; 2]);
        for p in corners {
            for k in 0..2 {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        let scale = (target.w / (max[0] - min[0])).min(target.h / (max[1] - min[1]));
        let from = [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])];
        let to = [target.x + 0.5 * target.w, target.y + 0.5 * target.h];
        // In pixels: p' = scale·(p − from) + to, applied to homogeneous coordinates.
        let fit = Mat4::from_cols(
            Vec4::new(scale, 0.0, 0.0, 0.0),
            Vec4::new(0.0, scale, 0.0, 0.0),
            Vec4::Z,
            Vec4::new(to[0] - scale * from[0], to[1] - scale * from[1], 0.0, 1.0),
        );
        let to_clip = clip_to_px.inverse() * fit * clip_to_px * camera;
        Projection {
            to_clip,
            clip_to_px,
            eye,
        }
    }

    /// A box-space point in figure pixels.
    pub fn to_px(&self, p: Vec3) -> [f32; 2] {
        project(self.clip_to_px * self.to_clip, p)
    }
}

/// Figure clip space to pixels: x from −1..1 to 0..W, y from 1..−1 to 0..H.
fn clip_to_pixels(figure: [u32; 2]) -> Mat4 {
    let [w, h] = figure.map(|v| v as f32);
    Mat4::from_cols(
        Vec4::new(0.5 * w, 0.0, 0.0, 0.0),
        Vec4::new(0.0, -0.5 * h, 0.0, 0.0),
        Vec4::Z,
        Vec4::new(0.5 * w, 0.5 * h, 0.0, 1.0),
    )
}

fn project(m: Mat4, p: Vec3) -> [f32; 2] {
    let c = m * p.extend(1.0);
    [c.x / c.w, c.y / c.w]
}

fn box_corners(half: Vec3) -> [Vec3; 8] {
    let mut corners = [Vec3::ZERO; 8];
    for (k, c) in corners.iter_mut().enumerate() {
        *c = Vec3::new(
            if k & 1 == 0 { -half.x } else { half.x },
            if k & 2 == 0 { -half.y } else { half.y },
            if k & 4 == 0 { 0.0 } else { 2.0 * half.z },
        );
    }
    corners
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_box_fills_the_target() {
        let target = Rect {
            x: 100.0,
            y: 50.0,
            w: 600.0,
            h: 400.0,
        };
        let half = Vec3::new(1.0, 1.0, 0.6);
        let p = Projection::fit(&View::default(), half, target, [800, 500]);
        let corners = box_corners(half).map(|c| p.to_px(c));
        let inside = |q: &[f32; 2]| {
            q[0] >= target.x - 0.01
                && q[0] <= target.right() + 0.01
                && q[1] >= target.y - 0.01
                && q[1] <= target.bottom() + 0.01
        };
        assert!(corners.iter().all(inside), "{corners:?}");
        // Touches two opposite sides of the target.
        let xs = corners.map(|c| c[0]);
        let ys = corners.map(|c| c[1]);
        let spread_x = xs.iter().cloned().fold(f32::MIN, f32::max)
            - xs.iter().cloned().fold(f32::MAX, f32::min);
        let spread_y = ys.iter().cloned().fold(f32::MIN, f32::max)
            - ys.iter().cloned().fold(f32::MAX, f32::min);
        assert!(
            (spread_x - target.w).abs() < 0.1 || (spread_y - target.h).abs() < 0.1,
            "{spread_x} {spread_y}"
        );
        // The top of the box is above its floor on the picture.
        assert!(p.to_px(Vec3::new(0.0, 0.0, 1.2))[1] < p.to_px(Vec3::ZERO)[1]);
    }

    #[test]
    fn angles_are_checked() {
        assert!(View::checked(-60.0, 30.0).is_ok());
        assert!(View::checked(10.0, 0.0).unwrap_err().is_bad_input());
        assert!(View::checked(10.0, 90.0).is_err());
        assert!(View::checked(f64::NAN, 30.0).is_err());
    }
}
