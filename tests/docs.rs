//! The documentation's promises, tested, so README.md and the book in `docs/` cannot drift from
//! the program they describe:
//!
//! - every ```` ```console ```` block of README.md and `docs/` runs (trycmd): each
//!   `$ vortex-apf …` line is run and its output compared with what the page shows (`...` on a
//!   line of its own and `[..]` within a line stand for output that varies). Each page runs in
//!   a scratch folder of its own under `target/docs-examples/run-PID/`, where `tests/`,
//!   `assets/`, `docs/` and `python/` are links to the repository's and the files beside the
//!   page are linked in too, so a page can name `my-scene.toml` and write `field.png` without
//!   touching the checkout. `TRYCMD=overwrite` writes the outputs the commands gave back into
//!   the pages;
//! - `docs/reference/cli.md` is every command's `--help`, generated from the binary, so a changed
//!   flag fails here until `UPDATE_DOCS=1 cargo test --release --test docs` rewrites the page;
//! - every scene key in `docs/reference/scene.md` with a bad value is given that value and must
//!   be refused with the documented message, by the real loader (`--set`, then `plan`);
//! - the tutorial's scene, shown on its page, is the file `docs/tutorial/my-scene.toml`;
//! - every relative link and image in README.md and `docs/` names a file that exists (in the
//!   book, one under `docs/`, which is all mdBook copies), and `docs/SUMMARY.md` lists every page
//!   of the book.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn binary() -> PathBuf {
    trycmd::cargo::cargo_bin("vortex-apf")
}

/// README.md and every Markdown page under `docs/`, as paths relative to the root, sorted.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> = fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for path in entries {
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    let root = root();
    let mut all = vec![root.join("README.md")];
    walk(&root.join("docs"), &mut all);
    all.into_iter()
        .map(|p| p.strip_prefix(&root).unwrap().to_path_buf())
        .collect()
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// Whether a page holds a block trycmd runs (```` ```console ```` or ```` ```trycmd ````).
/// trycmd also runs a fence with no language at all, so a page must tag every block it shows.
fn has_examples(text: &str) -> bool {
    text.lines().any(|l| {
        let l = l.trim_start();
        l.starts_with("```console") || l.starts_with("```trycmd")
    })
}

/// The info string of a fence line (what follows its backticks), or `None` when the line is no
/// fence: CommonMark's rule, at most three spaces of indent, three backticks or more, and no
/// backtick in what follows (so a line that begins with an inline span such as ```` ```sh ````
/// is prose).
fn fence(line: &str) -> Option<&str> {
    let indent = line.len() - line.trim_start_matches(' ').len();
    let t = &line[indent..];
    let ticks = t.len() - t.trim_start_matches('`').len();
    let info = &t[ticks..];
    (indent <= 3 && ticks >= 3 && !info.contains('`')).then_some(info.trim())
}

#[test]
fn every_fence_names_its_language() {
    // trycmd would take an untagged fence for commands; mdBook would not highlight it.
    let mut bad = Vec::new();
    for page in pages() {
        let mut inside = false;
        for (n, line) in read(&root().join(&page)).lines().enumerate() {
            if let Some(info) = fence(line) {
                if !inside && info.is_empty() {
                    bad.push(format!("{}:{}", page.display(), n + 1));
                }
                inside = !inside;
            }
        }
    }
    assert!(bad.is_empty(), "code fences without a language: {bad:?}");
}

#[test]
fn examples_run() {
    let root = root();
    // One folder per run, so that two test runs at once (two checkouts' CI, or a developer's
    // run beside another) never see each other's files; it is removed when every example passed.
    let scratch = root
        .join("target/docs-examples")
        .join(format!("run-{}", std::process::id()));
    let _ = fs::remove_dir_all(&scratch);
    fs::create_dir_all(&scratch).unwrap();
    let runtime = scratch.join("runtime");
    fs::create_dir_all(&runtime).unwrap();

    let cases = trycmd::TestCases::new();
    cases
        .register_bin("vortex-apf", binary())
        // Mesa's drivers complain on stderr when there is no runtime folder.
        .env("XDG_RUNTIME_DIR", runtime.to_string_lossy())
        .timeout(std::time::Duration::from_secs(120));

    let mut copies = Vec::new();
    for page in pages() {
        let text = read(&root.join(&page));
        if !has_examples(&text) {
            continue;
        }
        let flat = page.to_string_lossy().replace(['/', '\\'], "__");
        let copy = scratch.join(&flat);
        fs::write(&copy, &text).unwrap();
        // The page's working folder: `NAME.in` beside `NAME.md` is where trycmd runs it.
        let work = copy.with_extension("in");
        fs::create_dir_all(&work).unwrap();
        for top in ["tests", "assets", "docs", "python"] {
            link(&root.join(top), &work.join(top));
        }
        let folder = root.join(&page).parent().unwrap().to_path_buf();
        for entry in fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap();
            let is_page = path.extension().is_some_and(|e| e == "md");
            if path.is_file() && !is_page && !work.join(name).exists() {
                link(&path, &work.join(name));
            }
        }
        cases.case(&copy);
        copies.push((copy, root.join(&page)));
    }
    assert!(!copies.is_empty(), "no page holds a console example");
    cases.run();

    if std::env::var("TRYCMD").is_ok_and(|m| m == "overwrite") {
        for (copy, page) in &copies {
            fs::copy(copy, page).unwrap();
        }
    }
    let _ = fs::remove_dir_all(&scratch);
}

