//! The GPU-backed commands as users meet them: `info`, `critical --json`, `export` (.npz and
//! CSV) and their refusals of bad input. Small grids, so the suite stays fast on a software
//! adapter; they need one (run with `WGPU_BACKEND=vulkan` or `WGPU_BACKEND=gl`).

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use glam::DVec2;
use vortex_apf::scene::Scene;

fn cli() -> Command {
    let mut cmd = Command::cargo_bin("vortex-apf").expect("the binary is built");
    // A silent CPU fallback would hide a broken GPU path.
    cmd.args(["--backend", "gpu"]);
    cmd
}

fn run_ok(args: &[&str]) -> Vec<u8> {
    let out = cli().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// A fresh, empty folder for one test.
fn tempdir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("vortex-apf-cli-gpu-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn info_names_the_adapter_and_its_limits() {
    let text = String::from_utf8(run_ok(&["info"])).unwrap();
    for key in [
        "adapter:",
        "backend:",
        "driver:",
        "max_storage_buffer_binding_size",
    ] {
        assert!(text.contains(key), "missing `{key}` in:\n{text}");
    }
    let json: serde_json::Value = serde_json::from_slice(&run_ok(&["info", "--json"])).unwrap();
    assert!(json["name"].as_str().is_some_and(|n| !n.is_empty()));
    assert!(
        json["max_compute_workgroups_per_dimension"]
            .as_u64()
            .unwrap()
            > 0
    );
}

fn critical_points(mode: &str) -> Vec<serde_json::Value> {
    let set = format!("field.mode={mode}");
    let out = run_ok(&["--set", &set, "critical", "--size", "256x256", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&out).unwrap();
    json.as_array().expect("a JSON list").clone()
}

fn position(p: &serde_json::Value) -> DVec2 {
    DVec2::new(
        p["position"][0].as_f64().unwrap(),
        p["position"][1].as_f64().unwrap(),
    )
}

/// On the start side of obstacle 2, on the start–goal line, within its ρ0.
fn is_stall_point(scene: &Scene, q: DVec2) -> bool {
    let o2 = &scene.obstacles[1];
    let c = o2.centroid();
    let along = (scene.start - c).normalize();
    let offset = q - c;
    offset.dot(along) > 0.0 && offset.perp_dot(along).abs() < 1e-3 && offset.length() < o2.rho0
}

#[test]
fn critical_finds_the_stall_saddle_only_in_conventional_mode() {
    let scene = Scene::default_scene();
    let conventional = critical_points("conventional");
    for p in &conventional {
        for key in ["position", "kind", "potential"] {
            assert!(p.get(key).is_some(), "missing `{key}` in {p}");
        }
    }
    let stalls: Vec<_> = conventional
        .iter()
        .filter(|p| is_stall_point(&scene, position(p)))
        .collect();
    assert_eq!(stalls.len(), 1, "{conventional:?}");
    assert_eq!(stalls[0]["kind"], "saddle");
    let goal = conventional
        .iter()
        .find(|p| position(p).distance(scene.goal) < 1e-6)
        .unwrap_or_else(|| panic!("no critical point at the goal: {conventional:?}"));
    assert_eq!(goal["kind"], "minimum");

    let vortex = critical_points("vortex");
    assert!(
        !vortex.iter().any(|p| is_stall_point(&scene, position(p))),
        "{vortex:?}"
    );
    assert!(vortex
        .iter()
        .any(|p| position(p).distance(scene.goal) < 1e-6 && p["kind"] == "minimum"));
}

fn u16_at(b: &[u8], at: usize) -> usize {
    u16::from_le_bytes([b[at], b[at + 1]]) as usize
}

fn u32_at(b: &[u8], at: usize) -> usize {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]) as usize
}

/// The members of a stored (uncompressed) zip, found through its central directory as a zip
/// reader finds them: name → bytes.
fn zip_members(bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
    let end = bytes.len() - 22;
    assert_eq!(
        u32_at(bytes, end),
        0x0605_4b50,
        "no end-of-central-directory record"
    );
    let count = u16_at(bytes, end + 10);
    let mut at = u32_at(bytes, end + 16);
    let mut members = Vec::new();
    for _ in 0..count {
        assert_eq!(
            u32_at(bytes, at),
            0x0201_4b50,
            "bad central directory entry"
        );
        assert_eq!(
            u16_at(bytes, at + 10),
            0,
            "members are stored, not compressed"
        );
        let crc = u32_at(bytes, at + 16) as u32;
        let size = u32_at(bytes, at + 20);
        let name_len = u16_at(bytes, at + 28);
        let extra_len = u16_at(bytes, at + 30);
        let comment_len = u16_at(bytes, at + 32);
        let local = u32_at(bytes, at + 42);
        let name = String::from_utf8(bytes[at + 46..at + 46 + name_len].to_vec()).unwrap();
        assert_eq!(
            u32_at(bytes, local),
            0x0403_4b50,
            "bad local header of {name}"
        );
        let data = local + 30 + u16_at(bytes, local + 26) + u16_at(bytes, local + 28);
        let content = bytes[data..data + size].to_vec();
        assert_eq!(crc32fast::hash(&content), crc, "CRC of {name}");
        members.push((name, content));
        at += 46 + name_len + extra_len + comment_len;
    }
    members
}

