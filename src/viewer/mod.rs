//! The interactive viewer: state and input handling (testable without a window) and, in
//! [`app`], the winit window that shows it.

#[cfg(feature = "native")]
pub mod app;
pub mod camera;
pub mod edit;
pub mod frame;
pub mod input;
pub mod script;
pub mod state;
pub mod watch;
