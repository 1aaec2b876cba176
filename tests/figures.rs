//! The figure set: small versions of every figure against reference PNGs
//! (tests/snapshots/figure_*.png, compared like the other snapshots), and the `figures` command's
//! files, report and errors. The field grids come from the CPU so that only the drawing depends
//! on the adapter; run with WGPU_BACKEND=vulkan (lavapipe) or WGPU_BACKEND=gl (llvmpipe).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use assert_cmd::prelude::*;
use common::{check_snapshot, gpu};
use vortex_apf::evaluator::Backend;
use vortex_apf::figures::study::Study;
use vortex_apf::figures::{catalog, FigureOptions, Painter};
use vortex_apf::Scene;

/// Small panels and coarse grids: every figure in a fraction of a second.
fn small() -> FigureOptions {
    FigureOptions {
        size: (400, 300),
        grid: 128,
        mesh: 64,
        ..FigureOptions::default()
    }
}

fn snapshot(stem: &str) {
    let painter = Painter::on(gpu(), Backend::Cpu);
    let study = Study::new(&Scene::default_scene());
    let spec = catalog()
        .into_iter()
        .find(|s| s.stem() == stem)
        .unwrap_or_else(|| panic!("no figure {stem}"));
    let image = (spec.draw)(&painter, &study, &small()).unwrap();
    check_snapshot(&format!("figure_{stem}"), &image);
}

#[test]
fn fig1_attractive() {
    snapshot("fig1_attractive");
}

#[test]
fn fig2_repulsive() {
    snapshot("fig2_repulsive");
}

#[test]
fn fig3_total() {
    snapshot("fig3_total");
}

#[test]
fn fig4_sarog_minimum() {
    snapshot("fig4_sarog_minimum");
}

#[test]
fn fig5_vortex_direction() {
    snapshot("fig5_vortex_direction");
}

#[test]
fn fig6_configuration() {
    snapshot("fig6_configuration");
}

#[test]
fn fig7_conventional() {
    snapshot("fig7_conventional");
}

#[test]
fn fig8_vortex() {
    snapshot("fig8_vortex");
}

#[test]
fn comparison() {
    snapshot("comparison");
}

#[test]
fn flow() {
    snapshot("flow");
}

#[test]
fn basins() {
    snapshot("basins");
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("vortex-apf-figures-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn figures_command(out_dir: &Path) -> Command {
    let mut cmd = Command::cargo_bin("vortex-apf").unwrap();
    cmd.args([
        "--backend",
        "cpu",
        "figures",
        "--size",
        "320x240",
        "--grid",
        "64",
    ])
    .args(["--mesh", "32", "--out-dir"])
    .arg(out_dir);
    cmd
}

#[test]
fn the_command_writes_every_figure_and_a_self_contained_report() {
    let root = scratch("report");
    let dir = root.join("made/on/demand");
    let output = figures_command(&dir).arg("--report").output().unwrap();
    common::assert_succeeded(&output);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut expected: Vec<String> = catalog().iter().map(|s| s.file.to_string()).collect();
    expected.push("report.html".into());
    expected.push("animation.gif".into());
    expected.sort();
    // Written atomically: no temporary files are left beside them.
    assert_eq!(names, expected);
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert_eq!(
        page.matches("<img src=\"data:image/png;base64,").count(),
        catalog().len()
    );
    assert!(page.contains("<td>conventional</td><td>—</td><td>trapped</td>"));
    assert!(page.contains("Figure 8. Paths of APF with the vortex field"));
    // The animation is embedded too, and is a GIF.
    assert_eq!(
        page.matches("<img src=\"data:image/gif;base64,R0lGOD")
            .count(),
        1
    );
    assert!(page.contains("The flow: conventional against vortex"));
    // In catalog order, though the remedies' figures are drawn after the others.
    let places: Vec<usize> = catalog()
        .iter()
        .map(|spec| {
            let title = spec.title.replace('&', "&amp;");
            page.find(&title)
                .unwrap_or_else(|| panic!("no {title:?} in the report"))
        })
        .collect();
    assert!(places.windows(2).all(|w| w[0] < w[1]), "{places:?}");
    remedies_table_holds_every_remedy(&page);
    std::fs::remove_dir_all(root).unwrap();
}

/// The report's remedies table: a row per remedy, a column per scene, the navigation function
/// left out where it is not defined, and the harmonic field trapping nowhere.
fn remedies_table_holds_every_remedy(page: &str) {
    let start = page.find("<h2>Remedies</h2>").expect("a Remedies section");
    let table = &page[start..start + page[start..].find("</table>").unwrap()];
    let row = |label: &str| -> Vec<String> {
        let at = table
            .find(&format!("<tr><td><code>{label}</code></td>"))
            .unwrap_or_else(|| panic!("no row {label} in {table}"));
        let end = at + table[at..].find("</tr>").unwrap();
        table[at..end]
            .split("<td class=\"n\">")
            .skip(1)
            .map(|c| c.trim_end_matches("</td>").to_string())
            .collect()
    };
    for label in [
        "conventional",
        "vortex-auto",
        "ge-cui",
        "conventional+random-walk",
        "conventional+guided",
    ] {
        assert_eq!(row(label).len(), 4, "{label}");
    }
    let navigation = row("navigation");
    assert_eq!(navigation[1], "does not apply", "u-trap has polygons");
    assert_eq!(navigation[3], "does not apply", "tb3-world is a map");
    assert!(navigation[0].starts_with("reached"), "{}", navigation[0]);
    for cell in row("harmonic") {
        assert!(cell.contains("trapped 0.0%"), "harmonic: {cell}");
    }
}

#[test]
fn only_draws_the_figures_named() {
    let dir = scratch("only");
    let output = figures_command(&dir)
        .args([
            "--only",
            "fig6,comparison",
            "--azimuth",
            "-30",
            "--clip",
            "p95",
            "--timings",
        ])
        .output()
        .unwrap();
    common::assert_succeeded(&output);
    // --timings names each figure drawn, in the order drawn, with its seconds.
    let stderr = String::from_utf8_lossy(&output.stderr);
    let timed: Vec<&str> = stderr
        .lines()
        .filter(|line| line.contains(" s  "))
        .filter_map(|line| line.split_whitespace().last())
        .filter(|name| name.ends_with(".png"))
        .collect();
    assert_eq!(timed, ["fig6_configuration.png", "comparison.png"]);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["comparison.png", "fig6_configuration.png"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_one_line_and_exit_status_2() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, b"").unwrap();
    // A file where the folder should be, then arguments that parse but make no sense.
    let cases: [(&[&str], &str); 5] = [
        (&[], "output folder"),
        (&["--only", "fig9"], "no figure `fig9`"),
        (&["--elevation", "95"], "elevation 95"),
        (&["--clip", "lots"], "clip `lots`"),
        (&["--size", "0x10"], "size"),
    ];
    for (args, message) in cases {
        let out = if args.is_empty() {
            file.clone()
        } else {
            dir.join("out")
        };
        let output = figures_command(&out).args(args).output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error")).collect();
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            errors.len() == 1 && errors[0].contains(message),
            "{args:?}: {stderr}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