#[cfg(unix)]
fn link(from: &Path, to: &Path) {
    std::os::unix::fs::symlink(from, to)
        .unwrap_or_else(|e| panic!("cannot link {} to {}: {e}", to.display(), from.display()));
}

#[cfg(not(unix))]
fn link(from: &Path, to: &Path) {
    if from.is_dir() {
        panic!("the docs' examples link folders, which needs a Unix");
    }
    fs::copy(from, to).unwrap();
}

/// Runs the binary with these arguments; stdout and stderr.
fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(binary())
        .args(args)
        .current_dir(root())
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("the vortex-apf binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The commands `vortex-apf --help` lists, in its order.
fn commands(top_help: &str) -> Vec<String> {
    let mut listed = Vec::new();
    let mut inside = false;
    for line in top_help.lines() {
        if line.starts_with("Commands:") {
            inside = true;
        } else if inside {
            match line.split_whitespace().next() {
                Some(name) if line.starts_with("  ") => {
                    if name != "help" {
                        listed.push(name.to_string());
                    }
                }
                _ => break,
            }
        }
    }
    listed
}

fn cli_reference() -> String {
    let (code, top, _) = run(&["--help"]);
    assert_eq!(code, 0, "vortex-apf --help failed");
    let mut page = String::from(
        "# Command-line reference\n\n\
         Every command's `--help`, as the program prints it. This page is generated: \
         `UPDATE_DOCS=1 cargo test --release --test docs` writes it again, and the test fails \
         while it differs from the binary. The options every command takes (`--scene`, `--set`, \
         `--backend`) are described in the [overview](index.md); scene keys in \
         [scene files](scene.md); what `--json` prints in [outputs](outputs.md).\n\n\
         ## vortex-apf\n\n```text\n",
    );
    page.push_str(top.trim_end());
    page.push_str("\n```\n");
    for name in commands(&top) {
        let (code, help, _) = run(&[&name, "--help"]);
        assert_eq!(code, 0, "vortex-apf {name} --help failed");
        page.push_str(&format!("\n## vortex-apf {name}\n\n```text\n"));
        page.push_str(help.trim_end());
        page.push_str("\n```\n");
    }
    page
}

#[test]
fn cli_reference_is_current() {
    let path = root().join("docs/reference/cli.md");
    let generated = cli_reference();
    if std::env::var_os("UPDATE_DOCS").is_some() {
        fs::write(&path, &generated).unwrap();
        return;
    }
    let written = fs::read_to_string(&path).unwrap_or_default();
    assert!(
        written == generated,
        "docs/reference/cli.md is not what `vortex-apf … --help` prints now: rewrite it with \
         `UPDATE_DOCS=1 cargo test --release --test docs`"
    );
}

/// The cells of each row of the tables in `text` whose header row begins with `| key |`.
fn key_rows(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let mut header: Option<Vec<String>> = None;
    for line in text.lines() {
        let line = line.trim();
        if !line.starts_with('|') {
            header = None;
            continue;
        }
        if line.chars().all(|c| matches!(c, '|' | '-' | ':' | ' ')) {
            continue; // the row under the header
        }
        let cells: Vec<String> = line
            .trim_matches('|')
            .split(" | ")
            .map(|c| c.trim().to_string())
            .collect();
        match &header {
            None if cells.first().is_some_and(|c| c == "key") => header = Some(cells),
            None => {}
            Some(h) => {
                assert_eq!(cells.len(), h.len(), "a row of the key table: {line}");
                rows.push(cells);
            }
        }
    }
    rows
}

fn unquote(cell: &str) -> &str {
    cell.trim().trim_matches('`')
}

#[test]
fn scene_keys_refuse_their_documented_bad_values() {
    let text = read(&root().join("docs/reference/scene.md"));
    let rows = key_rows(&text);
    assert!(
        rows.len() >= 30,
        "the key table has only {} rows",
        rows.len()
    );
    let mut checked = 0;
    let mut wrong = Vec::new();
    for row in &rows {
        // key | type | default | range | try | error
        let key = unquote(&row[0]);
        let (try_cell, message) = (&row[4], &row[5]);
        if try_cell == "–" {
            continue;
        }
        let args: Vec<&str> = unquote(try_cell).split_whitespace().collect();
        let mut argv = args.clone();
        argv.push("plan");
        let (code, _, stderr) = run(&argv);
        let shown = shown_key(key);
        let expected = format!("key `{shown}`: {message}");
        let line = stderr
            .lines()
            .find(|l| l.starts_with("error: "))
            .unwrap_or("");
        if code != 2 || !line.contains(&expected) {
            wrong.push(format!(
                "`{}` should say `{expected}`, exit 2; it said `{line}`, exit {code}",
                args.join(" ")
            ));
        }
        checked += 1;
    }
    assert!(checked >= 25, "only {checked} bad values checked");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The keys the loader takes in one section, as its refusal of an unknown key lists them
/// (`expected one of `a`, `b``, or `expected `a` or `b``).
fn loader_keys(scene: &str, prefix: &str) -> Vec<String> {
    let assignment = format!("{prefix}no_such_key=1");
    let (code, _, stderr) = run(&["--scene", scene, "--set", &assignment, "plan"]);
    assert_eq!(code, 2, "{assignment}: {stderr}");
    let listed = stderr
        .split_once("expected ")
        .unwrap_or_else(|| panic!("{assignment}: no list of keys in `{stderr}`"))
        .1;
    listed
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|key| format!("{prefix}{key}"))
        .collect()
}

#[test]
fn every_key_the_loader_takes_is_in_the_table() {
    let text = read(&root().join("docs/reference/scene.md"));
    let documented: Vec<String> = key_rows(&text)
        .iter()
        .map(|row| unquote(&row[0]).to_string())
        .collect();
    // The sections are tables of keys, not keys: their own keys are listed below.
    let sections = [
        "gains",
        "field",
        "planner",
        "obstacles",
        "render",
        "map",
        "robot",
        "robots",
        "swarm",
    ];
    let mut keys = loader_keys("sarog", "");
    for section in ["gains", "field", "planner", "render"] {
        keys.extend(loader_keys("sarog", &format!("{section}.")));
    }
    keys.extend(loader_keys("tb3-world", "map."));
    keys.extend(loader_keys("sarog", "obstacles.0."));
    keys.extend(loader_keys("sarog", "robot."));
    keys.extend(loader_keys("swap", "robots.0."));
    keys.extend(loader_keys("sarog", "swarm."));
    let missing: Vec<&String> = keys
        .iter()
        .filter(|k| !sections.contains(&k.as_str()) && !documented.contains(k))
        .collect();
    assert!(keys.len() > 40, "only {} keys found", keys.len());
    assert!(
        missing.is_empty(),
        "keys missing from the table: {missing:?}"
    );
}

/// How an error names a key: `obstacles.0.radius` is `obstacles[0].radius` there.
fn shown_key(key: &str) -> String {
    let parts: Vec<&str> = key.split('.').collect();
    match parts.as_slice() {
        [list @ ("obstacles" | "robots"), n, rest @ ..]
            if n.chars().all(|c| c.is_ascii_digit()) =>
        {
            let mut s = format!("{list}[{n}]");
            for r in rest {
                s.push('.');
                s.push_str(r);
            }
            s
        }
        _ => key.to_string(),
    }
}

#[test]
fn tutorial_scene_is_the_file_beside_it() {
    let page = read(&root().join("docs/tutorial/index.md"));
    let file = read(&root().join("docs/tutorial/my-scene.toml"));
    let block = fenced_blocks(&page, "toml")
        .into_iter()
        .next()
        .expect("the tutorial shows its scene in a ```toml block");
    assert_eq!(
        block, file,
        "the tutorial's scene block and my-scene.toml differ"
    );
    let (code, _, stderr) = run(&["--scene", "docs/tutorial/my-scene.toml", "plan"]);
    assert_eq!(code, 0, "the tutorial's scene does not load: {stderr}");
}

/// The contents of every fenced block in `text` whose language is `lang`.
fn fenced_blocks(text: &str, lang: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    // Inside a block: whether it is one of `lang`'s, and its lines so far.
    let mut current: Option<(bool, String)> = None;
    for line in text.lines() {
        match &mut current {
            Some((wanted, body)) if fence(line).is_some() => {
                if *wanted {
                    blocks.push(std::mem::take(body));
                }
                current = None;
            }
            Some((_, body)) => {
                body.push_str(line);
                body.push('\n');
            }
            None if fence(line).is_some() => {
                let info = fence(line).unwrap_or_default();
                let wanted = info.split([',', ' ']).next() == Some(lang);
                current = Some((wanted, String::new()));
            }
            None => {}
        }
    }
    blocks
}

/// Markdown with fenced blocks and inline code spans blanked out, so that what they show is
/// not taken for links.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for line in text.lines() {
        if let Some(info) = fence(line) {
            // An opening fence may carry a language; a closing one carries nothing.
            if !inside || info.is_empty() {
                inside = !inside;
            }
            out.push('\n');
            continue;
        }
        if inside {
            out.push('\n');
            continue;
        }
        out.push_str(&blank_code_spans(line));
        out.push('\n');
    }
    out
}

