//! The layers of `../shared/DESIGN.md` hold: every `crate::` path in a module of the library
//! names a module of its own layer or of a layer below it, and no modules of one layer import
//! each other in a circle. A new top-level module has to be given a layer here.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Each top-level module of `src/` and its layer, lowest first.
const LAYERS: &[(&str, &[&str])] = &[
    ("support", &["memory", "output", "par", "shard"]),
    (
        "model",
        &[
            "astar",
            "bins",
            "field",
            "geometry",
            "map",
            "obstacle_index",
            "planner",
            "random_scene",
            "rng",
            "scene",
        ],
    ),
    (
        "compute",
        &["basins", "critical", "evaluator", "gpu", "grid"],
    ),
    ("render", &["render"]),
    (
        "app",
        &[
            "animate",
            "bench",
            "benchmark",
            "export",
            "figure_file",
            "figures",
            "overlays",
            "render_settings",
            "report",
            "shard_file",
            "sweep",
            "viewer",
        ],
    ),
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|(_, mods)| mods.contains(&module))
}

/// The top-level module each `.rs` file under `src/` belongs to, with the modules it names.
fn imports() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let rel = path.strip_prefix(&src).unwrap();
            let top = rel.iter().next().unwrap().to_string_lossy();
            let module = top.trim_end_matches(".rs").to_string();
            if ["main", "lib", "cmd"].contains(&module.as_str()) {
                continue; // the shells may use anything
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let named = text.split("crate::").skip(1).filter_map(|rest| {
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                (!name.is_empty() && name != module).then_some(name)
            });
            edges.entry(module.clone()).or_default().extend(named);
        }
    }
    edges
}

#[test]
fn every_module_imports_only_its_own_layer_or_lower_ones() {
    let mut wrong = Vec::new();
    for (module, named) in imports() {
        let Some(own) = layer_of(&module) else {
            wrong.push(format!("`{module}` has no layer in tests/layers.rs"));
            continue;
        };
        for dep in named {
            match layer_of(&dep) {
                Some(layer) if layer <= own => {}
                Some(layer) => wrong.push(format!(
                    "{module} ({}) imports {dep} ({})",
                    LAYERS[own].0, LAYERS[layer].0
                )),
                None => wrong.push(format!("{module} names crate::{dep}, which has no layer")),
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn no_modules_import_each_other_in_a_circle() {
    let edges = imports();
    // Peel off modules that import nothing left; whatever remains sits on a cycle.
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
            break;
        }
        for leaf in leaves {
            left.remove(leaf);
        }
    }
    assert!(
        left.is_empty(),
        "modules on an import cycle: {:?}",
        left.keys()
    );
}
