//! The import dialog: a file whose header fits no kind is shown with its first rows,
//! and each column gets a role and unit (one of the names the loader reads) until the
//! file reads as a kind. The mapping becomes an import profile (method §11.4), used at
//! once and kept for next time, and can be saved for `boresight analyze --profile`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::palette;
use boresight_io::load::columns::{ACCEPTED_COLUMNS, COLUMN_GROUPS};
use boresight_io::load::profile::{ImportProfile, Preview, TextLayout, detect_skip_lines, guess_encoding};
use boresight_io::load::text_encoding::TextEncoding;
use boresight_io::time_style::{TIME_FORMATS, TimeStyle};

/// Rows of the file shown.
const PREVIEW_ROWS: usize = 5;

/// Width of one column of the preview grid (points): names longer than this are cut,
/// with the whole name on hover.
const COLUMN_WIDTH: f32 = 130.0;

/// The loader's "a|b|c" lists said in words: "a time column (time_s, time_utc or
/// time_unix_s)" when the names are one group's, else "one of a, b or c".
#[must_use]
pub(crate) fn in_words(message: &str) -> String {
    message
        .split(' ')
        .map(|word| {
            let trimmed = word.trim_matches(|c: char| c == '`' || c == ',' || c == ';' || c == ':');
            if !trimmed.contains('|') {
                return word.to_owned();
            }
            let names: Vec<&str> = trimmed.split('|').collect();
            let listed = match names.split_last() {
                Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
                _ => trimmed.to_owned(),
            };
            // The quantity the names share (range_m, range_km: range), else their group.
            let quantity = names
                .iter()
                .map(|n| n.rsplit_once('_').map_or(*n, |(q, _)| q))
                .try_fold(None, |shared: Option<&str>, q| match shared {
                    Some(s) if s != q => Err(()),
                    _ => Ok(Some(q)),
                })
                .ok()
                .flatten()
                .map(|q| q.replace("alt", "height").replace('_', " "));
            let group = quantity.or_else(|| {
                COLUMN_GROUPS
                    .iter()
                    .find(|group| names.iter().all(|n| group.columns.iter().any(|c| c.name == *n)))
                    .map(|group| group.name.to_owned())
            });
            let said = match group {
                Some(group) => {
                    let article = if group.starts_with(['a', 'e', 'i', 'o', 'u']) {
                        "an"
                    } else {
                        "a"
                    };
                    format!("{article} {group} column ({listed})")
                }
                None => format!("one of {listed}"),
            };
            word.replace(&format!("`{trimmed}`"), &said)
                .replace(trimmed, &said)
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The dialog's state for one file.
pub struct ImportDialog {
    pub path: PathBuf,
    bytes: Vec<u8>,
    /// One character, or empty to detect it.
    pub delimiter: String,
    pub name: String,
    preview: Result<Preview, String>,
    /// The role (a column name Boresight reads, or empty to ignore) of each column.
    pub roles: Vec<String>,
    /// What the role lists are narrowed to (typed in any of them).
    pub search: String,
    /// The sensor and target of rows without those columns (empty: the file's name, `1`).
    pub sensor: String,
    pub target: String,
    /// The UTC offset of times written without one (empty: such times are an error).
    pub utc_offset: String,
    /// Index into [`TIME_FORMATS`].
    pub time_format: usize,
    /// The day of seconds-of-day times.
    pub date: String,
    /// Lines before the header (a vendor's preamble): found on opening, then as typed.
    pub skip_lines: u64,
    /// The file's text encoding; empty for UTF-8. Windows-1252 when the file is not
    /// UTF-8 on opening.
    pub encoding: String,
}

/// What the user asked the dialog for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum ImportAction {
    /// Load the file through this profile, and keep the profile.
    Apply(ImportProfile),
    /// Write the profile to a file.
    Save(ImportProfile),
    Cancel,
}

impl ImportDialog {
    /// The dialog for `path`; `None` when the file cannot be read.
    #[must_use]
    pub fn open(path: PathBuf) -> Option<Self> {
        let bytes = std::fs::read(&path).ok()?;
        let name = path
            .file_stem()
            .map_or_else(|| "profile".to_owned(), |s| s.to_string_lossy().into_owned());
        let mut dialog = ImportDialog {
            path,
            bytes,
            delimiter: String::new(),
            name,
            preview: Err(String::new()),
            roles: Vec::new(),
            search: String::new(),
            sensor: String::new(),
            target: String::new(),
            utc_offset: String::new(),
            time_format: 0,
            date: String::new(),
            skip_lines: 0,
            encoding: String::new(),
        };
        let encoding = guess_encoding(&dialog.bytes);
        dialog.encoding = encoding.map(|e| e.name().to_owned()).unwrap_or_default();
        let layout = TextLayout {
            encoding,
            ..TextLayout::default()
        };
        let name = dialog.path.display().to_string();
        dialog.skip_lines = detect_skip_lines(&name, &dialog.bytes, layout).unwrap_or(0);
        dialog.read();
        Some(dialog)
    }

    /// The encoding typed, checked.
    fn text_encoding(&self) -> Result<Option<TextEncoding>, String> {
        let label = self.encoding.trim();
        if label.is_empty() {
            return Ok(None);
        }
        TextEncoding::named(label)
            .map(Some)
            .map_err(|why| format!("encoding: {why}"))
    }

    fn read(&mut self) {
        let name = self.path.display().to_string();
        self.preview = self.text_encoding().and_then(|encoding| {
            let layout = TextLayout {
                delimiter: self.delimiter.bytes().next(),
                skip_lines: self.skip_lines,
                encoding,
            };
            Preview::of(&name, &self.bytes, layout, PREVIEW_ROWS).map_err(|e| e.to_string())
        });
        if let Ok(preview) = &self.preview
            && self.roles.len() != preview.header.len()
        {
            // A column already named as Boresight names it keeps its name.
            self.roles = preview
                .header
                .iter()
                .map(|h| {
                    let lower = h.trim().to_ascii_lowercase();
                    if ACCEPTED_COLUMNS.contains(&lower.as_str()) {
                        lower
                    } else {
                        String::new()
                    }
                })
                .collect();
        }
    }

    /// The profile the current choices make, or what is wrong with its time fields.
    pub fn profile(&self) -> Result<ImportProfile, String> {
        let header = self.preview.as_ref().map_or(&[][..], |p| p.header.as_slice());
        let columns: BTreeMap<String, String> = header
            .iter()
            .zip(&self.roles)
            .filter(|(_, role)| !role.is_empty())
            .map(|(h, role)| (h.trim().to_ascii_lowercase(), role.clone()))
            .collect();
        let given = |text: &str| (!text.trim().is_empty()).then(|| text.trim().to_owned());
        let time_format = (self.time_format > 0).then(|| TIME_FORMATS[self.time_format].to_owned());
        let (utc_offset, date) = (given(&self.utc_offset), given(&self.date));
        let time_style =
            TimeStyle::of_profile(time_format.as_deref(), utc_offset.as_deref(), date.as_deref())
                .map_err(|(field, why)| format!("{}: {why}", field.replace('_', " ")))?;
        let text_encoding = self.text_encoding()?;
        // A mapping of Boresight's names alone would claim every file with them.
        let files = self
            .preview
            .as_ref()
            .map(|p| p.files_to_name(&columns))
            .unwrap_or_default();
        Ok(ImportProfile {
            name: self.name.clone(),
            delimiter: (!self.delimiter.is_empty()).then(|| self.delimiter.clone()),
            skip_lines: (self.skip_lines > 0).then_some(self.skip_lines),
            encoding: text_encoding.map(|e| e.name().to_owned()),
            files,
            text_encoding,
            origin: None,
            columns,
            sensor: given(&self.sensor),
            target: given(&self.target),
            time_format,
            utc_offset,
            date,
            note: None,
            time_style,
        })
    }

    /// What the file reads as with the current choices, or what is still missing.
    pub fn status(&self) -> Result<&'static str, String> {
        let preview = self.preview.as_ref().map_err(Clone::clone)?;
        self.profile()?.reads_header_as(&preview.header)
    }
}

/// One column's role: a list grouped by kind, narrowed by what is typed at its top.
fn role_ui(ui: &mut egui::Ui, column: usize, role: &mut String, search: &mut String) -> egui::Response {
    let shown = if role.is_empty() { "ignore" } else { role.as_str() }.to_owned();
    egui::ComboBox::from_id_salt(("import-role", column))
        .width(COLUMN_WIDTH - 10.0)
        .selected_text(shown)
        .height(360.0)
        .show_ui(ui, |ui| {
            ui.add(egui::TextEdit::singleline(search).hint_text("search roles"));
            ui.selectable_value(role, String::new(), "ignore");
            let needle = search.trim().to_ascii_lowercase();
            for group in COLUMN_GROUPS {
                let matching: Vec<&str> = group
                    .columns
                    .iter()
                    .map(|c| c.name)
                    .filter(|m| needle.is_empty() || m.contains(&needle) || group.name.contains(&needle))
                    .collect();
                if matching.is_empty() {
                    continue;
                }
                ui.weak(group.name);
                for member in matching {
                    ui.selectable_value(role, member.to_owned(), member);
                }
            }
        })
        .response
}

/// Draws the dialog; returns what the user asked for.
/// What the file does not say: the sensor and target of rows without those columns,
/// and how its clock times are written.
fn file_facts_ui(ui: &mut egui::Ui, dialog: &mut ImportDialog) {
    ui.horizontal(|ui| {
        let field = |ui: &mut egui::Ui, text: &str, value: &mut String, hint: &str, width: f32| {
            let label = ui.label(text);
            ui.add(
                egui::TextEdit::singleline(value)
                    .hint_text(hint)
                    .desired_width(width),
            )
            .labelled_by(label.id);
        };
        field(
            ui,
            "Sensor (no sensor column)",
            &mut dialog.sensor,
            "the file's name",
            110.0,
        );
        field(ui, "Target (no target column)", &mut dialog.target, "1", 60.0);
        ui.separator();
        field(
            ui,
            "UTC offset of times without one",
            &mut dialog.utc_offset,
            "+02:00",
            60.0,
        );
        let label = ui.label("Time format");
        egui::ComboBox::from_id_salt("import-time-format")
            .selected_text(TIME_FORMATS[dialog.time_format])
            .show_ui(ui, |ui| {
                for (i, format) in TIME_FORMATS.iter().enumerate() {
                    ui.selectable_value(&mut dialog.time_format, i, *format);
                }
            })
            .response
            .labelled_by(label.id);
        if TIME_FORMATS[dialog.time_format] == "seconds_of_day" {
            field(ui, "Date", &mut dialog.date, "YYYY-MM-DD", 90.0);
        }
    });
}

pub(crate) fn import_ui(ctx: &egui::Context, dialog: &mut ImportDialog) -> Option<ImportAction> {
    let mut action = None;
    let mut reread = false;
    egui::Window::new("Import a file Boresight does not recognise")
        .collapsible(false)
        .resizable(true)
        .default_width(900.0)
        .show(ctx, |ui| {
            ui.label(format!(
                "{}: its header fits no file kind. Give each column its role and unit; columns left at \"ignore\" are not read.",
                dialog.path.display()
            ));
            ui.horizontal(|ui| {
                let label = ui.label("Delimiter (empty: detect)");
                reread |= ui
                    .add(egui::TextEdit::singleline(&mut dialog.delimiter).char_limit(1).desired_width(24.0))
                    .labelled_by(label.id)
                    .changed();
                let label = ui.label("Profile name");
                ui.add(egui::TextEdit::singleline(&mut dialog.name).desired_width(160.0))
                    .labelled_by(label.id);
                let label = ui.label("Lines before the header");
                reread |= ui
                    .add(egui::DragValue::new(&mut dialog.skip_lines).range(0..=1000))
                    .labelled_by(label.id)
                    .changed();
                let label = ui.label("Encoding (empty: UTF-8)");
                reread |= ui
                    .add(
                        egui::TextEdit::singleline(&mut dialog.encoding)
                            .hint_text("windows-1252")
                            .desired_width(100.0),
                    )
                    .labelled_by(label.id)
                    .changed();
            });
            file_facts_ui(ui, dialog);
            match &dialog.preview {
                Err(e) => {
                    ui.colored_label(palette::ERROR, e);
                }
                Ok(preview) => {
                    if preview.delimiter != b',' {
                        ui.label("Numbers may use a decimal comma in this file (it is not comma-separated).");
                    }
                    egui::ScrollArea::horizontal().show(ui, |ui| {
                        egui::Grid::new("import-preview")
                            .striped(true)
                            .min_col_width(COLUMN_WIDTH)
                            .max_col_width(COLUMN_WIDTH)
                            .show(ui, |ui| {
                                // Each column's name labels its role (for screen readers too).
                                let names: Vec<egui::Id> = preview
                                    .header
                                    .iter()
                                    .map(|name| {
                                        ui.add(egui::Label::new(egui::RichText::new(name).strong()).truncate())
                                            .on_hover_text(name)
                                            .id
                                    })
                                    .collect();
                                ui.end_row();
                                for (i, role) in dialog.roles.iter_mut().enumerate() {
                                    let combo = role_ui(ui, i, role, &mut dialog.search);
                                    if let Some(name) = names.get(i) {
                                        combo.labelled_by(*name);
                                    }
                                }
                                ui.end_row();
                                for row in &preview.rows {
                                    for field in row {
                                        ui.add(egui::Label::new(field).truncate()).on_hover_text(field);
                                    }
                                    ui.end_row();
                                }
                            });
                    });
                }
            }
            let status = dialog.status();
            match &status {
                Ok(kind) => ui.colored_label(palette::UNBIASED, format!("Reads as a {kind} file.")),
                Err(why) => ui.colored_label(palette::WARNING, format!("Not yet: {}", in_words(why))),
            };
            ui.horizontal(|ui| {
                if ui
                    .add_enabled(status.is_ok(), egui::Button::new("Open with this mapping"))
                    .clicked()
                {
                    action = dialog.profile().ok().map(ImportAction::Apply);
                }
                if ui
                    .add_enabled(status.is_ok(), egui::Button::new("Save profile…"))
                    .on_hover_text("Write the mapping as a JSON import profile, for boresight analyze --profile FILE")
                    .clicked()
                {
                    action = dialog.profile().ok().map(ImportAction::Save);
                }
                if ui.button("Cancel").clicked() {
                    action = Some(ImportAction::Cancel);
                }
            });
        });
    if reread {
        dialog.roles.clear();
        dialog.read();
    }
    action
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_groups_hold_every_column_the_loader_reads_once() {
        let mut grouped: Vec<&str> = COLUMN_GROUPS
            .iter()
            .flat_map(|g| g.columns.iter().map(|c| c.name))
            .collect();
        grouped.sort_unstable();
        let mut accepted = ACCEPTED_COLUMNS.to_vec();
        accepted.sort_unstable();
        assert_eq!(grouped, accepted);
    }

    #[test]
    fn name_lists_are_said_in_words() {
        assert_eq!(
            in_words("needs time_s|time_utc|time_unix_s and sensor"),
            "needs a time column (time_s, time_utc or time_unix_s) and sensor"
        );
        assert_eq!(
            in_words("missing `range_m|lat_deg`, then"),
            "missing one of range_m or lat_deg, then"
        );
        assert_eq!(
            in_words("needs one of range_m|range_km, azimuth_deg|azimuth_mil and ship_alt_m|ship_alt_ft"),
            "needs one of a range column (range_m or range_km), an azimuth column (azimuth_deg or azimuth_mil) and a ship height column (ship_alt_m or ship_alt_ft)"
        );
        assert_eq!(in_words("header fits no file kind"), "header fits no file kind");
    }

    #[test]
    fn a_dialog_reads_past_a_preamble_in_windows_1252_and_its_profile_claims_only_such_files() {
        let dir = tempfile::tempdir().unwrap();
        let export = dir.path().join("export-0427.csv");
        std::fs::write(
            &export,
            b"ACME FCR export 30.05.2018\nZeit;Spur;Entf_m;Peilung_deg;H\xF6he_deg\n2026-05-01T10:00:00Z;A1;1000;10;1\n",
        )
        .unwrap();
        let mut dialog = ImportDialog::open(export.clone()).unwrap();
        assert_eq!((dialog.skip_lines, dialog.encoding.as_str()), (1, "windows-1252"));
        assert_eq!(
            dialog.preview.as_ref().unwrap().header,
            ["Zeit", "Spur", "Entf_m", "Peilung_deg", "Höhe_deg"]
        );
        dialog.roles = ["time_utc", "target", "range_m", "azimuth_deg", "elevation_deg"]
            .map(str::to_owned)
            .to_vec();
        dialog.sensor = "fcr".into();
        assert_eq!(dialog.status(), Ok("tracks"));
        let profile = dialog.profile().unwrap();
        assert!(profile.files.is_empty(), "its own columns tell its files");
        // A file of Boresight's own names is not claimed: it keeps its own sensor.
        let ours = dir.path().join("radar.csv");
        std::fs::write(
            &ours,
            "time_utc,target,range_m,azimuth_deg,elevation_deg\n2026-05-01T10:00:00Z,A1,1000,10,1\n",
        )
        .unwrap();
        let mut loader = boresight_io::load::TrialLoader::default();
        loader.use_profiles(vec![profile]);
        loader.add_path(&export).unwrap();
        loader.add_path(&ours).unwrap();
        let trial = loader.finish().unwrap();
        let sensors: Vec<&str> = trial.series.iter().map(|s| s.sensor.as_str()).collect();
        assert_eq!(sensors, ["fcr", "radar"]);
    }
}
