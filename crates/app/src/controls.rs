//! The side panel: the trial, files, analysis settings and manual windows.

use crate::action::{Action, EXPORTED_TABLES, ShotKind};

use crate::history::History;
use crate::live_trial::LiveTrial;
use crate::long_list::long_list_ui;
use crate::palette;
use crate::settings::{AngleUnit, UiSettings};
use crate::widgets::robust_checkbox_ui;
use crate::window_pick::seconds;
use boresight_core::ManualSpan;
use boresight_core::settings::SWEEP_ORDERS;
use boresight_io::manual_span::{SpanError, span_of};

/// Text fields of the "add a manual window" form.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpanForm {
    pub target: String,
    pub t0: String,
    pub t1: String,
    pub error: Option<String>,
}

impl SpanForm {
    fn parse(&self) -> Result<ManualSpan, String> {
        let span = span_of(&self.target, &self.t0, &self.t1).map_err(|e| match e {
            SpanError::NoTarget | SpanError::NotThreeParts => "choose a target".to_owned(),
            SpanError::NotANumber { start, text } => {
                format!(
                    "{}: `{text}` is not a number",
                    if start { "start" } else { "end" }
                )
            }
        })?;
        if span.t0 > span.t1 {
            return Err("the start is after the end".into());
        }
        Ok(span)
    }
}

/// Save and open session files, and the recent ones.
fn session_ui(ui: &mut egui::Ui, recent: &[String], actions: &mut Vec<Action>) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Session:");
        if ui
            .button("Save session…")
            .on_hover_text("Write a .boresight.json file: the input files with their hashes, every setting, the manual windows, profiles, renames and the view; open it again next time or hand it on")
            .clicked()
        {
            actions.push(Action::SaveSession);
        }
        if ui
            .button("Open session…")
            .on_hover_text("Open a .boresight.json file: its files load with its settings")
            .clicked()
        {
            actions.push(Action::OpenSessionDialog);
        }
        ui.add_enabled_ui(!recent.is_empty(), |ui| {
            ui.menu_button("Recent", |ui| {
                for (i, path) in recent.iter().enumerate() {
                    if ui.button(path).clicked() {
                        actions.push(Action::OpenRecentSession(i));
                    }
                }
            })
            .response
            .on_hover_text("Sessions saved or opened lately");
        });
    });
}

/// Files, the typed-path fallback, exports.
pub(crate) fn files_ui(
    ui: &mut egui::Ui,
    typed_paths: &mut String,
    settings: &mut UiSettings,
    actions: &mut Vec<Action>,
) {
    session_ui(ui, &settings.recent_sessions, actions);
    let load = &mut settings.load;
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Open…")
            .on_hover_text("Add tracks, sensors or attitude CSV files")
            .clicked()
        {
            actions.push(Action::OpenDialog);
        }
        if ui
            .button("Demo")
            .on_hover_text("Load the built-in simulated ship trial")
            .clicked()
        {
            actions.push(Action::LoadDemo);
        }
        if ui.button("Clear").on_hover_text("Unload the trial").clicked() {
            actions.push(Action::ClearTrial);
        }
    });
    ui.horizontal(|ui| {
        let label = ui.label("Open paths");
        let field = ui
            .add(
                egui::TextEdit::singleline(typed_paths)
                    .hint_text("paths, separated by ;")
                    .desired_width(150.0),
            )
            .labelled_by(label.id)
            .on_hover_text(
                "Type the files to open when no file dialog can open, then press Enter. Only read from: every save asks for its own path",
            );
        let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui.button("Open").on_hover_text("Open the typed paths").clicked() || entered {
            actions.push(Action::OpenTypedPaths);
        }
    });
    ui.horizontal(|ui| {
        let label = ui.label("Date");
        ui.add(
            egui::TextEdit::singleline(&mut load.date)
                .hint_text("YYYY-MM-DD (UTC)")
                .desired_width(120.0),
        )
        .labelled_by(label.id)
        .on_hover_text(
            "The UTC date of times of day: ASTERIX recordings need it, and NMEA logs without ZDA or RMC",
        );
        if ui
            .button("Reload")
            .on_hover_text("Load the files again with this date and these renames")
            .clicked()
        {
            actions.push(Action::Reload);
        }
    });
    ui.horizontal(|ui| {
        let label = ui.label("Renames");
        ui.add(
            egui::TextEdit::singleline(&mut load.rename)
                .hint_text("sensor,target,as_sensor,as_target CSV")
                .desired_width(150.0),
        )
        .labelled_by(label.id)
        .on_hover_text(
            "A CSV sensor,target,as_sensor,as_target (target * for any): gives a recording's SAC-SIC and track numbers the trial's names",
        );
        if ui
            .button("Rename…")
            .on_hover_text("Pick the rename CSV (then the files load again)")
            .clicked()
        {
            actions.push(Action::PickRenames);
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("Export:");
        for (label, kind) in EXPORTED_TABLES {
            if ui
                .button(label)
                .on_hover_text(format!("Write the {label} CSV"))
                .clicked()
            {
                actions.push(Action::ExportTable(kind));
            }
        }
        if ui
            .button("report")
            .on_hover_text("Write the trial report: one HTML file with the verdicts, both tables, the plots, the settings and where the numbers came from (it prints to PDF from a browser)")
            .clicked()
        {
            actions.push(Action::ExportReport);
        }
        if ui
            .button("SVG plots")
            .on_hover_text("Write the shown sensor's residual plots (in the Histograms view its histograms) as one SVG file: light background, titled with the trial and the sensor, angles in degrees, for pasting into a report of your own")
            .clicked()
        {
            actions.push(Action::ExportSvg);
        }
        if ui
            .button("PNG window")
            .on_hover_text("Screenshot of the whole window")
            .clicked()
        {
            actions.push(Action::Screenshot(ShotKind::Window));
        }
        if ui
            .button("PNG plot")
            .on_hover_text("Screenshot of the current view only")
            .clicked()
        {
            actions.push(Action::Screenshot(ShotKind::Plot));
        }
    });
}

