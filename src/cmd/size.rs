//! The one parser for every size on the command line (`--size`, `--grid`): `WxH`, `W×H`, or one
//! number for a square, each side from 1 to [`MAX_SIDE`], whatever it counts.

use super::UsageError;

/// Largest side of any size on the command line, in pixels or cells alike: figures are written a
/// band at a time up to this, and finer grids are never held whole.
pub use vortex_apf::grid::MAX_SIDE;

/// What a size counts, for its messages.
#[derive(Debug, Clone, Copy)]
pub enum Unit {
    Pixels,
    Cells,
}

impl Unit {
    fn one(self) -> &'static str {
        match self {
            Unit::Pixels => "pixel",
            Unit::Cells => "cell",
        }
    }
}

/// Parses the value of `flag` as `(width, height)`, or says in one line what is wrong with it.
pub fn parse_size(flag: &str, text: &str, unit: Unit) -> Result<(u32, u32), UsageError> {
    let bad = || {
        UsageError(format!(
            "{flag} `{text}`: expected WIDTHxHEIGHT in {}s (or one number for a square), e.g. 1600x1200",
            unit.one()
        ))
    };
    let side = |s: &str| s.trim().parse::<u32>().map_err(|_| bad());
    let (width, height) = match text.split_once(['x', 'X', '×']) {
        Some((w, h)) => (side(w)?, side(h)?),
        None => {
            let n = side(text)?;
            (n, n)
        }
    };
    let one = unit.one();
    if width == 0 || height == 0 {
        return Err(UsageError(format!(
            "{flag} {width}x{height}: both sides must be at least 1 {one}"
        )));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(UsageError(format!(
            "{flag} {width}x{height}: each side must be at most {MAX_SIDE} {one}s"
        )));
    }
    Ok((width, height))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_in_every_form() {
        let px = Unit::Pixels;
        assert_eq!(parse_size("--size", "640x480", px).unwrap(), (640, 480));
        assert_eq!(parse_size("--size", "640×480", px).unwrap(), (640, 480));
        assert_eq!(parse_size("--size", "256", px).unwrap(), (256, 256));
    }

    #[test]
    fn bad_sizes_are_refused_with_the_flag_and_the_limit() {
        let cells = Unit::Cells;
        let zero = parse_size("--grid", "0x4", cells).unwrap_err().0;
        assert!(
            zero.starts_with("--grid 0x4") && zero.contains("at least 1 cell"),
            "{zero}"
        );
        let huge = parse_size("--size", "99999x4", Unit::Pixels).unwrap_err().0;
        assert!(huge.contains("at most 32768 pixels"), "{huge}");
        for text in ["4x", "x4", "big", "-3", "4x4x4"] {
            let e = parse_size("--size", text, cells).unwrap_err().0;
            assert!(e.contains("expected WIDTHxHEIGHT"), "{text}: {e}");
        }
    }
}
