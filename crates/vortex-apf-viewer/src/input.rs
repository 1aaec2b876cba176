//! Input the viewer reacts to, independent of winit: real window events and replayed scripts
//! are both turned into these, so scripted tests drive the same code as a person does.

use glam::DVec2;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Input {
    /// The pointer moved to this position, in window pixels (y down).
    CursorMoved(DVec2),
    /// The primary button went down or up; `modifier` is Ctrl or Shift held at the time.
    Button {
        pressed: bool,
        modifier: bool,
    },
    /// Wheel turned by this many lines (positive zooms in).
    Wheel(f64),
    /// A key with a printable character.
    Key(char),
    Delete,
    Escape,
}

/// What each key does, as the on-screen help shows it.
pub(crate) const KEYMAP: &[(&str, &str)] = &[
    (
        "drag",
        "move a start, a goal (any robot's) or an obstacle; empty space pans",
    ),
    ("wheel", "zoom about the cursor"),
    ("ctrl/shift+click, n", "add a point obstacle"),
    ("x, delete", "remove the obstacle under the cursor"),
    (
        "m",
        "next field mode (each the scene allows), for every robot",
    ),
    ("e", "next planner escape (none, random walk, guided)"),
    ("u", "robot: point or unicycle (the scene's [robot] limits)"),
    ("d", "next direction (cw, ccw, auto)"),
    ("c / s", "next colormap / scale"),
    (
        "h k a l o p",
        "heatmap, contours, arrows, streamlines, obstacles, paths",
    ),
    (
        "b",
        "basin map: outcome from every start (one robot's scenes)",
    ),
    ("r", "reset the view (and rewind the clock)"),
    (
        "space, [ ]",
        "play or pause a moving scene or a crowd; slower, faster",
    ),
    ("i / w", "save a screenshot / the scene (TOML)"),
    ("t", "show or hide the outcome box"),
    ("?", "this help"),
    ("q, esc", "quit"),
];