/// What a sensor measures, shortly ("r θ φ", "r θ", "θ φ, r in 25 %"), and what it
/// lacks in words for a tooltip (method §12).
fn measures_text(trial: &boresight_core::trial::Trial, sensor: &str) -> (String, Option<String>) {
    use boresight_core::Parameter;
    use std::fmt::Write as _;
    let Some(coverage) = trial.coverage(sensor) else {
        return ("r θ φ".into(), None);
    };
    let symbol = |p: Parameter| match p {
        Parameter::Range => "r",
        Parameter::Azimuth => "θ",
        Parameter::Elevation => "φ",
    };
    let always: Vec<&str> = Parameter::ALL
        .into_iter()
        .filter(|&p| coverage.missing(p) == 0)
        .map(symbol)
        .collect();
    let mut text = always.join(" ");
    for p in Parameter::ALL {
        let missing = coverage.missing(p);
        if missing > 0 && !coverage.never_measures(p) {
            let share = 100.0 * (coverage.rows - missing) as f64 / coverage.rows as f64;
            let _ = write!(text, ", {} in {share:.0} %", symbol(p));
        }
    }
    (text, Some(coverage.lacking().join("; ")))
}

/// What is loaded: files, sensors, targets, attitude, warnings.
pub(crate) fn trial_ui(ui: &mut egui::Ui, session: &LiveTrial) {
    let Some(loaded) = &session.loaded else {
        ui.label("No trial loaded. Open files or load the demo.");
        return;
    };
    let trial = &loaded.corrected.trial;
    egui::CollapsingHeader::new(format!("Files ({})", loaded.sources.len()))
        .default_open(false)
        .show(ui, |ui| {
            for source in &loaded.sources {
                ui.label(source.name());
            }
        });
    egui::CollapsingHeader::new(format!("Sensors ({})", trial.sensors().len()))
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("sensors-grid").striped(true).show(ui, |ui| {
                ui.strong("sensor");
                ui.strong("n");
                ui.strong("measures");
                ui.strong("rate");
                ui.strong("mount (x, y, z) m");
                ui.end_row();
                for sensor in trial.sensors() {
                    ui.label(sensor);
                    ui.label(trial.measurement_count(sensor).to_string());
                    let (measures, lacking) = measures_text(trial, sensor);
                    let cell = ui.label(measures);
                    if let Some(lacking) = lacking {
                        cell.on_hover_text(lacking);
                    }
                    ui.label(
                        loaded
                            .data_rate_hz(sensor)
                            .map_or("-".into(), |r| format!("{r:.2} Hz")),
                    );
                    ui.label(trial.mounts.get(sensor).map_or("none".into(), |m| {
                        format!("{:.1}, {:.1}, {:.1}", m[0], m[1], m[2])
                    }));
                    ui.end_row();
                }
            });
        });
    let targets = trial.target_summaries();
    egui::CollapsingHeader::new(format!("Targets ({})", targets.len()))
        .default_open(targets.len() <= 12)
        .show(ui, |ui| {
            egui::ScrollArea::vertical()
                .id_salt("targets-scroll")
                .max_height(160.0)
                .show(ui, |ui| {
                    egui::Grid::new("targets-grid").striped(true).show(ui, |ui| {
                        ui.strong("target");
                        ui.strong("n");
                        ui.strong("span (s)");
                        ui.end_row();
                        for target in &targets {
                            ui.label(target.target);
                            ui.label(target.measurements.to_string());
                            ui.label(format!("{:.1} – {:.1}", target.t_start, target.t_end));
                            ui.end_row();
                        }
                    });
                });
        });
    if let Some(epoch) = trial.epoch_unix_s {
        ui.label(format!(
            "Epoch: {} (times count from it)",
            boresight_core::clock::epoch_text(epoch)
        ));
    }
    if !trial.truth_sensors.is_empty() {
        ui.label(format!("Truth: {}", trial.truth_sensors.join(", ")));
    }
    if let (Some(first), Some(last)) = (trial.ownship.first(), trial.ownship.last()) {
        ui.label(format!(
            "Ownship: {} samples, {:.1} – {:.1} s",
            trial.ownship.len(),
            first.time_s,
            last.time_s
        ));
    }
    ui.label(if trial.attitude.is_empty() {
        "Attitude: none".to_owned()
    } else {
        format!("Attitude: {} samples", trial.attitude.len())
    });
    for line in trial.coverage_lines() {
        ui.label(format!("Partial: {line}"));
    }
    for counts in &trial.asterix {
        ui.label(counts.to_string());
    }
    let warnings: Vec<String> = session
        .load_warnings
        .iter()
        .map(|warning| format!("Warning: {warning}"))
        .collect();
    long_list_ui(ui, "load-warnings", "warning", palette::WARNING, &warnings);
}

