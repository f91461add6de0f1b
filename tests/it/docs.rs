//! The user documentation in `docs/` stays in step with the code: every column, export
//! field, verdict and exit status it names is one the code has, and back.

use std::collections::BTreeSet;

fn doc(name: &str) -> String {
    std::fs::read_to_string(format!("{}/docs/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// Every `code` span in `text`.
fn code_spans(text: &str) -> BTreeSet<String> {
    text.split('`').skip(1).step_by(2).map(str::to_owned).collect()
}

#[test]
fn the_input_docs_name_exactly_the_columns_the_loader_accepts() {
    let text = doc("inputs.md");
    let start = text.find("<!-- columns").unwrap();
    let end = text.find("<!-- /columns -->").unwrap();
    let named = code_spans(&text[start..end]);
    let accepted: BTreeSet<String> = boresight_io::load::columns::ACCEPTED_COLUMNS
        .iter()
        .map(|c| (*c).to_owned())
        .collect();
    assert_eq!(
        named, accepted,
        "docs/inputs.md's column section against the loader"
    );
}

#[test]
fn the_export_docs_name_every_column_of_every_export() {
    use boresight_core::error_model::Term;
    use boresight_io::tables::calibrated::CALIBRATED_COLUMNS;
    use boresight_io::tables::export::{FIT_COLUMNS, RESIDUALS_COLUMNS, RESULTS_COLUMNS};
    let named = code_spans(&doc("exports.md"));
    let mut columns: Vec<String> = RESULTS_COLUMNS
        .iter()
        .chain(&CALIBRATED_COLUMNS)
        .map(|c| c.name.to_owned())
        .chain(
            RESIDUALS_COLUMNS
                .iter()
                .chain(&FIT_COLUMNS)
                .map(|c| (*c).to_owned()),
        )
        .collect();
    columns.extend(["range_rate_residual_mps", "excluded", "window", "target"].map(str::to_owned));
    for column in boresight_io::tables::error_model::error_model_columns() {
        // `<term>_se` and the like are documented as the term and the suffix.
        let suffixes = ["_se", "_dof", "_ci95_low", "_ci95_high", "_t", "_p", "_verdict"];
        let term = Term::ALL
            .iter()
            .find(|t| suffixes.iter().any(|s| column == format!("{}{s}", t.name())));
        match term {
            Some(term) => {
                assert!(named.contains(term.name()), "{}", term.name());
                let suffix = &column[term.name().len()..];
                assert!(named.contains(suffix), "{column}: suffix {suffix}");
            }
            _ => columns.push(column),
        }
    }
    for column in columns {
        assert!(
            named.contains(&column),
            "docs/exports.md does not name `{column}`"
        );
    }
}

#[test]
fn the_verdicts_and_exit_statuses_are_the_ones_the_code_gives() {
    use boresight_core::stats::Verdict;
    let verdicts = doc("verdicts.md");
    for verdict in [
        Verdict::Reference,
        Verdict::Biased,
        Verdict::Unbiased,
        Verdict::Undetermined,
    ] {
        assert!(
            verdicts.contains(&format!("**{}**", verdict.as_str())),
            "{}",
            verdict.as_str()
        );
    }
    let cli = doc("command-line.md");
    for status in [
        0,
        boresight::cli::EXIT_LOAD_ERROR,
        boresight::cli::EXIT_ANALYSIS_ERROR,
        boresight::cli::EXIT_WRITE_ERROR,
        boresight::cli::EXIT_SOME_TRIALS_FAILED,
        boresight::cli::EXIT_USAGE,
    ] {
        assert!(cli.contains(&format!("\n| {status} |")), "exit status {status}");
    }
}

#[test]
fn the_readme_links_every_docs_page_and_every_link_resolves() {
    let root = env!("CARGO_MANIFEST_DIR");
    let readme = std::fs::read_to_string(format!("{root}/README.md")).unwrap();
    assert!(readme.contains("docs/README.md"));
    let index = doc("README.md");
    for entry in std::fs::read_dir(format!("{root}/docs")).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name().to_string_lossy().into_owned();
        // A folder (docs/dev/) is linked through a page inside it.
        let link = if entry.path().is_dir() {
            format!("]({name}/")
        } else {
            format!("]({name})")
        };
        if name != "README.md" {
            assert!(index.contains(&link), "docs/README.md does not link {name}");
        }
    }
    // Every relative link in the docs (docs/dev/ too) points to a file that exists.
    let docs = std::path::Path::new(root).join("docs");
    let dev = docs.join("dev");
    for folder in [&docs, &dev] {
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            for link in text.split("](").skip(1) {
                let target = link.split(')').next().unwrap().split('#').next().unwrap();
                if !target.is_empty() && !target.starts_with("http") {
                    assert!(
                        folder.join(target).exists(),
                        "{}: broken link {target}",
                        path.display()
                    );
                }
            }
        }
    }
}
