//! Every code the WGSL kernels and the host must agree on, declared once on this side. The
//! shaders declare each under the same name (`shaders/model.wgsl`, `shaders/basins.wgsl`), and
//! the test below reads their values through naga and compares: change one side and the test
//! names the constant that no longer matches.

use vortex_apf_model::geometry::Shape;
#[cfg(test)]
use vortex_apf_model::harmonic::Cell;
use vortex_apf_model::planner::Outcome;
use vortex_apf_model::scene::{AttractiveLaw, Direction, FieldMode};

pub const SHAPE_POINT: u32 = 0;
pub const SHAPE_CIRCLE: u32 = 1;
pub const SHAPE_POLYGON: u32 = 2;
/// One boundary cell of a map component: a square, not a [`Shape`] (map components are not
/// geometric obstacles), so [`shape_code`] never returns it.
pub const SHAPE_CELL: u32 = 3;
/// The label of a map cell that no component holds. The host never reads it (it uploads the
/// model's labels as they are), so only the naga test that ties it to the shader needs it.
#[cfg(test)]
pub const NO_COMPONENT: u32 = vortex_apf_model::map::bodies::NO_COMPONENT;

pub const LAW_QUADRATIC: u32 = 0;
pub const LAW_CONIC: u32 = 1;
pub const LAW_HYBRID: u32 = 2;

pub const MODE_CONVENTIONAL: u32 = 0;
pub const MODE_VORTEX: u32 = 1;
pub const MODE_HYBRID: u32 = 2;
/// A solved field: only the basin kernel runs it, descending the solved grid (the field kernel
/// refuses it; the Evaluator samples its grids on the CPU).
pub const MODE_HARMONIC: u32 = 3;
pub const MODE_GE_CUI: u32 = 4;
pub const MODE_NAVIGATION: u32 = 5;

pub const DIRECTION_CW: u32 = 0;
pub const DIRECTION_CCW: u32 = 1;
pub const DIRECTION_AUTO: u32 = 2;

/// Outcome codes of the basin kernel: the index of each outcome in [`Outcome::ALL`].
pub const REACHED: u32 = 0;
pub const TRAPPED: u32 = 1;
pub const COLLIDED: u32 = 2;
pub const ITERATION_LIMIT: u32 = 3;
/// A start whose region the solve never reached (a solved field only).
pub const UNREACHABLE: u32 = 4;
/// The kernel's "still running": a robot's result between two rounds, never left in a finished
/// map.
pub const UNDECIDED: u32 = 5;
/// A robot that stopped with no free slot in its table of latched vortex signs, for the host to
/// plan again on the CPU: never left in a finished map.
pub const LATCH_OVERFLOW: u32 = 6;

/// Cell codes of the harmonic kernel: [`vortex_apf_model::harmonic::Cell`] as numbers (the
/// upload casts the enum itself, so only the naga test reads these).
#[cfg(test)]
pub const CELL_FREE: u32 = Cell::Free as u32;
#[cfg(test)]
pub const CELL_OBSTACLE: u32 = Cell::Obstacle as u32;
#[cfg(test)]
pub const CELL_GOAL: u32 = Cell::Goal as u32;

pub fn shape_code(shape: &Shape) -> u32 {
    match shape {
        Shape::Point { .. } => SHAPE_POINT,
        Shape::Circle { .. } => SHAPE_CIRCLE,
        Shape::Polygon { .. } => SHAPE_POLYGON,
    }
}

pub fn law_code(law: AttractiveLaw) -> u32 {
    match law {
        AttractiveLaw::Quadratic => LAW_QUADRATIC,
        AttractiveLaw::Conic => LAW_CONIC,
        AttractiveLaw::Hybrid => LAW_HYBRID,
    }
}

pub fn mode_code(mode: FieldMode) -> u32 {
    match mode {
        FieldMode::Conventional => MODE_CONVENTIONAL,
        FieldMode::Vortex => MODE_VORTEX,
        FieldMode::Hybrid => MODE_HYBRID,
        FieldMode::Harmonic => MODE_HARMONIC,
        FieldMode::GeCui => MODE_GE_CUI,
        FieldMode::Navigation => MODE_NAVIGATION,
    }
}

