//! What a figure looks like, independent of what it shows: the colours behind the model's
//! colormap names, the value scales' arithmetic, and the [`Style`] a figure is drawn with.
//!
//! The names themselves (colormaps, scales, limits, layers) and their parsing are the model's
//! ([`vortex_apf_model::look`]), so a scene's `[render]` table is checked when the scene is read;
//! they are re-exported here because a [`Style`] is made of them.

pub use vortex_apf_model::look::{Colormap, Layer, LayerList, Layers, Limits, Look, Scale};

use super::RenderError;

impl From<vortex_apf_model::look::LookError> for RenderError {
    /// A name that is not in its list is bad input, with the model's message unchanged.
    fn from(e: vortex_apf_model::look::LookError) -> RenderError {
        RenderError::BadInput(e.0)
    }
}

/// Straight-alpha sRGB colour, each channel in 0..=1.
pub type Rgba = [f32; 4];

/// A colour from 8-bit sRGB channels, opaque.
pub const fn rgb8(r: u8, g: u8, b: u8) -> Rgba {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0]
}

/// The colours behind a [`Colormap`]'s name: perceptually uniform maps from published tables
/// (the `colorous` crate), and ColorBrewer's RdBu reversed for the diverging `bluered`.
pub trait ColormapColors {
    /// A diverging map is centred: its limits are made symmetric about zero when they straddle it.
    fn is_diverging(&self) -> bool;
    /// The map at `t` in 0..=1 (clamped).
    fn eval(self, t: f64) -> Rgba;
    /// `n` evenly spaced samples as RGBA8, the lookup table the heatmap shader interpolates.
    fn table(self, n: usize) -> Vec<[u8; 4]>;
    /// Dark or light: what colour lines drawn over this map should be to stay visible.
    fn overlay_ink(self) -> Rgba;
}

impl ColormapColors for Colormap {
    fn is_diverging(&self) -> bool {
        *self == Colormap::BlueRed
    }

    fn eval(self, t: f64) -> Rgba {
        let t = t.clamp(0.0, 1.0);
        let c = match self {
            Colormap::Viridis => colorous::VIRIDIS.eval_continuous(t),
            Colormap::Magma => colorous::MAGMA.eval_continuous(t),
            Colormap::Inferno => colorous::INFERNO.eval_continuous(t),
            Colormap::Plasma => colorous::PLASMA.eval_continuous(t),
            Colormap::Cividis => colorous::CIVIDIS.eval_continuous(t),
            Colormap::BlueRed => colorous::RED_BLUE.eval_continuous(1.0 - t),
        };
        rgb8(c.r, c.g, c.b)
    }

    fn table(self, n: usize) -> Vec<[u8; 4]> {
        (0..n)
            .map(|i| {
                let c = self.eval(i as f64 / (n - 1).max(1) as f64);
                [to_u8(c[0]), to_u8(c[1]), to_u8(c[2]), 255]
            })
            .collect()
    }

    fn overlay_ink(self) -> Rgba {
        if self.is_diverging() {
            [0.1, 0.1, 0.1, 1.0]
        } else {
            [1.0, 1.0, 1.0, 1.0]
        }
    }
}

fn to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// A scale with the constants it needs, fixed once for a figure: `forward` maps a raw value to
/// the space colours and contours are spaced in, `inverse` maps back (for colorbar ticks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaleFn {
    pub scale: Scale,
    /// Log: the smallest positive value shown. Asinh: the half-width of the linear part.
    pub knee: f64,
}

impl ScaleFn {
    pub fn forward(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            Scale::Log => v.max(self.knee).log10(),
            Scale::Asinh => (v / self.knee).asinh(),
        }
    }

    pub fn inverse(&self, s: f64) -> f64 {
        match self.scale {
            Scale::Linear => s,
            Scale::Log => 10f64.powf(s),
            Scale::Asinh => s.sinh() * self.knee,
        }
    }
}

