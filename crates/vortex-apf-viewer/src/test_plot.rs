//! The plot the viewer's tests draw into, shared so that every test maps pixels alike.

use vortex_apf_render::layout::Rect;

/// 400 pixels square at the window's corner.
pub(crate) fn plot() -> Rect {
    Rect {
        x: 0.0,
        y: 0.0,
        w: 400.0,
        h: 400.0,
    }
}
