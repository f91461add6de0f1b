//! Lists that can run long (a recording's warnings: one per merged track, per target)
//! shown so they never push the controls or the results off the window: the first few
//! in full, the rest behind a header that says how many, in a scroll area of their own.

use egui::Color32;

/// Lines shown before the rest is folded away.
pub(crate) const SHOWN_IN_FULL: usize = 3;

/// Height of the scroll area holding the rest, in points.
const REST_HEIGHT: f32 = 160.0;

/// `lines` in `colour`: the first [`SHOWN_IN_FULL`], then "N more `what`s" (open to
/// see them). `id` tells this list apart from others on screen; `what` is singular.
pub(crate) fn long_list_ui(ui: &mut egui::Ui, id: &str, what: &str, colour: Color32, lines: &[String]) {
    let (first, rest) = lines.split_at(lines.len().min(SHOWN_IN_FULL));
    for line in first {
        ui.colored_label(colour, line);
    }
    folded_ui(ui, id, what, colour, rest.len(), |ui| {
        for line in rest {
            ui.colored_label(colour, line);
        }
    });
}

/// The `count` items past the first few, drawn by `add_rest` inside a header saying how
/// many (closed at first) and a scroll area of their own; nothing when there are none.
pub(crate) fn folded_ui(
    ui: &mut egui::Ui,
    id: &str,
    what: &str,
    colour: Color32,
    count: usize,
    add_rest: impl FnOnce(&mut egui::Ui),
) {
    if count == 0 {
        return;
    }
    let plural = if count == 1 { "" } else { "s" };
    egui::CollapsingHeader::new(egui::RichText::new(format!("{count} more {what}{plural}")).color(colour))
        .id_salt(id)
        .default_open(false)
        .show(ui, |ui| {
            egui::ScrollArea::vertical()
                .id_salt((id, "scroll"))
                .max_height(REST_HEIGHT)
                .show(ui, add_rest);
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui_kittest::Harness;
    use egui_kittest::kittest::Queryable as _;

    #[test]
    fn a_long_list_shows_its_first_lines_and_folds_the_rest() {
        let lines: Vec<String> = (0..40).map(|i| format!("warning {i}")).collect();
        let mut harness = Harness::builder()
            .with_size(egui::vec2(400.0, 300.0))
            .build_ui(|ui| {
                long_list_ui(ui, "test", "warning", Color32::YELLOW, &lines);
                let _ = ui.button("the control below");
            });
        harness.run();
        for line in &lines[..SHOWN_IN_FULL] {
            assert!(harness.query_by_label(line).is_some(), "{line} shown");
        }
        assert!(harness.query_by_label("warning 39").is_none(), "the rest folded");
        harness.get_by_label("37 more warnings").click();
        harness.run();
        assert!(harness.query_by_label("warning 3").is_some(), "the rest opens");
        // 40 lines would need about 720 points: the rest scrolls in its own area, so
        // what comes after the list stays on screen.
        let below = harness.get_by_label("the control below").rect();
        assert!(below.max.y < 300.0, "the control below the list at {below:?}");
    }

    #[test]
    fn one_folded_line_is_said_in_the_singular() {
        let lines: Vec<String> = (0..=SHOWN_IN_FULL).map(|i| format!("warning {i}")).collect();
        let mut harness =
            Harness::builder().build_ui(|ui| long_list_ui(ui, "test", "warning", Color32::YELLOW, &lines));
        harness.run();
        assert!(harness.query_by_label("1 more warning").is_some());
    }

    #[test]
    fn a_short_list_is_shown_whole() {
        let lines = vec!["one".to_owned(), "two".to_owned()];
        let mut harness =
            Harness::builder().build_ui(|ui| long_list_ui(ui, "test", "warning", Color32::YELLOW, &lines));
        harness.run();
        assert!(harness.query_by_label("two").is_some());
        assert!(harness.query_by_label_contains("more warning").is_none());
    }
}
