//! How the figures are drawn: the settings every figure function of the set reads.

use vortex_apf_render::surface::{Clip, View};
use vortex_apf_render::{Layer, Layers, Scale, Style};

/// How the figures are drawn (the command line's settings).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureOptions {
    /// One panel's size in pixels; two-panel figures are twice as wide.
    pub size: (u32, u32),
    /// Field grid cells along the longer side, for the 2-D figures.
    pub grid: u32,
    /// Mesh cells along the longer side, for the 3-D surfaces.
    pub mesh: u32,
    pub view: View,
    /// Replaces every surface's own clip when set.
    pub clip: Option<Clip>,
    /// How the surfaces' heights follow the potential: linear or log.
    pub heights: Scale,
    /// The `flow` figure's LIC streak length in world units; `None` for one from the bounds.
    pub lic_length: Option<f64>,
}

impl Default for FigureOptions {
    fn default() -> FigureOptions {
        FigureOptions {
            size: (1200, 900),
            grid: 512,
            mesh: 256,
            view: View::default(),
            clip: None,
            heights: Scale::Linear,
            lic_length: None,
        }
    }
}

/// The layers of a picture of the flow: the potential tinted by its LIC texture, which shows
/// the direction, with everything else but arrows and contours (which would only clutter it).
pub fn lic_layers() -> Layers {
    Layers::default()
        .with(Layer::Lic)
        .without(Layer::Arrows)
        .without(Layer::Contours)
}

impl FigureOptions {
    /// The style of the figures that show the flow (`flow`, `moving`), with these options'
    /// streak length.
    pub fn lic_style(&self) -> Style {
        Style {
            layers: lic_layers(),
            lic_length: self.lic_length,
            ..Style::default()
        }
    }
}
