//! The interactive viewer without its window: state, editing, camera, input and the composition
//! of a frame, shared by the desktop window (the app's `window` module, winit) and the web page
//! (`web/`), and testable with neither.
//!
//! Beside the viewer proper: [`overlays`] turns scenes, plans and basin maps into draw lists, and
//! [`watch`] follows a scene file on disk. It depends on the model, GPU and render crates; no
//! winit, no file dialogs, no terminal.
//! A swarm scene is played by [`swarm::SwarmView`].
//! Main types: [`state::ViewerState`], [`input::Input`], [`camera::Camera`].

pub mod camera;
pub mod clock;
pub mod crowd;
#[cfg(test)]
mod crowd_tests;
pub mod edit;
pub mod frame;
pub mod input;
pub mod overlays;
pub mod script;
pub mod state;
pub mod swarm;
#[cfg(test)]
mod test_plot;
pub mod watch;
