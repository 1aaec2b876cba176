//! Shared by the GPU tests: a GPU context that fails loudly without an adapter (a fresh one, or
//! one for the whole test binary), and the snapshot tests' perceptual (FLIP) comparison against
//! tests/snapshots/NAME.png. A missing reference fails; `UPDATE_SNAPSHOTS=1` writes it. A
//! failure leaves NAME.actual.png and NAME.diff.png beside the reference.
//!
//! Each test binary uses only some of these helpers, so unused ones are not warned about.
#![allow(dead_code)]

pub mod basin_agreement;
pub mod maps;

use std::path::PathBuf;
use std::sync::OnceLock;

use image::RgbaImage;
use vortex_apf::gpu::GpuContext;
use vortex_apf::render::{compare_images, write_png_atomic};

/// A finished command's exit code and its stderr, without Mesa's XDG_RUNTIME_DIR noise.
pub fn exit_and_stderr(output: &std::process::Output) -> (i32, String) {
    let stderr = String::from_utf8_lossy(&output.stderr)
        .lines()
        .filter(|l| !l.contains("XDG_RUNTIME_DIR"))
        .collect::<Vec<_>>()
        .join("\n");
    (output.status.code().unwrap_or(-1), stderr)
}

/// Fails the test with the command's stderr unless it exited successfully.
pub fn assert_succeeded(output: &std::process::Output) {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// A command's stdout as JSON, after [`assert_succeeded`].
pub fn success_json(output: &std::process::Output) -> serde_json::Value {
    assert_succeeded(output);
    serde_json::from_slice(&output.stdout).unwrap()
}

/// Mean FLIP error allowed: lavapipe and llvmpipe differ by about 1e-4 on these figures.
const MAX_MEAN: f32 = 0.003;
/// Share of plainly different pixels allowed.
const MAX_VISIBLE: f32 = 0.001;

pub fn gpu() -> GpuContext {
    GpuContext::headless()
        .unwrap_or_else(|e| panic!("the snapshot tests need a GPU adapter and found none: {e}"))
}

/// One device for every test of the binary, opened on first use, so pipelines built on it can
/// be shared too. Without an adapter every caller panics, not only the first, so no GPU test
/// passes or skips on a machine that cannot run it.
pub fn shared_gpu() -> &'static GpuContext {
    static GPU: OnceLock<Result<GpuContext, String>> = OnceLock::new();
    let gpu = GPU.get_or_init(|| {
        let ctx = GpuContext::headless().map_err(|e| e.to_string())?;
        eprintln!("GPU tests on {} ({})", ctx.info.name, ctx.info.backend);
        Ok(ctx)
    });
    match gpu {
        Ok(ctx) => ctx,
        Err(e) => panic!("the GPU tests need an adapter and found none: {e}"),
    }
}

pub fn check_snapshot(name: &str, actual: &RgbaImage) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    let reference_path = dir.join(format!("{name}.png"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1") {
        write_png_atomic(actual, &reference_path).unwrap();
        return;
    }
    let reference = match image::open(&reference_path) {
        Ok(i) => i.to_rgba8(),
        Err(e) => panic!(
            "no reference image {} ({e}); run with UPDATE_SNAPSHOTS=1 to create it, then look at it",
            reference_path.display()
        ),
    };
    let write_evidence = |diff: Option<&RgbaImage>| {
        let actual_path = dir.join(format!("{name}.actual.png"));
        write_png_atomic(actual, &actual_path).unwrap();
        if let Some(diff) = diff {
            write_png_atomic(diff, &dir.join(format!("{name}.diff.png"))).unwrap();
        }
        actual_path
    };
    if reference.dimensions() != actual.dimensions() {
        let path = write_evidence(None);
        panic!(
            "{name}: the reference is {:?}, the render {:?} (written to {})",
            reference.dimensions(),
            actual.dimensions(),
            path.display()
        );
    }
    let c = compare_images(&reference, actual).unwrap();
    if c.mean > MAX_MEAN || c.visible_fraction > MAX_VISIBLE {
        let path = write_evidence(Some(&c.diff));
        panic!(
            "{name}: FLIP mean {:.5} (max {MAX_MEAN}), {:.4}% visibly different (max {}%); see {} and its .diff.png",
            c.mean,
            100.0 * c.visible_fraction,
            100.0 * MAX_VISIBLE,
            path.display()
        );
    }
}

/// Runs `plan` on every `.toml` scene in `dir` (a corpus of bad inputs, each starting with a line
/// `# expect: TEXT`) and checks each is refused as the README promises: exit status 2, nothing
/// on stdout, one line on stderr naming the file and holding TEXT, no panic. Returns how many
/// were checked.
pub fn check_refusal_corpus(dir: &std::path::Path) -> usize {
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{}: no `# expect:` line", path.display()));
        let out = assert_cmd::Command::cargo_bin("vortex-apf")
            .unwrap()
            .args(["--scene", path.to_str().unwrap(), "plan"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        let name = path.file_name().unwrap().to_string_lossy();
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(
            out.stdout.is_empty(),
            "{name}: nothing may be printed on stdout"
        );
        assert!(
            stderr.contains(name.as_ref()),
            "{name}: the message names the file: {stderr}"
        );
        assert!(
            stderr.contains(expected),
            "{name}: expected `{expected}` in: {stderr}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "{name}: {stderr}");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        checked += 1;
    }
    checked
}

/// `scene` in every attractive law of `laws` × every closed-form mode the scene allows
/// (navigation takes discs and points only; the solved `harmonic` field has a kernel of its own,
/// tested in gpu_harmonic.rs) × every direction that matters for the mode (conventional has none),
/// for checks that must hold in each set-up.
pub fn setup_variants(
    scene: &vortex_apf::Scene,
    laws: &[vortex_apf::scene::AttractiveLaw],
) -> Vec<vortex_apf::Scene> {
    use vortex_apf::{Direction, FieldMode};
    let mut out = Vec::new();
    for &law in laws {
        for mode in FieldMode::ALL {
            if mode.is_solved() || scene.check_mode(mode, &scene.name).is_err() {
                continue;
            }
            let directions: &[Direction] = if mode.has_vortex() {
                &[Direction::Cw, Direction::Ccw, Direction::Auto]
            } else {
                &[Direction::Auto]
            };
            for &direction in directions {
                let mut s = scene.clone();
                s.gains.attractive = law;
                s.field.mode = mode;
                s.field.direction = direction;
                out.push(s);
            }
        }
    }
    out
}