/// A line with its inline code spans blanked: a span opens with a run of backticks and closes
/// with the next run of the same length.
fn blank_code_spans(line: &str) -> String {
    let chars: Vec<char> = line.chars().collect();
    let mut out = String::new();
    let mut open: Option<usize> = None;
    let mut i = 0;
    while i < chars.len() {
        if chars[i] == '`' {
            let run = chars[i..].iter().take_while(|&&c| c == '`').count();
            match open {
                None => open = Some(run),
                Some(n) if n == run => open = None,
                Some(_) => {}
            }
            out.extend(std::iter::repeat_n(' ', run));
            i += run;
        } else {
            out.push(if open.is_some() { ' ' } else { chars[i] });
            i += 1;
        }
    }
    out
}

/// Link and image targets in a page's prose: `[..](target)`, `![..](target)` and
/// `<img src="target">`.
fn targets(text: &str) -> Vec<String> {
    let text = prose(text);
    let mut found = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while i + 1 < bytes.len() {
        if bytes[i] == b']' && bytes[i + 1] == b'(' {
            let rest = &text[i + 2..];
            if let Some(end) = rest.find(')') {
                let t = rest[..end].split_whitespace().next().unwrap_or("");
                found.push(t.to_string());
            }
        }
        i += 1;
    }
    for part in text.split("src=\"").skip(1) {
        if let Some(end) = part.find('"') {
            found.push(part[..end].to_string());
        }
    }
    found
}

