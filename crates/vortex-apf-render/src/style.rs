//! What a figure looks like, independent of what it shows: colormaps, value scales, colour
//! limits, and which layers are drawn.

use std::fmt;
use std::str::FromStr;

use super::RenderError;

/// Straight-alpha sRGB colour, each channel in 0..=1.
pub type Rgba = [f32; 4];

/// A colour from 8-bit sRGB channels, opaque.
pub const fn rgb8(r: u8, g: u8, b: u8) -> Rgba {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0]
}

/// Perceptually uniform maps from published tables (the `colorous` crate), plus one diverging map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colormap {
    #[default]
    Viridis,
    Magma,
    Inferno,
    Plasma,
    Cividis,
    /// ColorBrewer RdBu reversed: blue for low values, white in the middle, red for high.
    BlueRed,
}

impl Colormap {
    pub const ALL: [Colormap; 6] = [
        Colormap::Viridis,
        Colormap::Magma,
        Colormap::Inferno,
        Colormap::Plasma,
        Colormap::Cividis,
        Colormap::BlueRed,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Colormap::Viridis => "viridis",
            Colormap::Magma => "magma",
            Colormap::Inferno => "inferno",
            Colormap::Plasma => "plasma",
            Colormap::Cividis => "cividis",
            Colormap::BlueRed => "bluered",
        }
    }

    /// A diverging map is centred: its limits are made symmetric about zero when they straddle it.
    pub fn is_diverging(self) -> bool {
        self == Colormap::BlueRed
    }

    /// The map at `t` in 0..=1 (clamped).
    pub fn eval(self, t: f64) -> Rgba {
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

    /// `n` evenly spaced samples as RGBA8, the lookup table the heatmap shader interpolates.
    pub fn table(self, n: usize) -> Vec<[u8; 4]> {
        (0..n)
            .map(|i| {
                let c = self.eval(i as f64 / (n - 1).max(1) as f64);
                [to_u8(c[0]), to_u8(c[1]), to_u8(c[2]), 255]
            })
            .collect()
    }

    /// Dark or light: what colour lines drawn over this map should be to stay visible.
    pub fn overlay_ink(self) -> Rgba {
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

/// How values map to colour positions before the limits are applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    #[default]
    Linear,
    /// log10; values at or below zero take the lowest colour.
    Log,
    /// asinh(v / w): linear within ±w of zero, logarithmic beyond, defined for every sign.
    Asinh,
}

impl Scale {
    pub const ALL: [Scale; 3] = [Scale::Linear, Scale::Log, Scale::Asinh];

    pub fn name(self) -> &'static str {
        match self {
            Scale::Linear => "linear",
            Scale::Log => "log",
            Scale::Asinh => "asinh",
        }
    }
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

/// Where the colormap's ends sit, in raw (unscaled) values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limits {
    /// Percentiles of the finite values (0..=100): a few extreme cells, such as the potential's
    /// spikes at obstacles, then saturate instead of squeezing everything else into one colour.
    Percentiles {
        low: f64,
        high: f64,
    },
    Values {
        min: f64,
        max: f64,
    },
}

impl Default for Limits {
    fn default() -> Limits {
        Limits::Percentiles {
            low: 1.0,
            high: 99.0,
        }
    }
}

impl FromStr for Limits {
    type Err = RenderError;

    /// `p1,p99` (percentiles) or `0,5000` (values).
    fn from_str(s: &str) -> Result<Limits, RenderError> {
        let bad = || {
            RenderError::BadInput(format!(
                "limits `{s}`: expected two percentiles like `p1,p99` or two values like `0,5000`"
            ))
        };
        let (a, b) = s.split_once(',').ok_or_else(bad)?;
        let (a, b) = (a.trim(), b.trim());
        let limits = match (a.strip_prefix('p'), b.strip_prefix('p')) {
            (Some(a), Some(b)) => {
                let (low, high) = (
                    a.parse::<f64>().map_err(|_| bad())?,
                    b.parse::<f64>().map_err(|_| bad())?,
                );
                if !(0.0..=100.0).contains(&low) || !(0.0..=100.0).contains(&high) || low >= high {
                    return Err(bad());
                }
                Limits::Percentiles { low, high }
            }
            (None, None) => {
                let (min, max) = (
                    a.parse::<f64>().map_err(|_| bad())?,
                    b.parse::<f64>().map_err(|_| bad())?,
                );
                if !min.is_finite() || !max.is_finite() || min >= max {
                    return Err(bad());
                }
                Limits::Values { min, max }
            }
            _ => return Err(bad()),
        };
        Ok(limits)
    }
}

