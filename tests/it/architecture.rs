//! What Cargo cannot check about the layout. The layers themselves are crates
//! (`boresight-core` ← `boresight-io` ← `boresight-sim` ← `boresight-app` ← the
//! binary), so an import against the grain does not compile; this checks the rest.

use std::path::{Path, PathBuf};

/// Every `.rs` file of the workspace's sources (`src/` and each crate's `src/`).
fn source_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    walk(&root.join("src"), &mut out);
    for krate in std::fs::read_dir(root.join("crates")).unwrap() {
        walk(&krate.unwrap().path().join("src"), &mut out);
    }
    out.sort();
    out
}

#[test]
fn every_file_opens_with_a_doc_line() {
    let files = source_files();
    assert!(files.len() > 60, "{} files", files.len());
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let first = text.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("//! ") && first.len() > 12,
            "{}: the first line should say what the file is for, got {first:?}",
            file.display()
        );
    }
}

/// The core's manifest names no GUI, command-line, Parquet or HTML crate.
#[test]
fn the_core_depends_on_no_format_or_interface_crate() {
    let manifest =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/core/Cargo.toml"))
            .unwrap();
    let dependencies = manifest
        .split("[dependencies]")
        .nth(1)
        .unwrap()
        .split("\n[")
        .next()
        .unwrap();
    for forbidden in [
        "egui",
        "eframe",
        "clap",
        "parquet",
        "maud",
        "plotters",
        "csv",
        "boresight-",
    ] {
        assert!(
            !dependencies
                .lines()
                .any(|l| l.trim_start().starts_with(forbidden)),
            "boresight-core depends on {forbidden}"
        );
    }
}

/// ARCHITECTURE.md, and the paths it names (`crates/…/x.rs`, `src/…/`).
fn architecture_paths() -> (String, Vec<String>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let mut paths: Vec<String> = text
        .split(|c: char| c == '`' || c.is_whitespace() || c == '(' || c == ')' || c == ',')
        .filter(|word| (word.starts_with("crates/") || word.starts_with("src/")) && word.len() > 4)
        .map(|word| word.trim_end_matches([':', ';', '.']).to_owned())
        .filter(|word| Path::new(word).extension().is_some_and(|e| e == "rs") || word.ends_with('/'))
        .collect();
    paths.sort();
    paths.dedup();
    (text, paths)
}

#[test]
fn every_path_architecture_names_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (_, paths) = architecture_paths();
    assert!(paths.len() > 40, "{} paths named", paths.len());
    for path in paths {
        assert!(
            root.join(&path).exists(),
            "ARCHITECTURE.md names {path}, which does not exist"
        );
    }
}

/// A source file is named by its path, or by its folder's path with the file's own
/// name beside it (`crates/io/src/asterix/`: `cat048.rs`, …).
#[test]
fn architecture_names_every_source_file() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (text, paths) = architecture_paths();
    let mut missing = Vec::new();
    for file in source_files() {
        let relative = file
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        let folder = relative[..relative.len() - name.len()].to_owned();
        let named =
            paths.contains(&relative) || (paths.contains(&folder) && text.contains(&format!("`{name}`")));
        if !named {
            missing.push(relative);
        }
    }
    assert!(missing.is_empty(), "ARCHITECTURE.md does not name: {missing:#?}");
}

/// The top-level module a source file of `crate_src` belongs to (`load` for
/// `load/kinds.rs`, `palette` for `palette.rs`), and the text of every such file.
fn modules_of(crate_src: &Path) -> Vec<(String, String)> {
    source_files()
        .into_iter()
        .filter_map(|file| {
            let module = top_module(&file, crate_src)?;
            (module != "lib").then(|| (module, std::fs::read_to_string(&file).unwrap()))
        })
        .collect()
}

/// The module `file` is part of, below `folder`: `load` for `load/kinds.rs`, `palette`
/// for `palette.rs`.
fn top_module(file: &Path, folder: &Path) -> Option<String> {
    let first = file.strip_prefix(folder).ok()?.components().next()?;
    Some(
        first
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_owned(),
    )
}

/// The modules `text` names as `crate::NAME`.
fn crate_paths(text: &str) -> Vec<String> {
    text.split("crate::")
        .skip(1)
        .map(|rest| {
            rest.chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect()
        })
        .collect()
}

/// Depth-first from `at`: a module met again on the path is an import cycle.
fn visit(
    at: &str,
    edges: &std::collections::BTreeMap<String, std::collections::BTreeSet<String>>,
    path: &mut Vec<String>,
) {
    if let Some(start) = path.iter().position(|m| m == at) {
        panic!("import cycle: {} -> {at}", path[start..].join(" -> "));
    }
    path.push(at.to_owned());
    for next in edges.get(at).into_iter().flatten() {
        visit(next, edges, path);
    }
    path.pop();
}

/// No two top-level modules of the formats crate import each other, directly or
/// through others: each folder (load, tables, report, user_files, output, …) is a
/// layer of its own.
#[test]
fn the_formats_crates_modules_import_in_no_cycle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/io/src");
    let mut edges: std::collections::BTreeMap<String, std::collections::BTreeSet<String>> =
        std::collections::BTreeMap::new();
    let modules = modules_of(&src);
    let names: std::collections::BTreeSet<String> = modules.iter().map(|(m, _)| m.clone()).collect();
    for (module, text) in &modules {
        for used in crate_paths(text) {
            if used != *module && names.contains(&used) {
                edges.entry(module.clone()).or_default().insert(used);
            }
        }
    }
    assert!(edges.values().map(std::collections::BTreeSet::len).sum::<usize>() > 5);
    for module in &names {
        visit(module, &edges, &mut Vec::new());
    }
}

/// In the workbench, no view imports another view, and the side panel imports none:
/// what they share is in `views/common.rs`, `widgets.rs` or `action.rs`.
#[test]
fn no_view_imports_another_and_the_side_panel_imports_none() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/app/src");
    let views = ["results", "sweep", "error_model", "import", "plots"];
    let view_of = |file: &Path| top_module(file, &src.join("views"));
    for file in source_files().into_iter().filter(|f| f.starts_with(&src)) {
        let text = std::fs::read_to_string(&file).unwrap();
        let own = view_of(&file);
        if own.as_deref() == Some("mod") {
            continue; // the dispatch draws every view
        }
        let is_view = own.as_deref().is_some_and(|v| views.contains(&v));
        let is_side_panel = file.ends_with("controls.rs");
        if !(is_view || is_side_panel) {
            continue;
        }
        for view in views {
            let named = text.contains(&format!("views::{view}")) || text.contains(&format!("super::{view}"));
            assert!(
                own.as_deref() == Some(view) || !named,
                "{} imports the {view} view",
                file.display()
            );
        }
    }
}
