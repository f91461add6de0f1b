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
