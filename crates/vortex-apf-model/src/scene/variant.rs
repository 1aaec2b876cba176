//! A planner set-up as a study names it: `MODE[-DIRECTION][+ESCAPE]`, e.g. `conventional`,
//! `vortex-cw`, `ge-cui`, `navigation`, `conventional+random-walk`, `vortex-auto+guided`. The
//! names come from the one registry of modes, directions and escapes ([`FieldMode::ALL`],
//! [`Direction::ALL`], [`Escape::ALL`]), so a mode added there is a variant here too.
//! A mode that turns (vortex, hybrid) needs its direction; one that does not takes none.

use super::{listed, Direction, Escape, FieldMode, Scene};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variant {
    pub mode: FieldMode,
    /// Irrelevant (and written as `auto`) for a mode without vortex.
    pub direction: Direction,
    pub escape: Escape,
}

impl Variant {
    /// The planner study's set-ups when `--modes` is not given: the paper's field modes.
    pub const STUDY: [Variant; 5] = [
        Variant::plain(FieldMode::Conventional, Direction::Auto),
        Variant::plain(FieldMode::Vortex, Direction::Cw),
        Variant::plain(FieldMode::Vortex, Direction::Ccw),
        Variant::plain(FieldMode::Vortex, Direction::Auto),
        Variant::plain(FieldMode::Hybrid, Direction::Auto),
    ];

    /// A mode and direction with no escape.
    pub const fn plain(mode: FieldMode, direction: Direction) -> Variant {
        Variant {
            mode,
            direction,
            escape: Escape::None,
        }
    }

    /// Reads `MODE[-DIRECTION][+ESCAPE]`; the error is a sentence naming what is wrong.
    pub fn parse(text: &str) -> Result<Variant, String> {
        let (field, escape) = match text.split_once('+') {
            Some((field, escape)) => {
                let escape = Escape::parse(escape).ok_or_else(|| {
                    format!(
                        "variant `{text}`: unknown escape `{escape}` (expected {})",
                        Escape::names_listed()
                    )
                })?;
                (field, escape)
            }
            None => (text, Escape::None),
        };
        let (mode, direction) = match FieldMode::parse(field) {
            Some(mode) => (mode, None),
            None => {
                let (mode, direction) = field
                    .rsplit_once('-')
                    .and_then(|(m, d)| Some((FieldMode::parse(m)?, Direction::parse(d)?)))
                    .ok_or_else(|| unknown_field(text, field))?;
                (mode, Some(direction))
            }
        };
        let direction = match (mode.has_vortex(), direction) {
            (true, Some(d)) => d,
            (false, None) => Direction::Auto,
            (true, None) => {
                return Err(format!(
                    "variant `{text}`: mode {mode} needs a direction: {mode}-cw, {mode}-ccw or {mode}-auto"
                ))
            }
            (false, Some(_)) => {
                return Err(format!(
                    "variant `{text}`: mode {mode} does not turn, so it takes no direction (write `{mode}`)"
                ))
            }
        };
        Ok(Variant {
            mode,
            direction,
            escape,
        })
    }

    /// The name [`Variant::parse`] reads back: the mode, `-direction` for a mode that turns,
    /// `+escape` when there is one.
    pub fn label(self) -> String {
        let mut label = self.mode.name().to_string();
        if self.mode.has_vortex() {
            label = format!("{label}-{}", self.direction);
        }
        if self.escape != Escape::None {
            label = format!("{label}+{}", self.escape);
        }
        label
    }

    /// Sets the scene's mode, direction and escape to this variant's.
    pub fn apply_to(self, scene: &mut Scene) {
        scene.field.mode = self.mode;
        scene.field.direction = self.direction;
        scene.planner.escape = self.escape;
    }

    /// The grammar and every name it takes, for `--help` and error messages.
    pub fn grammar() -> String {
        format!(
            "MODE[-DIRECTION][+ESCAPE]: MODE {}; DIRECTION {} (vortex and hybrid only, which need one); ESCAPE {}",
            FieldMode::names_listed(),
            listed(&Direction::ALL.map(Direction::name)),
            Escape::names_listed()
        )
    }
}

fn unknown_field(text: &str, field: &str) -> String {
    format!(
        "variant `{text}`: `{field}` is not a mode or MODE-DIRECTION (expected {})",
        Variant::grammar()
    )
}

/// A comma-separated list of variants, as `--modes` takes it, each once in the order given.
pub fn parse_variant_list(list: &str) -> Result<Vec<Variant>, String> {
    let mut variants = Vec::new();
    for text in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let v = Variant::parse(text)?;
        if !variants.contains(&v) {
            variants.push(v);
        }
    }
    if variants.is_empty() {
        return Err("--modes needs at least one variant".into());
    }
    Ok(variants)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_set_up_round_trips_through_its_label() {
        for mode in FieldMode::ALL {
            for direction in Direction::ALL {
                for escape in Escape::ALL {
                    let v = Variant {
                        mode,
                        direction: if mode.has_vortex() {
                            direction
                        } else {
                            Direction::Auto
                        },
                        escape,
                    };
                    assert_eq!(Variant::parse(&v.label()), Ok(v), "{}", v.label());
                }
            }
        }
    }

    #[test]
    fn the_issues_examples_parse() {
        let v = Variant::parse("vortex-auto+guided").unwrap();
        assert_eq!(
            (v.mode, v.direction, v.escape),
            (FieldMode::Vortex, Direction::Auto, Escape::Guided)
        );
        let v = Variant::parse("ge-cui").unwrap();
        assert_eq!((v.mode, v.escape), (FieldMode::GeCui, Escape::None));
        let v = Variant::parse("conventional+random-walk").unwrap();
        assert_eq!(v.escape, Escape::RandomWalk);
        assert_eq!(
            Variant::parse("navigation").unwrap().mode,
            FieldMode::Navigation
        );
        assert_eq!(
            Variant::parse("ge-cui+guided").unwrap().label(),
            "ge-cui+guided"
        );
    }

    #[test]
    fn mistakes_are_named() {
        for (text, says) in [
            ("vortex", "needs a direction"),
            ("conventional-cw", "takes no direction"),
            ("vortex-up", "is not a mode"),
            ("warp", "is not a mode"),
            ("hybrid-auto+jump", "unknown escape `jump`"),
        ] {
            let e = Variant::parse(text).unwrap_err();
            assert!(e.contains(says) && e.contains(text), "{text}: {e}");
        }
        assert!(parse_variant_list(" , ").is_err());
        let list = parse_variant_list("ge-cui, conventional,ge-cui").unwrap();
        assert_eq!(list.len(), 2);
    }
}