/// Everything a field figure can draw, each switchable on its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Layer {
    Heatmap,
    Contours,
    Arrows,
    Streamlines,
    Obstacles,
    Endpoints,
    Paths,
    Markers,
    Axes,
    Colorbar,
    Title,
    Legend,
    /// Categorical cells over the plot (a map's occupancy), under the flow and the paths.
    Map,
    /// Line integral convolution: noise streaked along the force's direction, tinting the
    /// heatmap's colours (or in grey without them).
    Lic,
}

impl Layer {
    pub const ALL: [Layer; 14] = [
        Layer::Heatmap,
        Layer::Contours,
        Layer::Arrows,
        Layer::Streamlines,
        Layer::Obstacles,
        Layer::Endpoints,
        Layer::Paths,
        Layer::Markers,
        Layer::Axes,
        Layer::Colorbar,
        Layer::Title,
        Layer::Legend,
        Layer::Map,
        Layer::Lic,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Layer::Heatmap => "heatmap",
            Layer::Contours => "contours",
            Layer::Arrows => "arrows",
            Layer::Streamlines => "streamlines",
            Layer::Obstacles => "obstacles",
            Layer::Endpoints => "endpoints",
            Layer::Paths => "paths",
            Layer::Markers => "markers",
            Layer::Axes => "axes",
            Layer::Colorbar => "colorbar",
            Layer::Title => "title",
            Layer::Legend => "legend",
            Layer::Map => "map",
            Layer::Lic => "lic",
        }
    }

    fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

/// A set of layers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layers(u16);

impl Layers {
    pub const NONE: Layers = Layers(0);

    pub fn all() -> Layers {
        Layer::ALL.iter().fold(Layers::NONE, |s, &l| s.with(l))
    }

    pub fn contains(self, layer: Layer) -> bool {
        self.0 & layer.bit() != 0
    }

    pub fn with(self, layer: Layer) -> Layers {
        Layers(self.0 | layer.bit())
    }

    pub fn without(self, layer: Layer) -> Layers {
        Layers(self.0 & !layer.bit())
    }

    /// Parses `heatmap,contours,…` (exactly those) or `+streamlines,-arrows` (changes to the
    /// defaults). `all` and `none` are accepted as well.
    pub fn parse(text: &str) -> Result<Layers, RenderError> {
        Layers::parse_over(text, Layers::default())
    }

    /// [`Layers::parse`] with changes (`+lic,-axes`) made to `base` instead of the defaults:
    /// for a command whose own default set differs.
    pub fn parse_over(text: &str, base: Layers) -> Result<Layers, RenderError> {
        let items: Vec<&str> = text
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .collect();
        let relative = !items.is_empty() && items.iter().all(|s| s.starts_with(['+', '-']));
        let mut set = if relative { base } else { Layers::NONE };
        for item in items {
            let (add, name) = match item.strip_prefix('-') {
                Some(name) => (false, name),
                None => (true, item.strip_prefix('+').unwrap_or(item)),
            };
            let parsed = match name {
                "all" => Layers::all(),
                "none" => Layers::NONE,
                _ => Layers::NONE.with(parse_named(name, &Layer::ALL, Layer::name, "layer")?),
            };
            set = if add {
                Layers(set.0 | parsed.0)
            } else {
                Layers(set.0 & !parsed.0)
            };
        }
        Ok(set)
    }
}

