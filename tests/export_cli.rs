//! `vortex-apf export` at sizes that are never held whole: the archive is read back through
//! its own zip and .npy headers (zip64 included), the binary's reported peak memory stays
//! bounded, and an interrupted export leaves nothing behind.

mod common;

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use vortex_apf::field;
use vortex_apf::grid::GridSpec;
use vortex_apf::scene::Scene;

fn binary() -> PathBuf {
    assert_cmd::cargo::cargo_bin("vortex-apf")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "vortex-apf-export-cli-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn le(bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .rev()
        .fold(0, |value, &b| (value << 8) | b as u64)
}

fn read_at(file: &mut File, at: u64, len: usize) -> Vec<u8> {
    let mut bytes = vec![0; len];
    file.seek(SeekFrom::Start(at)).unwrap();
    file.read_exact(&mut bytes).unwrap();
    bytes
}

/// One member as the central directory lists it: its name, where its data starts and its size.
struct Member {
    name: String,
    data: u64,
    size: u64,
}

/// Walks the central directory the way a zip reader does (zip64 end records and extra fields
/// where the 32-bit fields say 0xFFFFFFFF), checking that every member is stored and that its
/// local header agrees; reads nothing but headers.
fn members(file: &mut File) -> Vec<Member> {
    let len = file.metadata().unwrap().len();
    let end = read_at(file, len - 22, 22);
    assert_eq!(
        le(&end[..4]),
        0x0605_4b50,
        "no end-of-central-directory record"
    );
    let (mut count, mut directory) = (le(&end[10..12]), le(&end[16..20]));
    if directory == 0xFFFF_FFFF || count == 0xFFFF {
        let locator = read_at(file, len - 22 - 20, 20);
        assert_eq!(le(&locator[..4]), 0x0706_4b50, "no zip64 locator");
        let end64 = read_at(file, le(&locator[8..16]), 56);
        assert_eq!(le(&end64[..4]), 0x0606_4b50, "no zip64 end record");
        (count, directory) = (le(&end64[32..40]), le(&end64[48..56]));
    }
    let mut members = Vec::new();
    let mut at = directory;
    for _ in 0..count {
        let entry = read_at(file, at, 46);
        assert_eq!(le(&entry[..4]), 0x0201_4b50, "bad central directory entry");
        assert_eq!(le(&entry[10..12]), 0, "members are stored");
        let (name_len, extra_len, comment_len) = (
            le(&entry[28..30]) as usize,
            le(&entry[30..32]) as usize,
            le(&entry[32..34]) as usize,
        );
        let rest = read_at(file, at + 46, name_len + extra_len);
        let name = String::from_utf8(rest[..name_len].to_vec()).unwrap();
        let (mut size, mut compressed, mut local) =
            (le(&entry[24..28]), le(&entry[20..24]), le(&entry[42..46]));
        // The zip64 extra field holds, in this order, each value whose field is 0xFFFFFFFF.
        let mut extra = &rest[name_len..];
        while extra.len() >= 4 {
            let (id, n) = (le(&extra[..2]), le(&extra[2..4]) as usize);
            if id == 1 {
                let mut values = extra[4..4 + n].chunks(8).map(le);
                for field in [&mut size, &mut compressed, &mut local] {
                    if *field == 0xFFFF_FFFF {
                        *field = values.next().expect("zip64 field");
                    }
                }
            }
            extra = &extra[4 + n..];
        }
        assert_eq!(size, compressed, "{name}: stored");
        let header = read_at(file, local, 30);
        assert_eq!(le(&header[..4]), 0x0403_4b50, "bad local header of {name}");
        let data = local + 30 + le(&header[26..28]) + le(&header[28..30]);
        members.push(Member { name, data, size });
        at += 46 + (name_len + extra_len + comment_len) as u64;
    }
    members
}

/// An .npy header's dtype and shape, and where its values start.
fn npy(file: &mut File, member: &Member) -> (String, Vec<u64>, u64) {
    let head = read_at(file, member.data, 10);
    assert_eq!(&head[..6], b"\x93NUMPY");
    let header_len = le(&head[8..10]);
    let text = read_at(file, member.data + 10, header_len as usize);
    let text = String::from_utf8(text).unwrap();
    let descr = text.split('\'').nth(3).unwrap().to_string();
    let shape = &text[text.find("'shape': (").unwrap() + 10..];
    let shape = shape[..shape.find(')').unwrap()]
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse().unwrap())
        .collect();
    (descr, shape, member.data + 10 + header_len)
}

fn f32_at(file: &mut File, at: u64) -> f32 {
    let b = read_at(file, at, 4);
    f32::from_le_bytes([b[0], b[1], b[2], b[3]])
}

