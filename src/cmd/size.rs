//! Sizes on the command line (`--size`, `--grid`), read by the library's one size parser
//! ([`vortex_apf_model::grid::parse_size`]: `WxH`, `W×H` or one number for a square), with its
//! message as a usage error (exit status 2).

use super::UsageError;

pub use vortex_apf_model::grid::SizeUnit as Unit;

/// Parses the value of `flag` as `(width, height)`, or says in one line what is wrong with it.
pub fn parse_size(flag: &str, text: &str, unit: Unit) -> Result<(u32, u32), UsageError> {
    vortex_apf_model::grid::parse_size(flag, text, unit).map_err(UsageError)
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
