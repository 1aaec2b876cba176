//! Every refusal the command line makes, as a user meets it: one line on stderr, `error: ` and
//! the problem, no clause said twice (the message is split on ": " and "; ", and no part may
//! appear twice), and the exit status the README gives: 2 for bad usage or bad input, 1 for a
//! failure at run time. Nothing is written by a refused run.
//!
//! Clap's own usage errors (an unknown flag, a value its parser rejects) add clap's "For more
//! information, try '--help'." line; for those only the first line is held to the rules.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn corpus(folder: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(folder)
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("vortex-apf-messages-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// What a refusal should look like.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Expect {
    /// Exit 2, one line.
    BadInput,
    /// Exit 1, one line.
    Runtime,
    /// Exit 2, clap's usage error: the first line is ours to check.
    Clap,
}

struct Case {
    args: Vec<String>,
    env: Vec<(&'static str, &'static str)>,
    expect: Expect,
}

fn case(args: &[&str], expect: Expect) -> Case {
    Case {
        args: args.iter().map(|a| a.to_string()).collect(),
        env: Vec::new(),
        expect,
    }
}

/// The parts of a message no part of which may repeat.
fn clauses(message: &str) -> Vec<&str> {
    message
        .split(": ")
        .flat_map(|part| part.split("; "))
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .collect()
}

/// Runs `case` and says what is wrong with its message, if anything.
fn check(case: &Case) -> Option<String> {
    let mut cmd = Command::cargo_bin("vortex-apf").unwrap();
    cmd.args(&case.args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WGPU_ADAPTER_NAME")
        .env_remove("SLURM_ARRAY_TASK_ID");
    for (key, value) in &case.env {
        cmd.env(key, value);
    }
    let out = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let said = format!("{:?}: {stderr}", case.args);
    let code = out.status.code();
    let expected_code = if case.expect == Expect::Runtime { 1 } else { 2 };
    if code != Some(expected_code) {
        return Some(format!("exit {code:?}, expected {expected_code}: {said}"));
    }
    let lines: Vec<&str> = stderr.trim_end().lines().collect();
    if case.expect != Expect::Clap && lines.len() != 1 {
        return Some(format!("{} lines: {said}", lines.len()));
    }
    let Some(message) = lines.first().and_then(|l| l.strip_prefix("error: ")) else {
        return Some(format!("not an error line: {said}"));
    };
    let parts = clauses(message);
    for (i, part) in parts.iter().enumerate() {
        if parts[..i].contains(part) {
            return Some(format!("`{part}` said twice: {said}"));
        }
    }
    if !out.stdout.is_empty() {
        return Some(format!("printed on stdout: {said}"));
    }
    None
}

fn files_in(folder: &Path, extensions: &[&str]) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.extension()
                .is_some_and(|e| extensions.iter().any(|x| e == *x))
        })
        .collect();
    files.sort();
    files
}

#[test]
fn clause_splitting_finds_repeats() {
    let repeated = "f.npz: cannot write: the archive exceeds 4 GiB; export a smaller grid: \
                    the archive exceeds 4 GiB; export a smaller grid";
    let parts = clauses(repeated);
    assert_eq!(parts.len(), 6);
    assert_eq!(parts[2], parts[4]);
}

