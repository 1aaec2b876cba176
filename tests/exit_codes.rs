//! Exit statuses as documented: 0 success, 1 runtime failure, 2 bad usage or input; and a
//! failed run never leaves a file behind.

use assert_cmd::Command;

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").unwrap()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("vortex-apf-exit-{}-{name}", std::process::id()));
    // A process of an earlier run may have had this id and left its files: start empty.
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn no_adapter_is_a_runtime_failure_for_gpu_and_a_fallback_for_auto() {
    let dir = scratch("adapter");
    let out_file = dir.join("field.npz");
    // No backend wgpu was built with: no adapter at all.
    let gpu = cli()
        .env("WGPU_BACKEND", "metal")
        .args([
            "--backend",
            "gpu",
            "export",
            "--size",
            "16",
            "--out",
            out_file.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&gpu.stderr);
    assert_eq!(gpu.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("mesa-vulkan-drivers"),
        "the message says how to get a driver: {stderr}"
    );
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(!out_file.exists(), "a failed run writes nothing");

    let auto = cli()
        .env("WGPU_ADAPTER_NAME", "no-such-adapter")
        .args([
            "export",
            "--size",
            "16",
            "--out",
            out_file.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&auto.stderr);
    assert_eq!(auto.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.starts_with("warning:") && stderr.contains("CPU"),
        "{stderr}"
    );
    assert!(out_file.exists());
}

#[test]
fn a_failed_run_keeps_the_previous_output() {
    let dir = scratch("keep");
    let csv = dir.join("field.csv");
    std::fs::write(&csv, "old contents").unwrap();
    let out = cli()
        .env("WGPU_BACKEND", "metal")
        .args([
            "--backend",
            "gpu",
            "export",
            "--format",
            "csv",
            "--size",
            "8",
            "--out",
            csv.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "old contents");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        leftovers.len(),
        1,
        "no temporary files remain: {leftovers:?}"
    );
}

#[test]
fn usage_errors_exit_2_without_output() {
    let dir = scratch("usage");
    let missing = dir.join("missing").join("out.png");
    for args in [
        vec!["no-such-command"],
        vec!["plan", "--json", "--mode"],
        vec!["render", "--out", missing.to_str().unwrap()],
        vec![
            "export",
            "--size",
            "0x5",
            "--out",
            dir.join("a.npz").to_str().unwrap(),
        ],
        vec![
            "render",
            "--size",
            "100000x100000",
            "--out",
            dir.join("b.png").to_str().unwrap(),
        ],
        vec!["--backend", "tpu", "plan"],
    ] {
        let out = cli().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing was written"
    );
}

#[test]
fn a_grid_beyond_free_memory_is_refused_before_any_work() {
    // 32768² cells of three f32 arrays held whole (`critical` needs them all at once; `export`
    // streams them): 12 GiB, more than half of what a 24 GiB machine has free.
    let out = cli()
        .args(["critical", "--size", "32768x32768"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("12288 MiB"),
        "the message gives the estimate: {stderr}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn output_into_a_closed_pipe_ends_quietly_with_status_0() {
    use std::process::{Command as Process, Stdio};
    for args in [
        &["plan"][..],
        &["plan", "--json"],
        &["scenes"],
        &["--backend", "cpu", "critical", "--json"],
    ] {
        let mut child = Process::new(assert_cmd::cargo::cargo_bin("vortex-apf"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The reader goes away before the command has written anything.
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(
            !stderr.contains("error") && !stderr.contains("panicked"),
            "{args:?}: {stderr}"
        );
    }
}