/// What manual mode says until a window is picked (instead of an analysis error).
pub(crate) const NO_MANUAL_WINDOW_YET: &str =
    "No window yet: drag on the track plot, or type a span below, to add a window.";

/// Reference, target filter, order, window length, tiled or manual windows.
pub(crate) fn analysis_ui(
    ui: &mut egui::Ui,
    session: &LiveTrial,
    settings: &mut UiSettings,
    form: &mut SpanForm,
    history: &History,
    actions: &mut Vec<Action>,
) {
    let Some(loaded) = &session.loaded else {
        return;
    };
    let trial = &loaded.corrected.trial;
    let sensors = trial.sensors();
    let default_reference = trial.default_reference().unwrap_or_default().to_owned();
    let shown_reference = settings
        .choice
        .reference
        .clone()
        .unwrap_or_else(|| format!("{default_reference} (default)"));
    egui::ComboBox::from_label("Reference")
        .selected_text(shown_reference)
        .show_ui(ui, |ui| {
            ui.selectable_value(
                &mut settings.choice.reference,
                None,
                format!("{default_reference} (default)"),
            );
            for sensor in &sensors {
                // method §12: the reference must measure all three coordinates in every row.
                match trial.coverage(sensor) {
                    None => {
                        ui.selectable_value(
                            &mut settings.choice.reference,
                            Some((*sensor).to_owned()),
                            *sensor,
                        );
                    }
                    Some(coverage) => {
                        ui.add_enabled(false, egui::Button::selectable(false, *sensor))
                            .on_disabled_hover_text(format!(
                                "Not a reference: {} (first incomplete row {})",
                                coverage.lacking().join("; "),
                                coverage.first_incomplete
                            ));
                    }
                }
            }
        });
    let targets = trial.targets();
    egui::ComboBox::from_label("Target")
        .selected_text(settings.target_filter.clone().unwrap_or_else(|| "all".into()))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut settings.target_filter, None, "all");
            for target in &targets {
                ui.selectable_value(&mut settings.target_filter, Some((*target).to_owned()), *target);
            }
        });
    ui.add(egui::Slider::new(&mut settings.choice.order, 0..=*SWEEP_ORDERS.end()).text("Order L"))
        .on_hover_text("Polynomial order of the reference fit (paper: 7)");
    ui.add_enabled(
        !settings.choice.manual_windows,
        egui::Slider::new(&mut settings.choice.window_len, 3..=200).text("Window W"),
    )
    .on_hover_text("Reference points per tiled window (paper: 30-50)");
    ui.horizontal(|ui| {
        ui.radio_value(&mut settings.choice.manual_windows, false, "Tiled");
        ui.radio_value(&mut settings.choice.manual_windows, true, "Manual");
    });
    if settings.choice.manual_windows {
        manual_windows_ui(ui, settings, form, &targets);
    }
    ui.horizontal(|ui| {
        if ui
            .add_enabled(history.can_undo(), egui::Button::new("Undo"))
            .on_hover_text("Undo the last change of windows or settings (Ctrl+Z)")
            .clicked()
        {
            actions.push(Action::Undo);
        }
        if ui
            .add_enabled(history.can_redo(), egui::Button::new("Redo"))
            .on_hover_text("Redo it (Ctrl+Shift+Z)")
            .clicked()
        {
            actions.push(Action::Redo);
        }
    });
    robust_checkbox_ui(ui, &mut settings.choice.robust);
    ui.horizontal(|ui| {
        ui.label("Angles:");
        ui.radio_value(&mut settings.angle_unit, AngleUnit::Degrees, "deg");
        ui.radio_value(&mut settings.angle_unit, AngleUnit::Milliradians, "mrad");
    });
}

