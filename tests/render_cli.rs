//! `vortex-apf render` and `vortex-apf compare` as users meet them: files written or not,
//! exit codes, and one-line errors.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").expect("the binary is built")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "vortex-apf-render-cli-{}-{name}",
        std::process::id()
    ));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `render` with `args` into `out`; returns the exit code and stderr without Mesa's noise.
fn render(out: &Path, args: &[&str]) -> (i32, String) {
    let output = cli()
        .arg("render")
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap();
    common::exit_and_stderr(&output)
}

#[test]
fn a_small_render_writes_the_png() {
    let dir = scratch("ok");
    let out = dir.join("field.png");
    let (code, stderr) = render(
        &out,
        &[
            "--size",
            "320x240",
            "--modes",
            "conventional,vortex",
            "--scale",
            "asinh",
            "--colormap",
            "cividis",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        image::open(&out).unwrap().to_rgba8().dimensions(),
        (320, 240)
    );
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_input_is_one_line_exit_2_and_leaves_no_file() {
    let dir = scratch("bad");
    let out = dir.join("field.png");
    let cases: &[(&[&str], &str)] = &[
        (
            &["--layers", "heatmap,sparkles"],
            "unknown layer `sparkles`",
        ),
        (&["--colormap", "jet"], "unknown colormap `jet`"),
        (&["--scale", "sqrt"], "unknown scale `sqrt`"),
        (&["--size", "0x100"], "at least 1 pixel"),
        (&["--size", "100000x100000"], "at most 32768 pixels"),
        (&["--size", "big"], "expected WIDTHxHEIGHT"),
        (&["--modes", "vortex,teleport"], "unknown mode `teleport`"),
        (&["--limits", "p5"], "limits `p5`"),
    ];
    for (args, expected) in cases {
        let (code, stderr) = render(&out, args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(
            stderr.starts_with("error: ") && stderr.contains(expected),
            "{args:?}: {stderr}"
        );
        assert!(!out.exists(), "{args:?} left a file");
    }
    let missing = dir.join("no-such-folder").join("field.png");
    let (code, stderr) = render(&missing, &["--size", "64x64"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("does not exist"), "{stderr}");
    assert!(!dir.join("no-such-folder").exists());
    assert_eq!(
        fs::read_dir(&dir).unwrap().count(),
        0,
        "something was left behind"
    );
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_failed_render_keeps_the_existing_file() {
    let dir = scratch("keep");
    let out = dir.join("field.png");
    fs::write(&out, b"previous contents").unwrap();
    let (code, _) = render(&out, &["--colormap", "nope"]);
    assert_eq!(code, 2);
    assert_eq!(fs::read(&out).unwrap(), b"previous contents");
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn compare_exit_codes() {
    let dir = scratch("compare");
    let (a, b, small) = (dir.join("a.png"), dir.join("b.png"), dir.join("small.png"));
    image::RgbaImage::from_pixel(32, 32, image::Rgba([10, 20, 30, 255]))
        .save(&a)
        .unwrap();
    image::RgbaImage::from_pixel(32, 32, image::Rgba([250, 240, 230, 255]))
        .save(&b)
        .unwrap();
    image::RgbaImage::from_pixel(8, 8, image::Rgba([10, 20, 30, 255]))
        .save(&small)
        .unwrap();
    let run = |args: &[&Path], extra: &[&str]| {
        let o = cli()
            .arg("compare")
            .args(args)
            .args(extra)
            .output()
            .unwrap();
        (
            o.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, stdout, _) = run(&[&a, &a], &[]);
    assert_eq!(code, 0);
    assert!(stdout.contains("FLIP mean 0.00000"), "{stdout}");
    let diff = dir.join("d.png");
    let (code, stdout, _) = run(&[&a, &b], &["--diff", diff.to_str().unwrap()]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("differ") && diff.exists());
    let (code, _, stderr) = run(&[&a, &small], &[]);
    assert_eq!(code, 2);
    assert!(stderr.contains("differ in size"), "{stderr}");
    let (code, _, stderr) = run(&[&a, &dir.join("missing.png")], &[]);
    assert_eq!(code, 2);
    assert!(stderr.contains("no such file"), "{stderr}");
    fs::remove_dir_all(dir).unwrap();
}

/// The large case: a 16384×16384 figure of a 16384×16384 field, whose three f32 arrays
/// alone would take 3 GiB, is drawn tile by tile in a fraction of that. The binary reports its
/// own peak resident memory (VmHWM), which the test reads.
#[test]
fn a_16384_square_field_renders_in_bounded_memory() {
    let dir = scratch("huge");
    let out = dir.join("huge.png");
    let (code, stderr) = render(&out, &["--size", "16384x16384", "--grid", "16384x16384"]);
    assert_eq!(code, 0, "{stderr}");
    let dims = image::ImageReader::open(&out)
        .unwrap()
        .into_dimensions()
        .unwrap();
    assert_eq!(dims, (16384, 16384));
    let peak_mib: u64 = stderr
        .split("peak memory ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no peak memory in: {stderr}"));
    let grid_mib = (16384u64 * 16384 * 12) >> 20;
    assert!(
        peak_mib * 6 < grid_mib,
        "peak {peak_mib} MiB is not far below the grid's {grid_mib} MiB"
    );
    fs::remove_dir_all(dir).unwrap();
}