/// The peak memory the binary reports on its closing line, in MiB.
fn reported_peak_mib(stderr: &str) -> u64 {
    stderr
        .split("peak memory ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no peak memory in: {stderr}"))
}

/// The large case: 16384² cells, whose three f32 planes alone are 3 GiB, exported in
/// under 512 MiB; numpy's layout (float32, H×W, row = y index) is read back from the headers,
/// and sampled cells hold the model's values.
#[test]
fn a_16384_square_export_streams_in_bounded_memory() {
    let dir = scratch("huge");
    let out = dir.join("field.npz");
    let run = Command::new(binary())
        .args(["export", "--size", "16384x16384", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    let peak = reported_peak_mib(&stderr);
    assert!(peak < 512, "peak {peak} MiB");

    let mut file = File::open(&out).unwrap();
    let members = members(&mut file);
    let names: Vec<&str> = members.iter().map(|m| m.name.as_str()).collect();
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
    let scene = Scene::default_scene();
    let spec = GridSpec::new(scene.bounds, 16384, 16384).unwrap();
    for member in &members {
        let (descr, shape, values) = npy(&mut file, member);
        assert_eq!(descr, "<f4", "{}", member.name);
        let expected: Vec<u64> = match member.name.as_str() {
            "x.npy" => vec![16384],
            "y.npy" => vec![16384],
            _ => vec![16384, 16384],
        };
        assert_eq!(shape, expected, "{}", member.name);
        let cells: u64 = shape.iter().product();
        assert_eq!(
            values + 4 * cells,
            member.data + member.size,
            "{}",
            member.name
        );
    }
    let (_, _, x) = npy(&mut file, &members[0]);
    assert_eq!(f32_at(&mut file, x + 4 * 9000), spec.x(9000) as f32);
    let (_, _, y) = npy(&mut file, &members[1]);
    assert_eq!(f32_at(&mut file, y + 4 * 16383), spec.y(16383) as f32);
    // Cells from bands near the bottom, the middle and the top, against the f64 model.
    let (_, _, potential) = npy(&mut file, &members[2]);
    let (_, _, force_y) = npy(&mut file, &members[4]);
    for (i, j) in [(0, 0), (16383, 1), (4000, 8191), (12000, 8200), (7, 16383)] {
        let k = spec.index(i, j) as u64;
        let s = field::evaluate(&scene, spec.position(i, j));
        let u = f32_at(&mut file, potential + 4 * k) as f64;
        assert!(
            (u - s.u_t).abs() <= 1e-3 * s.u_t.abs(),
            "U at ({i}, {j}): {u} vs {}",
            s.u_t
        );
        let fy = f32_at(&mut file, force_y + 4 * k) as f64;
        assert!(
            (fy - s.f_t.y).abs() <= 1e-3 * s.f_t.length(),
            "F_y at ({i}, {j}): {fy}"
        );
    }
    drop(file);
    std::fs::remove_dir_all(dir).unwrap();
}

/// Ctrl-C half way: exit status 130, and neither the file nor its temporary remains.
#[test]
#[cfg(unix)]
fn an_interrupted_export_leaves_nothing() {
    let dir = scratch("interrupt");
    let out = dir.join("field.npz");
    let mut child = Command::new(binary())
        .args([
            "--backend",
            "cpu",
            "export",
            "--size",
            "16384x16384",
            "--out",
        ])
        .arg(&out)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let temporary_has_data = |dir: &Path| {
        std::fs::read_dir(dir)
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| e.metadata().is_ok_and(|m| m.len() > 1 << 20))
    };
    while !temporary_has_data(&dir) {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no temporary appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the export ended first"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    std::fs::remove_dir_all(dir).unwrap();
}

/// CSV a band at a time, the same lines as the whole grid would give.
#[test]
fn csv_export_has_the_grids_lines() {
    let dir = scratch("csv");
    let out = dir.join("field.csv");
    let run = Command::new(binary())
        .args([
            "--backend",
            "cpu",
            "export",
            "--format",
            "csv",
            "--size",
            "1200x1000",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    common::assert_succeeded(&run);
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 1200 * 1000);
    let scene = Scene::default_scene();
    let spec = GridSpec::new(scene.bounds, 1200, 1000).unwrap();
    for (i, j) in [(0, 0), (1199, 999), (600, 900)] {
        let line = lines[1 + spec.index(i, j)];
        let values: Vec<f32> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(
            (values[0], values[1]),
            (spec.x(i) as f32, spec.y(j) as f32),
            "{line}"
        );
        let s = field::evaluate(&scene, spec.position(i, j));
        assert_eq!(values[2], s.u_t as f32, "{line}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}