impl Default for Layers {
    /// Everything except streamlines and the LIC texture: arrows already show the force's
    /// direction.
    fn default() -> Layers {
        Layers::all()
            .without(Layer::Streamlines)
            .without(Layer::Lic)
    }
}

impl fmt::Display for Layers {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = Layer::ALL
            .iter()
            .filter(|l| self.contains(**l))
            .map(|l| l.name())
            .collect();
        f.write_str(&names.join(","))
    }
}

impl FromStr for Colormap {
    type Err = RenderError;
    fn from_str(s: &str) -> Result<Colormap, RenderError> {
        parse_named(s, &Colormap::ALL, Colormap::name, "colormap")
    }
}

impl FromStr for Scale {
    type Err = RenderError;
    fn from_str(s: &str) -> Result<Scale, RenderError> {
        parse_named(s, &Scale::ALL, Scale::name, "scale")
    }
}

/// Finds `name` among `options`, or says which names exist.
fn parse_named<T: Copy>(
    name: &str,
    options: &[T],
    name_of: fn(T) -> &'static str,
    what: &str,
) -> Result<T, RenderError> {
    let wanted = name.trim().to_ascii_lowercase();
    options
        .iter()
        .copied()
        .find(|&o| name_of(o) == wanted)
        .ok_or_else(|| {
            let known: Vec<&str> = options.iter().map(|&o| name_of(o)).collect();
            RenderError::BadInput(format!(
                "unknown {what} `{name}` (expected one of: {})",
                known.join(", ")
            ))
        })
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
pub const SERIES_COLORS: [Rgba; 6] = [
    rgb8(0xe4, 0x1a, 0x1c),
    rgb8(0xff, 0x7f, 0x00),
    rgb8(0xf7, 0x81, 0xbf),
    rgb8(0x37, 0x7e, 0xb8),
    rgb8(0x98, 0x4e, 0xa3),
    rgb8(0xa6, 0x56, 0x28),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layers_parse_exact_and_relative() {
        let exact = Layers::parse("heatmap,contours").unwrap();
        assert!(exact.contains(Layer::Heatmap) && exact.contains(Layer::Contours));
        assert!(!exact.contains(Layer::Axes));
        let relative = Layers::parse("+streamlines,-arrows").unwrap();
        assert!(relative.contains(Layer::Streamlines) && relative.contains(Layer::Axes));
        assert!(!relative.contains(Layer::Arrows));
        let err = Layers::parse("heatmap,bogus").unwrap_err().to_string();
        assert!(
            err.contains("unknown layer `bogus`") && err.contains("streamlines"),
            "{err}"
        );
    }

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for c in Colormap::ALL {
            assert_eq!(c.name().parse::<Colormap>().unwrap(), c);
        }
        for s in Scale::ALL {
            assert_eq!(s.name().parse::<Scale>().unwrap(), s);
        }
        assert!(matches!(
            "jet".parse::<Colormap>(),
            Err(RenderError::BadInput(_))
        ));
        assert!(matches!(
            "sqrt".parse::<Scale>(),
            Err(RenderError::BadInput(_))
        ));
    }

    #[test]
    fn limits_parse() {
        assert_eq!(
            "p2,p98".parse::<Limits>().unwrap(),
            Limits::Percentiles {
                low: 2.0,
                high: 98.0
            }
        );
        assert_eq!(
            "0, 5e3".parse::<Limits>().unwrap(),
            Limits::Values {
                min: 0.0,
                max: 5000.0
            }
        );
        for bad in ["p2", "5,1", "p2,40", "p-1,p50", "a,b"] {
            assert!(bad.parse::<Limits>().is_err(), "{bad}");
        }
    }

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
    fn colormaps_come_from_the_published_tables() {
        // viridis starts at #440154 and ends at #fde725.
        assert_eq!(Colormap::Viridis.table(256)[0], [0x44, 0x01, 0x54, 255]);
        assert_eq!(Colormap::Viridis.table(256)[255], [0xfd, 0xe7, 0x25, 255]);
    }
}
