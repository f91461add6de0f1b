//! Undo and redo (Ctrl+Z, Ctrl+Shift+Z) of what changes an analysis: the windows, the
//! reference, the order and window length, the target filter, robust statistics.
//! A change becomes one step once it settles (no mouse button held), so dragging a
//! slider across ten orders is undone in one step.

use crate::settings::UiSettings;
use boresight_core::AnalysisChoice;

/// Steps kept; older ones are forgotten.
const MAX_STEPS: usize = 200;

/// The settings one step restores.
#[derive(Debug, Clone, PartialEq)]
struct Edit {
    choice: AnalysisChoice,
    selected_window: Option<usize>,
    target_filter: Option<String>,
}

impl Edit {
    fn of(settings: &UiSettings) -> Self {
        Edit {
            choice: settings.choice.clone(),
            selected_window: settings.selected_window,
            target_filter: settings.target_filter.clone(),
        }
    }

    fn apply_to(self, settings: &mut UiSettings) {
        settings.choice = self.choice;
        settings.selected_window = self.selected_window;
        settings.target_filter = self.target_filter;
    }

    /// Whether the two differ in more than the selection (selecting is not an edit).
    fn differs_from(&self, other: &Edit) -> bool {
        let mut other = other.clone();
        other.selected_window = self.selected_window;
        *self != other
    }
}

/// The steps behind and ahead of the current settings.
#[derive(Debug, Default)]
pub struct History {
    undo: Vec<Edit>,
    redo: Vec<Edit>,
    /// The settings as of the last recorded step.
    settled: Option<Edit>,
}

impl History {
    /// Records the settings once a change has settled; call after each frame in which
    /// no mouse button is held.
    pub fn record(&mut self, settings: &UiSettings) {
        let now = Edit::of(settings);
        match self.settled.take() {
            Some(settled) if now.differs_from(&settled) => {
                self.undo.push(settled);
                if self.undo.len() > MAX_STEPS {
                    self.undo.remove(0);
                }
                self.redo.clear();
            }
            _ => {}
        }
        self.settled = Some(now);
    }

    /// Goes one step back; false when there is none.
    pub fn undo(&mut self, settings: &mut UiSettings) -> bool {
        self.record(settings);
        let Some(previous) = self.undo.pop() else {
            return false;
        };
        self.redo.push(Edit::of(settings));
        self.settled = Some(previous.clone());
        previous.apply_to(settings);
        true
    }

    /// Goes one step forward again; false when there is none.
    pub fn redo(&mut self, settings: &mut UiSettings) -> bool {
        self.record(settings);
        let Some(next) = self.redo.pop() else {
            return false;
        };
        self.undo.push(Edit::of(settings));
        self.settled = Some(next.clone());
        next.apply_to(settings);
        true
    }

    #[must_use]
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use boresight_core::ManualSpan;

    fn span(t0: f64) -> ManualSpan {
        ManualSpan {
            target: "T1".into(),
            t0,
            t1: t0 + 10.0,
        }
    }

    #[test]
    fn each_settled_change_is_one_step_back_and_forward() {
        let mut settings = UiSettings::default();
        let mut history = History::default();
        history.record(&settings);
        settings.choice.manual_spans.push(span(1.0));
        history.record(&settings);
        settings.choice.manual_spans.push(span(20.0));
        settings.choice.order = 3;
        history.record(&settings);
        assert!(history.undo(&mut settings));
        assert_eq!(settings.choice.manual_spans, vec![span(1.0)]);
        assert_eq!(settings.choice.order, UiSettings::default().choice.order);
        assert!(history.undo(&mut settings));
        assert!(settings.choice.manual_spans.is_empty());
        assert!(!history.undo(&mut settings), "nothing before the first state");
        assert!(history.redo(&mut settings));
        assert!(history.redo(&mut settings));
        assert_eq!(settings.choice.manual_spans.len(), 2);
        assert_eq!(settings.choice.order, 3);
        assert!(!history.redo(&mut settings));
    }

    #[test]
    fn a_new_edit_after_undo_drops_the_steps_ahead_and_selection_is_no_step() {
        let mut settings = UiSettings::default();
        let mut history = History::default();
        history.record(&settings);
        settings.choice.order = 4;
        history.record(&settings);
        settings.selected_window = Some(2);
        history.record(&settings);
        assert!(history.undo(&mut settings));
        assert_eq!(
            settings.choice.order,
            UiSettings::default().choice.order,
            "selection was no step"
        );
        settings.choice.robust = true;
        history.record(&settings);
        assert!(!history.can_redo());
        // A change not yet recorded is kept as a step before going back.
        settings.choice.window_len = 12;
        assert!(history.undo(&mut settings));
        assert_eq!(
            settings.choice.window_len,
            UiSettings::default().choice.window_len
        );
        assert!(settings.choice.robust);
    }
}
