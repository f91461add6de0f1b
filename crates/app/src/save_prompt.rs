//! Where a save goes when no file dialog can open, and the question before a save
//! replaces an existing file. Every save asks for its own path: the workbench never
//! writes to a path typed for opening.

use std::path::{Path, PathBuf};

use crate::palette;

/// What a save prompt is asking.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Type the path to write.
    Choosing,
    /// The path exists: replace it?
    ConfirmReplace,
}

/// A save waiting for its path or for the user's word to replace a file.
#[derive(Debug, Clone)]
pub struct SavePrompt<T> {
    /// What is being saved.
    pub target: T,
    /// What the title says is being saved ("the results table").
    pub what: &'static str,
    pub path: String,
    pub stage: Stage,
    /// Why the last path was refused.
    pub error: Option<String>,
}

/// What the user answered.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Answer {
    /// Write to this path (asking again if it exists).
    Save(PathBuf),
    /// Write to this path, replacing the file there.
    Replace(PathBuf),
    Cancel,
}

impl<T> SavePrompt<T> {
    #[must_use]
    pub fn choosing(target: T, what: &'static str, path: &Path) -> Self {
        SavePrompt {
            target,
            what,
            path: path.display().to_string(),
            stage: Stage::Choosing,
            error: None,
        }
    }
}

/// The first of `name`, `name-2`, `name-3`, … in `folder` that names no file: a
/// suggestion that replaces nothing.
#[must_use]
pub(crate) fn suggested_path(folder: &Path, name: &str) -> PathBuf {
    let (stem, extension) = split_name(name);
    (1..1000)
        .map(|k| {
            let candidate = if k == 1 {
                name.to_owned()
            } else {
                format!("{stem}-{k}{extension}")
            };
            folder.join(candidate)
        })
        .find(|path| !path.exists())
        .unwrap_or_else(|| folder.join(name))
}

/// `trial.boresight.json` → (`trial`, `.boresight.json`): the suffix after the first dot.
fn split_name(name: &str) -> (&str, &str) {
    match name.find('.') {
        Some(dot) if dot > 0 => name.split_at(dot),
        _ => (name, ""),
    }
}

/// Draws the prompt; returns the user's answer once given.
pub(crate) fn prompt_ui<T>(ctx: &egui::Context, prompt: &mut SavePrompt<T>) -> Option<Answer> {
    let mut answer = None;
    egui::Window::new(format!("Save {}", prompt.what))
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
        .show(ctx, |ui| match prompt.stage {
            Stage::Choosing => {
                ui.label("No file dialog could open here. Type the path to write:");
                let label = ui.label("Save as");
                let field = ui
                    .add(egui::TextEdit::singleline(&mut prompt.path).desired_width(420.0))
                    .labelled_by(label.id);
                let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                if let Some(error) = &prompt.error {
                    ui.colored_label(palette::ERROR, error);
                }
                ui.horizontal(|ui| {
                    let path = prompt.path.trim();
                    let save = ui.add_enabled(!path.is_empty(), egui::Button::new("Save"));
                    if (save.clicked() || entered) && !path.is_empty() {
                        answer = Some(Answer::Save(PathBuf::from(path)));
                    }
                    if ui.button("Cancel").clicked() {
                        answer = Some(Answer::Cancel);
                    }
                });
            }
            Stage::ConfirmReplace => {
                ui.label(format!("{} already exists.", prompt.path));
                ui.label("Replace it? Its contents will be lost.");
                ui.horizontal(|ui| {
                    if ui.button("Replace").clicked() {
                        answer = Some(Answer::Replace(PathBuf::from(prompt.path.trim())));
                    }
                    if ui.button("Choose another path").clicked() {
                        prompt.stage = Stage::Choosing;
                    }
                    if ui.button("Cancel").clicked() {
                        answer = Some(Answer::Cancel);
                    }
                });
            }
        });
    answer
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_suggestion_never_names_an_existing_file() {
        let dir = tempfile::tempdir().expect("folder");
        assert_eq!(
            suggested_path(dir.path(), "results.csv"),
            dir.path().join("results.csv")
        );
        std::fs::write(dir.path().join("results.csv"), "x").expect("write");
        std::fs::write(dir.path().join("results-2.csv"), "x").expect("write");
        assert_eq!(
            suggested_path(dir.path(), "results.csv"),
            dir.path().join("results-3.csv")
        );
        std::fs::write(dir.path().join("trial.boresight.json"), "x").expect("write");
        assert_eq!(
            suggested_path(dir.path(), "trial.boresight.json"),
            dir.path().join("trial-2.boresight.json")
        );
    }
}