pub fn direction_code(direction: Direction) -> u32 {
    match direction {
        Direction::Cw => DIRECTION_CW,
        Direction::Ccw => DIRECTION_CCW,
        Direction::Auto => DIRECTION_AUTO,
    }
}

/// The outcome a result's code names; `None` for a code no finished robot has.
pub fn outcome_of(code: u32) -> Option<Outcome> {
    match code {
        REACHED => Some(Outcome::Reached),
        TRAPPED => Some(Outcome::Trapped),
        COLLIDED => Some(Outcome::Collided),
        ITERATION_LIMIT => Some(Outcome::IterationLimit),
        UNREACHABLE => Some(Outcome::Unreachable),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader_check::{validated_module, wgsl_constant};

    #[test]
    fn the_model_shader_uses_the_hosts_codes() {
        let module = validated_module("");
        let codes = [
            ("SHAPE_POINT", SHAPE_POINT),
            ("SHAPE_CIRCLE", SHAPE_CIRCLE),
            ("SHAPE_POLYGON", SHAPE_POLYGON),
            ("SHAPE_CELL", SHAPE_CELL),
            ("NO_COMPONENT", NO_COMPONENT),
            ("LAW_QUADRATIC", LAW_QUADRATIC),
            ("LAW_CONIC", LAW_CONIC),
            ("LAW_HYBRID", LAW_HYBRID),
            ("MODE_CONVENTIONAL", MODE_CONVENTIONAL),
            ("MODE_VORTEX", MODE_VORTEX),
            ("MODE_HYBRID", MODE_HYBRID),
            ("MODE_HARMONIC", MODE_HARMONIC),
            ("MODE_GE_CUI", MODE_GE_CUI),
            ("MODE_NAVIGATION", MODE_NAVIGATION),
            ("DIRECTION_CW", DIRECTION_CW),
            ("DIRECTION_CCW", DIRECTION_CCW),
            ("DIRECTION_AUTO", DIRECTION_AUTO),
        ];
        for (name, code) in codes {
            assert_eq!(wgsl_constant(&module, name), code as f64, "{name}");
        }
    }

    #[test]
    fn the_harmonic_shader_uses_the_hosts_codes_and_layout() {
        use crate::harmonic::{SweepParams, HARMONIC_SHADER, HARMONIC_WORKGROUP};
        use crate::shader_check::{shader_layout, validated};
        use vortex_apf_model::harmonic::solve::{MAX_RELAXED_RISE, MIN_SHRINK};
        use vortex_apf_model::harmonic::{LN_4, OBSTACLE_LOG, UNREACHED_LOG};
        let module = validated(HARMONIC_SHADER);
        for (name, code) in [
            ("CELL_FREE", CELL_FREE),
            ("CELL_OBSTACLE", CELL_OBSTACLE),
            ("CELL_GOAL", CELL_GOAL),
            ("HARMONIC_WORKGROUP", HARMONIC_WORKGROUP),
        ] {
            assert_eq!(wgsl_constant(&module, name), code as f64, "{name}");
        }
        assert_eq!(
            wgsl_constant(&module, "OBSTACLE_LOG"),
            OBSTACLE_LOG as f32 as f64
        );
        assert_eq!(wgsl_constant(&module, "LN_4"), LN_4 as f32 as f64);
        assert_eq!(
            wgsl_constant(&module, "UNREACHED_LOG"),
            UNREACHED_LOG as f32 as f64
        );
        assert_eq!(wgsl_constant(&module, "MIN_SHRINK"), MIN_SHRINK);
        assert_eq!(
            wgsl_constant(&module, "MAX_RELAXED_RISE"),
            MAX_RELAXED_RISE as f32 as f64
        );
        let (members, size) = shader_layout(&module, "SweepParams");
        assert_eq!(size as usize, size_of::<SweepParams>());
        let names: Vec<&str> = members.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "width",
                "height",
                "parity",
                "sweep",
                "tolerance",
                "omega",
                "_pad1",
                "_pad2"
            ]
        );
        assert_eq!(members[4].1, 16, "tolerance after four u32s");
        assert_eq!(members[5].1, 20, "omega after the tolerance");
    }
}