/// Broken scenes and maps, in every form `--scene` takes them.
#[test]
fn every_bad_scene_and_map_is_one_line_and_exit_2() {
    let mut cases = Vec::new();
    for path in files_in(&corpus("bad_scenes"), &["toml"]) {
        cases.push(case(
            &["--scene", path.to_str().unwrap(), "plan"],
            Expect::BadInput,
        ));
    }
    for path in files_in(&corpus("bad_maps"), &["toml", "yaml", "map"]) {
        cases.push(case(
            &["--scene", path.to_str().unwrap(), "plan"],
            Expect::BadInput,
        ));
    }
    for args in [
        &["--scene", "no-such-scene", "plan"][..],
        &["--scene", "no/such/file.toml", "plan"],
        &["--set", "gains.k_a=-1", "plan"],
        &["--set", "nonsense", "plan"],
        &["--set", "gains.no_such_key=1", "plan"],
    ] {
        cases.push(case(args, Expect::BadInput));
    }
    assert!(cases.len() > 40);
    let failures: Vec<String> = cases.iter().filter_map(check).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Sizes out of range for every command that takes one, options out of range, and every
/// output that cannot be written where it was asked for.
#[test]
fn bad_sizes_options_and_outputs_are_one_line_and_exit_2() {
    let dir = scratch("refusals");
    let file = dir.join("a-file");
    std::fs::write(&file, b"not a folder").unwrap();
    let under_file = file.join("sub");
    let missing = dir.join("no-such-folder");
    let in_dir = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let in_missing = |name: &str| missing.join(name).to_str().unwrap().to_string();
    let (npz, png) = (in_dir("field.npz"), in_dir("field.png"));
    let arena = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/maps/movingai_arena");
    let (map, scen) = (
        arena.join("arena.map").to_str().unwrap().to_string(),
        arena.join("arena.map.scen").to_str().unwrap().to_string(),
    );
    let mut cases = Vec::new();
    for size in ["0x4", "12xZ", "99999x4", "-3", "4x4x4"] {
        for args in [
            vec!["critical", "--size", size],
            vec!["export", "--size", size, "--out", &npz],
            vec!["render", "--size", size, "--out", &png],
            vec!["render", "--grid", size, "--out", &png],
            vec!["basins", "--size", size, "--out", &png],
            vec!["figures", "--size", size, "--out-dir", &in_dir("figures")],
            vec!["view", "--size", size],
        ] {
            cases.push(case(&args, Expect::BadInput));
        }
    }
    let under = under_file.to_str().unwrap();
    for args in [
        // Sizes within the sides but beyond what the work allows.
        vec!["basins", "--size", "32768", "--out", &png],
        vec!["basins", "--panel", "100000", "--out", &png],
        vec![
            "figures",
            "--grid",
            "32768",
            "--out-dir",
            &in_dir("figures"),
        ],
        vec!["figures", "--mesh", "3", "--out-dir", &in_dir("figures")],
        vec!["render", "--tile", "0", "--out", &png],
        vec!["render", "--colormap", "jet", "--out", &png],
        vec!["render", "--limits", "p5", "--out", &png],
        vec!["render", "--modes", "vortex,teleport", "--out", &png],
        vec!["figures", "--only", "nope", "--out-dir", &in_dir("figures")],
        vec!["movingai", &map, &scen, "--limit", "0"],
        vec!["movingai", &npz, &scen],
        // Outputs that cannot be written.
        vec!["export", "--out", &in_missing("field.npz")],
        vec![
            "export",
            "--format",
            "csv",
            "--out",
            &in_missing("field.csv"),
        ],
        vec!["render", "--out", &in_missing("field.png")],
        vec!["basins", "--size", "16", "--out", &in_missing("b.png")],
        vec!["view", "--screenshot", &in_missing("v.png")],
        vec!["compare", file.to_str().unwrap(), file.to_str().unwrap()],
        vec!["sweep", "--scenes", "2", "--out-dir", under],
        vec!["figures", "--out-dir", under],
        vec!["movingai", &map, &scen, "--limit", "1", "--out-dir", under],
        // Shards: a shard with nowhere to go, a folder with no shards (this one), or none at all.
        vec!["movingai", &map, &scen, "--shard", "0/2"],
        vec![
            "merge",
            dir.to_str().unwrap(),
            "--out-dir",
            &in_dir("merged"),
        ],
        vec![
            "merge",
            missing.to_str().unwrap(),
            "--out-dir",
            &in_dir("merged"),
        ],
        // No display for the window.
        vec!["view"],
    ] {
        cases.push(case(&args, Expect::BadInput));
    }
    for args in [
        vec!["bench", "--case", "nope"],
        vec!["sweep", "--shapes", "nope"],
        vec!["sweep", "--shard", "2/2", "--out-dir", &in_dir("shards")],
        vec!["sweep", "--shard", "auto", "--out-dir", &in_dir("shards")],
        vec!["export", "--format", "xls", "--out", &npz],
        vec!["--backend", "tpu", "plan"],
    ] {
        cases.push(case(&args, Expect::Clap));
    }
    if vortex_apf::memory::available().is_some_and(|free| free < 24 << 30) {
        // 12 GiB held whole, more than half of what this machine has free.
        cases.push(case(
            &["critical", "--size", "32768x32768"],
            Expect::BadInput,
        ));
    }
    let failures: Vec<String> = cases.iter().filter_map(check).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(!missing.exists(), "a missing folder is not created");
    assert_eq!(walk(&dir), [file], "a refused run writes nothing");
    std::fs::remove_dir_all(dir).unwrap();
}

/// No adapter by the name asked for: every command that needs the GPU fails at run time, in
/// one line that says what to do.
#[test]
fn a_missing_adapter_is_one_line_and_exit_1() {
    let dir = scratch("adapter");
    let in_dir = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let gpu = |args: &[&str]| {
        let mut all = vec!["--backend", "gpu"];
        all.extend(args);
        Case {
            env: vec![("WGPU_ADAPTER_NAME", "no-such-adapter")],
            ..case(&all, Expect::Runtime)
        }
    };
    let cases = [
        gpu(&["export", "--size", "16", "--out", &in_dir("f.npz")]),
        gpu(&[
            "export",
            "--format",
            "csv",
            "--size",
            "16",
            "--out",
            &in_dir("f.csv"),
        ]),
        gpu(&["critical", "--size", "16"]),
        gpu(&["render", "--size", "64", "--out", &in_dir("f.png")]),
        gpu(&["basins", "--size", "8", "--out", &in_dir("b.png")]),
        gpu(&["figures", "--only", "fig4", "--out-dir", &in_dir("figures")]),
        gpu(&["bench", "--case", "paper-2048", "--repetitions", "1"]),
        gpu(&["info"]),
    ];
    let failures: Vec<String> = cases.iter().filter_map(check).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    let files: Vec<_> = walk(&dir);
    assert!(files.is_empty(), "a failed run writes nothing: {files:?}");
    std::fs::remove_dir_all(dir).unwrap();
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(walk(&path));
        } else {
            files.push(path);
        }
    }
    files
}