fn manual_windows_ui(ui: &mut egui::Ui, settings: &mut UiSettings, form: &mut SpanForm, targets: &[&str]) {
    ui.checkbox(
        &mut settings.drag_adds_window,
        "Drag on the track plot adds a window",
    );
    let mut remove = None;
    if settings.choice.manual_spans.is_empty() {
        ui.label(NO_MANUAL_WINDOW_YET);
    }
    let mut select = None;
    egui::Grid::new("manual-windows").striped(true).show(ui, |ui| {
        for (i, span) in settings.choice.manual_spans.iter().enumerate() {
            let number = i + 1;
            let text = format!(
                "window {number}: {} {} – {} s",
                span.target,
                seconds(span.t0),
                seconds(span.t1)
            );
            let is_selected = settings.selected_window == Some(number);
            if ui
                .selectable_label(is_selected, text)
                .on_hover_text("Select this window (Delete removes it)")
                .clicked()
            {
                select = Some(number);
            }
            if ui
                .small_button("remove")
                .on_hover_text("Remove this window")
                .clicked()
            {
                remove = Some(i);
            }
            ui.end_row();
        }
    });
    if let Some(number) = select {
        settings.selected_window = Some(number);
    }
    if let Some(i) = remove {
        settings.choice.manual_spans.remove(i);
        settings.selected_window = None;
    }
    if form.target.is_empty() {
        form.target = settings
            .target_filter
            .clone()
            .or_else(|| targets.first().map(|t| (*t).to_owned()))
            .unwrap_or_default();
    }
    egui::ComboBox::from_label("New window's target")
        .selected_text(form.target.clone())
        .width(60.0)
        .show_ui(ui, |ui| {
            for target in targets {
                ui.selectable_value(&mut form.target, (*target).to_owned(), *target);
            }
        });
    ui.horizontal(|ui| {
        let from = ui.label("from");
        ui.add(
            egui::TextEdit::singleline(&mut form.t0)
                .hint_text("s")
                .desired_width(50.0),
        )
        .labelled_by(from.id);
        let to = ui.label("to");
        ui.add(
            egui::TextEdit::singleline(&mut form.t1)
                .hint_text("s")
                .desired_width(50.0),
        )
        .labelled_by(to.id);
        if ui.button("Add window").clicked() {
            match form.parse() {
                Ok(span) => {
                    settings.choice.manual_spans.push(span);
                    form.error = None;
                }
                Err(e) => form.error = Some(e),
            }
        }
    });
    if let Some(error) = &form.error {
        ui.colored_label(palette::ERROR, error);
    }
}