/// How a field figure looks.
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    pub layers: Layers,
    pub colormap: Colormap,
    pub scale: Scale,
    pub limits: Limits,
    /// Roughly how many contour levels span the colour range.
    pub contour_levels: u32,
    /// Arrows along the plot's longer side.
    pub arrow_count: u32,
    /// Length of the LIC layer's streaks in world units; `None` for a length from the bounds
    /// ([`default_lic_length`]).
    pub lic_length: Option<f64>,
}

impl Style {
    /// The default style with the keys `look` gives: a scene's `[render]` table, the command
    /// line's flags, or both merged ([`Look::or`]). Layer changes apply to the default layers.
    pub fn from_look(look: &Look) -> Style {
        let default = Style::default();
        Style {
            layers: look
                .layers
                .map_or(default.layers, |l| l.over(default.layers)),
            colormap: look.colormap.unwrap_or(default.colormap),
            scale: look.scale.unwrap_or(default.scale),
            limits: look.limits.unwrap_or(default.limits),
            ..default
        }
    }
}

/// The LIC streak length when none is asked for: a twelfth of the bounds' longer side, long
/// enough to show the flow's direction and short enough to follow its turns.
pub fn default_lic_length(bounds_size: glam::DVec2) -> f64 {
    bounds_size.max_element() / 12.0
}

impl Default for Style {
    fn default() -> Style {
        Style {
            layers: Layers::default(),
            colormap: Colormap::Viridis,
            scale: Scale::Log,
            limits: Limits::default(),
            contour_levels: 10,
            arrow_count: 20,
            lic_length: None,
        }
    }
}

/// Colours for overlaid lines (paths, chart series), chosen to stand out on every colormap.
pub const SERIES_COLORS: [Rgba; 12] = [
    rgb8(0xe4, 0x1a, 0x1c),
    rgb8(0xff, 0x7f, 0x00),
    rgb8(0xf7, 0x81, 0xbf),
    rgb8(0x37, 0x7e, 0xb8),
    rgb8(0x98, 0x4e, 0xa3),
    rgb8(0xa6, 0x56, 0x28),
    // Six more for charts of many variants (a study of every remedy), none repeating the first.
    rgb8(0x4d, 0xaf, 0x4a),
    rgb8(0x99, 0x99, 0x99),
    rgb8(0x1b, 0x9e, 0x77),
    rgb8(0xe6, 0xab, 0x02),
    rgb8(0x1f, 0x2f, 0x6b),
    rgb8(0x22, 0x22, 0x22),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_invert() {
        for f in [
            ScaleFn {
                scale: Scale::Linear,
                knee: 1.0,
            },
            ScaleFn {
                scale: Scale::Log,
                knee: 1e-3,
            },
            ScaleFn {
                scale: Scale::Asinh,
                knee: 7.0,
            },
        ] {
            for v in [0.5, 3.0, 1234.5] {
                assert!(
                    (f.inverse(f.forward(v)) - v).abs() < 1e-9 * v.max(1.0),
                    "{f:?} {v}"
                );
            }
        }
    }

    #[test]
    fn a_look_sets_only_the_keys_it_gives() {
        let look = Look {
            layers: Some("+streamlines,-arrows".parse().unwrap()),
            scale: Some(Scale::Asinh),
            ..Look::default()
        };
        let style = Style::from_look(&look);
        assert!(style.layers.contains(Layer::Streamlines) && !style.layers.contains(Layer::Arrows));
        assert!(style.layers.contains(Layer::Heatmap));
        assert_eq!(style.scale, Scale::Asinh);
        assert_eq!(
            Style {
                layers: Style::default().layers,
                scale: Style::default().scale,
                ..style
            },
            Style::default()
        );
        assert_eq!(Style::from_look(&Look::default()), Style::default());
    }

    #[test]
    fn colormaps_come_from_the_published_tables() {
        // viridis starts at #440154 and ends at #fde725.
        assert_eq!(Colormap::Viridis.table(256)[0], [0x44, 0x01, 0x54, 255]);
        assert_eq!(Colormap::Viridis.table(256)[255], [0xfd, 0xe7, 0x25, 255]);
    }
}