/// The anchors of a page's headings, as mdBook and GitHub make them: lower case, spaces to
/// hyphens, other punctuation dropped.
fn headings(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        if let Some(info) = fence(line) {
            if !inside || info.is_empty() {
                inside = !inside;
            }
            continue;
        }
        let Some(title) = line.strip_prefix('#').filter(|_| !inside) else {
            continue;
        };
        let slug = title
            .trim_start_matches('#')
            .trim()
            .chars()
            .filter_map(|c| match c {
                ' ' => Some('-'),
                c if c.is_alphanumeric() || c == '-' || c == '_' => c.to_lowercase().next(),
                _ => None,
            })
            .collect();
        found.push(slug);
    }
    found
}

/// A path with its `.` and `..` parts resolved, without touching the file system.
fn normalize(path: &Path) -> PathBuf {
    path.components().fold(PathBuf::new(), |mut p, c| {
        match c {
            std::path::Component::ParentDir => {
                p.pop();
            }
            std::path::Component::CurDir => {}
            other => p.push(other),
        }
        p
    })
}

#[test]
fn relative_links_and_images_resolve() {
    let root = root();
    let mut broken = Vec::new();
    let mut count = 0;
    for page in pages() {
        let text = read(&root.join(&page));
        let folder = root.join(&page).parent().unwrap().to_path_buf();
        for target in targets(&text) {
            if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let (file, anchor) = match target.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (target.as_str(), None),
            };
            count += 1;
            let resolved = if file.is_empty() {
                root.join(&page)
            } else {
                folder.join(file)
            };
            if let Some(anchor) = anchor {
                let headed = resolved.extension().is_some_and(|e| e == "md")
                    && resolved.exists()
                    && !headings(&read(&resolved)).iter().any(|h| h == anchor);
                if headed {
                    broken.push(format!("{}: {target} (no such heading)", page.display()));
                }
            }
            if !resolved.exists() {
                broken.push(format!("{}: {target}", page.display()));
            }
            // mdBook copies only what is under docs/, so the book's own links stay inside it.
            if page.starts_with("docs") && !normalize(&resolved).starts_with(root.join("docs")) {
                broken.push(format!("{}: {target} (outside docs/)", page.display()));
            }
        }
    }
    assert!(count >= 20, "only {count} relative links found");
    assert!(
        broken.is_empty(),
        "links that go nowhere:\n{}",
        broken.join("\n")
    );
}

#[test]
fn summary_lists_every_page() {
    let root = root();
    let summary = read(&root.join("docs/SUMMARY.md"));
    let listed: Vec<String> = targets(&summary);
    let mut missing = Vec::new();
    for page in pages() {
        let Ok(rel) = page.strip_prefix("docs") else {
            continue;
        };
        let rel = rel.to_string_lossy().replace('\\', "/");
        if rel == "SUMMARY.md" {
            continue;
        }
        if !listed.iter().any(|l| l == &rel) {
            missing.push(rel);
        }
    }
    assert!(
        missing.is_empty(),
        "pages SUMMARY.md does not list: {missing:?}"
    );
}
