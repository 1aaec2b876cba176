//! What Cargo cannot check about the layers of `../shared/DESIGN.md`.
//!
//! Cargo already refuses an import that runs upward: each layer is a crate (model, gpu, render,
//! then viewer, study, figures and bench, then the CLI and window of this package), and a crate
//! can only name the crates it depends on. Two rules are left: the model, the study crate, the
//! page and the Python module pull in no desktop (or, for the model and the studies, GPU) crate
//! through any dependency, and inside each crate no top-level modules import each other in a
//! circle (test modules aside).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The crates below the app, each with its own `src/`.
const CRATES: &[&str] = &[
    "crates/vortex-apf-model",
    "crates/vortex-apf-gpu",
    "crates/vortex-apf-render",
    "crates/vortex-apf-viewer",
    "crates/vortex-apf-study",
    "crates/vortex-apf-figures",
    "crates/vortex-apf-bench",
];

/// Every package in `package`'s normal (not dev, not build) dependency tree, one name a line.
fn dependency_names(package: &str, extra: &[&str]) -> BTreeSet<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args(["tree", "-p", package, "-e", "normal", "--prefix", "none"])
        .args(["--format", "{p}"])
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree runs");
    assert!(
        output.status.success(),
        "cargo tree -p {package} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|line| line.split_whitespace().next())
        .map(str::to_string)
        .collect()
}

fn assert_none_of(package: &str, extra: &[&str], forbidden: &[&str]) {
    let names = dependency_names(package, extra);
    assert!(
        names.contains(package),
        "cargo tree did not list {package} itself"
    );
    let found: Vec<_> = forbidden.iter().filter(|f| names.contains(**f)).collect();
    assert!(found.is_empty(), "{package} depends on {found:?}");
}

#[test]
fn the_model_depends_on_no_gpu_window_or_terminal_crate() {
    let forbidden = ["wgpu", "winit", "clap", "indicatif", "vortex-apf-gpu"];
    assert_none_of("vortex-apf-model", &[], &forbidden);
    assert_none_of("vortex-apf-model", &["--no-default-features"], &["rayon"]);
}

#[test]
fn the_studies_depend_on_no_gpu_window_or_terminal_crate() {
    // They compute and summarise; their charts are drawn by the figures crate.
    let forbidden = ["wgpu", "winit", "clap", "indicatif", "vortex-apf-gpu"];
    assert_none_of("vortex-apf-study", &[], &forbidden);
    assert_none_of("vortex-apf-study", &["--no-default-features"], &["rayon"]);
}

#[test]
fn the_figures_depend_on_no_window_or_terminal_crate() {
    let forbidden = ["winit", "clap", "indicatif", "ctrlc", "vortex-apf"];
    assert_none_of("vortex-apf-figures", &[], &forbidden);
}

#[test]
fn the_page_depends_on_no_window_or_terminal_crate() {
    let forbidden = [
        "winit",
        "clap",
        "indicatif",
        "vortex-apf",
        "nv-flip",
        "rayon",
    ];
    let wasm = ["--target", "wasm32-unknown-unknown"];
    assert_none_of("vortex-apf-web", &wasm, &forbidden);
}

/// The `.rs` files under `dir`, recursively.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    files
}

/// The names that follow `prefix` in `text` (`crate::NAME`, `super::NAME`).
fn names_after<'a>(text: &'a str, prefix: &'a str) -> impl Iterator<Item = String> + 'a {
    text.split(prefix).skip(1).filter_map(|rest| {
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        (!name.is_empty() && name != "super").then_some(name)
    })
}

/// A file's code as the build sees it: without comments (a doc link is not an import) and
/// without its test module, which by this project's habit closes the file and may reach anywhere
/// in its crate.
fn code_of(text: &str) -> String {
    let code = text.split("#[cfg(test)]").next().unwrap_or_default();
    code.lines()
        .filter(|line| !line.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// For one crate's `src/`: each top-level module and the top-level modules it names, by
/// `crate::` paths anywhere and by the `super::` paths that climb to the crate root.
fn imports(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for path in rust_files(src) {
        let rel = path.strip_prefix(src).unwrap();
        let top = rel.iter().next().unwrap().to_string_lossy();
        let module = top.trim_end_matches(".rs").to_string();
        if ["main", "lib", "cmd"].contains(&module.as_str()) {
            continue; // the root and the shell may use anything
        }
        let text = code_of(&std::fs::read_to_string(&path).unwrap());
        // `super::` from a top-level file, `super::super::` from a file one folder down, names
        // a sibling at the crate root (a `mod.rs` counts as its folder).
        let depth = rel.components().count() - usize::from(rel.ends_with("mod.rs"));
        let to_root = "super::".repeat(depth);
        let named = names_after(&text, "crate::").chain(names_after(&text, &to_root));
        let named: Vec<_> = named.filter(|n| *n != module).collect();
        edges.entry(module).or_default().extend(named);
    }
    edges
}

/// The modules left after peeling off, again and again, those that import nothing left.
fn modules_on_cycles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<String> {
    let mut left: BTreeMap<&str, BTreeSet<&str>> = edges
        .iter()
        .map(|(m, deps)| (m.as_str(), deps.iter().map(String::as_str).collect()))
        .collect();
    loop {
        let leaves: Vec<&str> = left
            .iter()
            .filter(|(_, deps)| deps.iter().all(|d| !left.contains_key(d)))
            .map(|(m, _)| *m)
            .collect();
        if leaves.is_empty() {
            return left.keys().map(|m| m.to_string()).collect();
        }
        for leaf in leaves {
            left.remove(leaf);
        }
    }
}
#[test]
fn the_python_module_depends_on_no_window_or_terminal_crate() {
    // It is a shell over the library crates, as the CLI is, and never over the CLI's package.
    let forbidden = ["winit", "clap", "indicatif", "ctrlc", "vortex-apf"];
    assert_none_of("vortex-apf-python", &[], &forbidden);
}

#[test]
fn no_modules_of_a_crate_import_each_other_in_a_circle() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let crates = CRATES.iter().copied().chain([".", "web", "python"]);
    let mut wrong = Vec::new();
    for krate in crates {
        let edges = imports(&root.join(krate).join("src"));
        assert!(!edges.is_empty(), "found no modules in {krate}/src");
        let cycle = modules_on_cycles(&edges);
        if !cycle.is_empty() {
            wrong.push(format!("{krate}: {}", cycle.join(", ")));
        }
    }
    assert!(wrong.is_empty(), "modules on an import cycle: {wrong:?}");
}