/// The dtype and shape in a .npy header, and the values after it.
fn parse_npy(npy: &[u8]) -> (String, Vec<usize>, Vec<f32>) {
    assert_eq!(&npy[..6], b"\x93NUMPY", "not an .npy");
    let header_len = u16_at(npy, 8);
    let start = 10 + header_len;
    assert_eq!(start % 64, 0, "NumPy aligns the data to 64 bytes");
    let header = std::str::from_utf8(&npy[10..start]).unwrap();
    let field = |key: &str| {
        let at = header
            .find(key)
            .unwrap_or_else(|| panic!("no {key} in {header}"))
            + key.len();
        header[at..].trim_start().to_string()
    };
    let descr = field("'descr':");
    let descr = descr.split('\'').nth(1).unwrap().to_string();
    assert!(field("'fortran_order':").starts_with("False"));
    let shape = field("'shape':");
    let shape: Vec<usize> = shape[1..shape.find(')').unwrap()]
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse().unwrap())
        .collect();
    let values = npy[start..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    (descr, shape, values)
}

#[test]
fn export_writes_an_npz_of_five_float32_arrays() {
    let dir = tempdir("npz");
    let file = dir.join("field.npz");
    run_ok(&["export", "--size", "16x12", "--out", file.to_str().unwrap()]);
    let members = zip_members(&std::fs::read(&file).unwrap());
    let names: Vec<&str> = members.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "x.npy",
            "y.npy",
            "potential.npy",
            "force_x.npy",
            "force_y.npy"
        ]
    );
    for (name, npy) in &members {
        let (descr, shape, values) = parse_npy(npy);
        assert_eq!(descr, "<f4", "{name}");
        let expected = match name.as_str() {
            "x.npy" => vec![16],
            "y.npy" => vec![12],
            _ => vec![12, 16],
        };
        assert_eq!(shape, expected, "{name}");
        assert_eq!(values.len(), shape.iter().product::<usize>(), "{name}");
        assert!(values.iter().all(|v| v.is_finite()), "{name}");
    }
    // Cell centres: x_i = xmin + (i + 0.5)·(xmax − xmin)/W on the 400-wide default scene.
    let (_, _, x) = parse_npy(&members[0].1);
    assert_eq!(x[0], 12.5);
    let (_, _, y) = parse_npy(&members[1].1);
    assert!(y.windows(2).all(|w| w[0] < w[1]), "row 0 is ymin");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "only the file");
}

#[test]
fn export_csv_has_one_line_per_cell() {
    let dir = tempdir("csv");
    let file = dir.join("field.csv");
    run_ok(&[
        "export",
        "--size",
        "5x3",
        "--format",
        "csv",
        "--out",
        file.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&file).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "x,y,potential,force_x,force_y");
    assert_eq!(lines.len(), 1 + 5 * 3);
    for line in &lines[1..] {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), 5, "{line}");
        assert!(values.iter().all(|v| v.is_finite()), "{line}");
    }
}

#[test]
fn bad_sizes_and_missing_folders_exit_2_and_leave_nothing() {
    let dir = tempdir("bad");
    let inside = dir.join("field.npz");
    let missing = dir.join("no-such-folder").join("field.npz");
    let cases: Vec<Vec<&str>> = vec![
        vec!["export", "--size", "0x4", "--out", inside.to_str().unwrap()],
        vec![
            "export",
            "--size",
            "12xZ",
            "--out",
            inside.to_str().unwrap(),
        ],
        vec![
            "export",
            "--size",
            "99999x4",
            "--out",
            inside.to_str().unwrap(),
        ],
        vec!["critical", "--size", "-3"],
        vec![
            "export",
            "--size",
            "8x8",
            "--out",
            missing.to_str().unwrap(),
        ],
    ];
    for args in cases {
        let out = cli().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("error"), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
    }
    assert!(!Path::new(&missing).parent().unwrap().exists());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "no file, temporary or final, may be left behind"
    );
}
