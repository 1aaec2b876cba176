//! The basin kernel's layout checked against its shader, and its latch and band arithmetic.

use super::*;
use crate::model::tests::rust_layout;
use crate::shader_check::{shader_layout, validated_module, wgsl_constant};

#[test]
fn shader_parses_validates_and_matches_the_rust_layout() {
    let module = validated_module(SHADER);
    assert!(module.entry_points.iter().any(|e| e.name == "basins"));
    assert_eq!(
        shader_layout(&module, "Run"),
        rust_layout!(
            GpuRun,
            grid_min,
            cell,
            width,
            rows,
            row0,
            max_iterations,
            stall_window,
            step,
            goal_tolerance,
            round_steps,
            first_round,
            saved_stride,
            latch_slots,
            latch_words,
            solved_origin,
            solved_cell,
            solved_width,
            solved_height,
            sub_steps,
            moving_bodies,
            k_v,
            dt,
            _pad0,
            goal_after,
            goal_velocity,
            k_av,
            unicycle,
            v_max,
            w_max,
            a_max,
            alpha_max,
            heading,
            heading_to_goal,
            stall_step,
            _pad1
        )
    );
    assert_eq!(
        shader_layout(&module, "CellResult"),
        rust_layout!(GpuCellResult, end, outcome, iterations)
    );
    let constant = |name: &str| wgsl_constant(&module, name) as usize;
    assert_eq!(constant("RING"), MAX_STALL_WINDOW + 1);
    assert_eq!(constant("LATCH_SLOTS"), LATCH_SLOTS);
    assert_eq!(constant("LATCH_PROBES"), LATCH_PROBES);
    assert_eq!(constant("LATCH_WORDS") * 32, MAX_BITSET_BODIES);
    assert_eq!(constant("DRIVE_WORDS"), DRIVE_WORDS as usize);
    // latch_slot() writes out eight probes.
    assert_eq!(LATCH_PROBES, 8);
}

#[test]
fn rounds_keep_every_invocation_within_the_loop_budget() {
    let mut scene = Scene::default_scene();
    scene.field.mode = vortex_apf_model::scene::FieldMode::Vortex;
    scene.field.direction = Direction::Auto;
    scene.planner.max_iterations = 1_000_000;
    let data = SceneData::new(&scene, &scene.bounds).unwrap();
    let rounds = plan_rounds(&scene, &data, LatchStore::for_scene(&scene), 1).unwrap();
    let window = scene.planner.stall_window as u64;
    let per_round = data.bin_visit_cost + 2 * (window + 1) + 2 * rounds.latch_words as u64;
    let per_step = 2 * data.bin_visit_cost + 1;
    assert!(per_round + rounds.steps as u64 * per_step <= kernel::MAX_LOOP_ITERATIONS);
    assert!(rounds.count > 1, "{rounds:?}");
    assert!(rounds.count as u64 * rounds.steps as u64 >= 1_000_000);
    assert_eq!((rounds.latch_words, rounds.latch_slots), (1, 0));
    assert_eq!(rounds.saved_stride as u64, 2 * (window + 1) + 2);
    let table = plan_rounds(&scene, &data, LatchStore::Table(LATCH_SLOTS), 1).unwrap();
    assert_eq!((table.latch_words, table.latch_slots), (0, 2048));
    assert_eq!(table.saved_stride as u64, 2 * (window + 1) + 2048);
}

#[test]
fn unsupported_scenes_are_refused_with_a_reason() {
    let mut scene = Scene::default_scene();
    assert!(check_supported(&scene).is_ok());
    scene.planner.stall_window = MAX_STALL_WINDOW + 1;
    let e = check_supported(&scene).unwrap_err().to_string();
    assert!(e.contains("stall_window"), "{e}");
}

#[test]
fn the_basin_shader_uses_the_hosts_outcomes_and_planner_thresholds() {
    let module = validated_module(SHADER);
    for (i, outcome) in Outcome::ALL.iter().enumerate() {
        let name = outcome.name().to_uppercase();
        assert_eq!(wgsl_constant(&module, &name), i as f64, "{name}");
        assert_eq!(mirror::outcome_of(i as u32), Some(*outcome));
    }
    assert_eq!(
        wgsl_constant(&module, "UNDECIDED"),
        mirror::UNDECIDED as f64
    );
    assert_eq!(mirror::outcome_of(mirror::UNDECIDED), None);
    assert_eq!(
        wgsl_constant(&module, "LATCH_OVERFLOW"),
        mirror::LATCH_OVERFLOW as f64
    );
    assert_eq!(mirror::outcome_of(mirror::LATCH_OVERFLOW), None);
    assert_eq!(
        wgsl_constant(&module, "LN_4"),
        vortex_apf_model::harmonic::LN_4 as f32 as f64
    );
    assert_eq!(
        wgsl_constant(&module, "VANISHED_FORCE"),
        vortex_apf_model::planner::VANISHED_FORCE as f32 as f64
    );
    assert_eq!(
        wgsl_constant(&module, "STALL_DISPLACEMENT_IN_STEPS"),
        vortex_apf_model::planner::STALL_DISPLACEMENT_IN_STEPS as f32 as f64
    );
    assert_eq!(
        wgsl_constant(&module, "OPPOSITE"),
        vortex_apf_model::planner::OPPOSITE as f32 as f64
    );
}
