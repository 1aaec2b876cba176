//! Which part of the world the viewer shows, and how pointer motion moves it.
//!
//! The camera is a world rectangle drawn into the figure's plot rectangle; pixels map to world
//! units through that pair, so pan and zoom work whatever the window's layout.

use glam::DVec2;

use vortex_apf_model::scene::Bounds;
use vortex_apf_render::layout::{Rect, WorldToPixel};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The world rectangle shown in the plot area.
    pub view: Bounds,
}

/// Zoom limits relative to the scene, so the view can neither vanish nor lose the scene.
const MIN_ZOOM_SPAN: f64 = 1e-3;
const MAX_ZOOM_SPAN: f64 = 1e3;

impl Camera {
    pub fn fit(scene_bounds: Bounds) -> Camera {
        Camera { view: scene_bounds }
    }

    pub fn transform(&self, plot: Rect) -> WorldToPixel {
        WorldToPixel {
            world_min: self.view.min,
            world_max: self.view.max,
            rect: plot,
        }
    }

    /// The world position under pixel `px` (y down) of the plot rectangle.
    pub(crate) fn to_world(self, plot: Rect, px: DVec2) -> DVec2 {
        let t = DVec2::new(
            (px.x - plot.x as f64) / plot.w as f64,
            (plot.bottom() as f64 - px.y) / plot.h as f64,
        );
        self.view.min + t * self.view.size()
    }

    /// World units per pixel (the plot keeps equal axes, so one number serves both).
    pub(crate) fn units_per_pixel(&self, plot: Rect) -> f64 {
        self.view.size().x / plot.w as f64
    }

    /// Moves the view so the world follows a pointer dragged by `delta` pixels.
    pub(crate) fn pan(&mut self, plot: Rect, delta: DVec2) {
        let scale = self.view.size() / DVec2::new(plot.w as f64, plot.h as f64);
        let shift = DVec2::new(-delta.x * scale.x, delta.y * scale.y);
        self.view.min += shift;
        self.view.max += shift;
    }

    /// Zooms by `factor` (> 1 zooms in) keeping the world point under `cursor` in place.
    pub(crate) fn zoom_at(&mut self, plot: Rect, cursor: DVec2, factor: f64, scene_bounds: Bounds) {
        let anchor = self.to_world(plot, cursor);
        let scene_span = scene_bounds.size().max_element();
        let span = self.view.size().max_element() / factor;
        let clamped = span.clamp(MIN_ZOOM_SPAN * scene_span, MAX_ZOOM_SPAN * scene_span);
        let f = self.view.size().max_element() / clamped;
        self.view.min = anchor + (self.view.min - anchor) / f;
        self.view.max = anchor + (self.view.max - anchor) / f;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot() -> Rect {
        Rect {
            x: 50.0,
            y: 20.0,
            w: 400.0,
            h: 400.0,
        }
    }

    fn bounds() -> Bounds {
        Bounds {
            min: DVec2::ZERO,
            max: DVec2::splat(400.0),
        }
    }

    #[test]
    fn pixels_and_world_agree_with_the_renderer() {
        let cam = Camera::fit(bounds());
        let t = cam.transform(plot());
        for p in [DVec2::new(10.0, 20.0), DVec2::new(399.0, 1.0)] {
            let px = t.map(p);
            let back = cam.to_world(plot(), DVec2::new(px[0] as f64, px[1] as f64));
            assert!(back.distance(p) < 1e-3, "{p} -> {px:?} -> {back}");
        }
    }

    #[test]
    fn zoom_keeps_the_cursor_point_and_pan_follows_the_pointer() {
        let mut cam = Camera::fit(bounds());
        let cursor = DVec2::new(150.0, 300.0);
        let before = cam.to_world(plot(), cursor);
        cam.zoom_at(plot(), cursor, 2.0, bounds());
        assert!(cam.to_world(plot(), cursor).distance(before) < 1e-9);
        assert!((cam.view.size().x - 200.0).abs() < 1e-9);

        let grabbed = cam.to_world(plot(), cursor);
        cam.pan(plot(), DVec2::new(30.0, -10.0));
        let moved = cam.to_world(plot(), cursor + DVec2::new(30.0, -10.0));
        assert!(moved.distance(grabbed) < 1e-9);
    }
}
