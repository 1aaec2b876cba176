//! How a figure of a scene looks, by name: its colormap, value scale, colour limits and layers.
//!
//! These are small closed lists that two inputs spell the same way: a scene file's `[render]`
//! table and the command line's `--colormap`, `--scale`, `--limits` and `--layers`. The model
//! parses and checks them, so a scene is refused whole when it is read, with the key that is
//! wrong. What the names mean in pixels (a colormap's colours, a scale's arithmetic, where a
//! layer is drawn) belongs to the renderer, which is handed a [`Look`] already checked.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// A name or value that is not in its list: the one-line reason, saying what would be accepted.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct LookError(pub String);

/// Colormaps by name: perceptually uniform ones from published tables, and one diverging map.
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
}

impl FromStr for Colormap {
    type Err = LookError;
    fn from_str(s: &str) -> Result<Colormap, LookError> {
        parse_named(s, &Colormap::ALL, Colormap::name, "colormap")
    }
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

impl FromStr for Scale {
    type Err = LookError;
    fn from_str(s: &str) -> Result<Scale, LookError> {
        parse_named(s, &Scale::ALL, Scale::name, "scale")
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
    type Err = LookError;

    /// `p1,p99` (percentiles) or `0,5000` (values).
    fn from_str(s: &str) -> Result<Limits, LookError> {
        let bad = || {
            LookError(format!(
                "limits `{s}`: expected two percentiles like `p1,p99` or two values like `0,5000`"
            ))
        };
        let (a, b) = s.split_once(',').ok_or_else(bad)?;
        let (a, b) = (a.trim(), b.trim());
        let number = |t: &str| t.parse::<f64>().map_err(|_| bad());
        match (a.strip_prefix('p'), b.strip_prefix('p')) {
            (Some(a), Some(b)) => {
                let (low, high) = (number(a)?, number(b)?);
                let percent = 0.0..=100.0;
                if !percent.contains(&low) || !percent.contains(&high) || low >= high {
                    return Err(bad());
                }
                Ok(Limits::Percentiles { low, high })
            }
            (None, None) => {
                let (min, max) = (number(a)?, number(b)?);
                if !min.is_finite() || !max.is_finite() || min >= max {
                    return Err(bad());
                }
                Ok(Limits::Values { min, max })
            }
            _ => Err(bad()),
        }
    }
}

impl fmt::Display for Limits {
    /// The form [`Limits::from_str`] reads; f64's shortest form reads back to the same number.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limits::Percentiles { low, high } => write!(f, "p{low},p{high}"),
            Limits::Values { min, max } => write!(f, "{min},{max}"),
        }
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

    fn union(self, other: Layers) -> Layers {
        Layers(self.0 | other.0)
    }

    fn minus(self, other: Layers) -> Layers {
        Layers(self.0 & !other.0)
    }

    /// Parses `heatmap,contours,…` (exactly those) or `+streamlines,-arrows` (changes to the
    /// defaults). `all` and `none` are accepted as well.
    pub fn parse(text: &str) -> Result<Layers, LookError> {
        Layers::parse_over(text, Layers::default())
    }

    /// [`Layers::parse`] with changes (`+lic,-axes`) made to `base` instead of the defaults:
    /// for a command whose own default set differs.
    pub fn parse_over(text: &str, base: Layers) -> Result<Layers, LookError> {
        Ok(text.parse::<LayerList>()?.over(base))
    }

    fn names(self) -> impl Iterator<Item = &'static str> {
        Layer::ALL
            .into_iter()
            .filter(move |l| self.contains(*l))
            .map(Layer::name)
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
        f.write_str(&self.names().collect::<Vec<_>>().join(","))
    }
}

/// A `layers` value as written: exactly these layers, or changes to whatever set a figure
/// starts from. A scene keeps it in this form, so `+streamlines` in a file still means "the
/// command's own layers, and streamlines" and is written back as such.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayerList {
    Exactly(Layers),
    /// Layers switched on and off; the two sets never share a layer.
    Changes {
        on: Layers,
        off: Layers,
    },
}

impl LayerList {
    /// The layers drawn when a figure would draw `base` without this list.
    pub fn over(self, base: Layers) -> Layers {
        match self {
            LayerList::Exactly(set) => set,
            LayerList::Changes { on, off } => base.union(on).minus(off),
        }
    }
}

impl FromStr for LayerList {
    type Err = LookError;

    /// A list of names (`heatmap,contours`) or of changes (`+streamlines,-arrows`), both with
    /// `all` and `none`; a later item wins over an earlier one.
    fn from_str(text: &str) -> Result<LayerList, LookError> {
        let items: Vec<&str> = text
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .collect();
        let relative = !items.is_empty() && items.iter().all(|s| s.starts_with(['+', '-']));
        let (mut on, mut off) = (Layers::NONE, Layers::NONE);
        for item in items {
            let (add, name) = match item.strip_prefix('-') {
                Some(name) => (false, name),
                None => (true, item.strip_prefix('+').unwrap_or(item)),
            };
            let named = match name {
                "all" => Layers::all(),
                "none" => Layers::NONE,
                _ => Layers::NONE.with(parse_named(name, &Layer::ALL, Layer::name, "layer")?),
            };
            if add {
                (on, off) = (on.union(named), off.minus(named));
            } else {
                (on, off) = (on.minus(named), off.union(named));
            }
        }
        Ok(if relative {
            LayerList::Changes { on, off }
        } else {
            LayerList::Exactly(on)
        })
    }
}

impl fmt::Display for LayerList {
    /// The form [`LayerList::from_str`] reads back to the same list.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LayerList::Exactly(set) => set.fmt(f),
            // No changes at all still has to read back as changes, not as the empty set.
            LayerList::Changes { on, off } if *on == Layers::NONE && *off == Layers::NONE => {
                f.write_str("+none")
            }
            LayerList::Changes { on, off } => {
                let changes: Vec<String> = (on.names().map(|n| format!("+{n}")))
                    .chain(off.names().map(|n| format!("-{n}")))
                    .collect();
                f.write_str(&changes.join(","))
            }
        }
    }
}

/// Finds `name` among `options`, or says which names exist.
fn parse_named<T: Copy>(
    name: &str,
    options: &[T],
    name_of: fn(T) -> &'static str,
    what: &str,
) -> Result<T, LookError> {
    let wanted = name.trim().to_ascii_lowercase();
    options
        .iter()
        .copied()
        .find(|&o| name_of(o) == wanted)
        .ok_or_else(|| {
            let known: Vec<&str> = options.iter().map(|&o| name_of(o)).collect();
            LookError(format!(
                "unknown {what} `{name}` (expected one of: {})",
                known.join(", ")
            ))
        })
}

/// A look's keys as text, the way a scene file's `[render]` table or the command line's flags
/// write them; each key is optional.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LookText {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layers: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub colormap: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<String>,
}

/// A key of a [`LookText`] that does not parse: which one, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("key `{key}`: {error}")]
pub struct LookKeyError {
    /// `layers`, `colormap`, `scale` or `limits`.
    pub key: &'static str,
    pub error: LookError,
}

/// How figures look, checked: each key that was given, `None` where the renderer's default
/// (or another source, such as the command line) decides.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Look {
    pub layers: Option<LayerList>,
    pub colormap: Option<Colormap>,
    pub scale: Option<Scale>,
    pub limits: Option<Limits>,
}

impl Look {
    /// Parses every key that `text` gives, or names the first that is wrong.
    pub fn parse(text: &LookText) -> Result<Look, LookKeyError> {
        fn key<T: FromStr<Err = LookError>>(
            key: &'static str,
            value: &Option<String>,
        ) -> Result<Option<T>, LookKeyError> {
            value
                .as_deref()
                .map(str::parse)
                .transpose()
                .map_err(|error| LookKeyError { key, error })
        }
        Ok(Look {
            layers: key("layers", &text.layers)?,
            colormap: key("colormap", &text.colormap)?,
            scale: key("scale", &text.scale)?,
            limits: key("limits", &text.limits)?,
        })
    }

    /// The keys as text again, in the form [`Look::parse`] reads back to an equal look.
    pub(crate) fn to_text(self) -> LookText {
        LookText {
            layers: self.layers.map(|l| l.to_string()),
            colormap: self.colormap.map(|c| c.name().to_string()),
            scale: self.scale.map(|s| s.name().to_string()),
            limits: self.limits.map(|l| l.to_string()),
        }
    }

    /// This look's keys, and `base`'s where this one gives none: how the command line's flags
    /// win over a scene's `[render]` table key by key.
    pub fn or(&self, base: &Look) -> Look {
        Look {
            layers: self.layers.or(base.layers),
            colormap: self.colormap.or(base.colormap),
            scale: self.scale.or(base.scale),
            limits: self.limits.or(base.limits),
        }
    }
}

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
    fn a_later_layer_change_wins_over_an_earlier_one() {
        let base = Layers::default();
        assert!(!Layers::parse_over("+arrows,-arrows", base)
            .unwrap()
            .contains(Layer::Arrows));
        assert!(Layers::parse_over("-arrows,+arrows", base)
            .unwrap()
            .contains(Layer::Arrows));
        assert_eq!(
            Layers::parse_over("-all,+title", base).unwrap(),
            Layers::NONE.with(Layer::Title)
        );
        assert_eq!(Layers::parse_over("+none", base).unwrap(), base);
    }

    #[test]
    fn layer_lists_keep_their_form_when_written_back() {
        for text in [
            "+streamlines,-arrows",
            "heatmap,contours",
            "+lic",
            "-all",
            "+none",
            "",
        ] {
            let list: LayerList = text.parse().unwrap();
            assert_eq!(
                list.to_string().parse::<LayerList>().unwrap(),
                list,
                "{text}"
            );
        }
        let list: LayerList = "-arrows,+streamlines".parse().unwrap();
        assert_eq!(list.to_string(), "+streamlines,-arrows");
        // Changes apply to the base they are given: the same list, two commands' defaults.
        let lic_only = Layers::NONE.with(Layer::Lic);
        assert!(list.over(lic_only).contains(Layer::Lic));
        assert!(!list.over(Layers::default()).contains(Layer::Lic));
    }

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for c in Colormap::ALL {
            assert_eq!(c.name().parse::<Colormap>().unwrap(), c);
        }
        for s in Scale::ALL {
            assert_eq!(s.name().parse::<Scale>().unwrap(), s);
        }
        assert_eq!("Magma".parse::<Colormap>().unwrap(), Colormap::Magma);
        let err = "jet".parse::<Colormap>().unwrap_err().to_string();
        assert_eq!(
            err,
            "unknown colormap `jet` (expected one of: viridis, magma, inferno, plasma, cividis, bluered)"
        );
        assert!("sqrt".parse::<Scale>().is_err());
    }

    #[test]
    fn limits_parse_and_read_back() {
        let p: Limits = "p2,p98".parse().unwrap();
        assert_eq!(
            p,
            Limits::Percentiles {
                low: 2.0,
                high: 98.0
            }
        );
        let v: Limits = "0, 5e3".parse().unwrap();
        assert_eq!(
            v,
            Limits::Values {
                min: 0.0,
                max: 5000.0
            }
        );
        for limits in [
            p,
            v,
            Limits::Values {
                min: -0.1,
                max: 1e300,
            },
        ] {
            assert_eq!(limits.to_string().parse::<Limits>().unwrap(), limits);
        }
        for bad in ["p2", "5,1", "p2,40", "p-1,p50", "a,b", "p10,p200", "0,inf"] {
            assert!(bad.parse::<Limits>().is_err(), "{bad}");
        }
    }

    #[test]
    fn a_look_names_its_first_bad_key_and_reads_back_equal() {
        let text = LookText {
            layers: Some("+streamlines,-arrows".into()),
            colormap: Some("magma".into()),
            scale: Some("asinh".into()),
            limits: Some("p2,p98".into()),
        };
        let look = Look::parse(&text).unwrap();
        assert_eq!(look.colormap, Some(Colormap::Magma));
        assert_eq!(Look::parse(&look.to_text()).unwrap(), look);
        let bad = LookText {
            scale: Some("sqrt".into()),
            limits: Some("p5".into()),
            ..text
        };
        let err = Look::parse(&bad).unwrap_err();
        assert_eq!(err.key, "scale");
        assert!(err
            .to_string()
            .starts_with("key `scale`: unknown scale `sqrt`"));
    }

    #[test]
    fn the_first_look_wins_key_by_key() {
        let file = Look {
            colormap: Some(Colormap::Magma),
            scale: Some(Scale::Linear),
            ..Look::default()
        };
        let cli = Look {
            scale: Some(Scale::Asinh),
            ..Look::default()
        };
        let both = cli.or(&file);
        assert_eq!(both.colormap, Some(Colormap::Magma));
        assert_eq!(both.scale, Some(Scale::Asinh));
        assert_eq!(both.limits, None);
    }
}
