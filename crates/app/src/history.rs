//! Undo and redo (Ctrl+Z, Ctrl+Shift+Z) of what changes an analysis: the windows, the
//! reference, the order and window length, the target filter, robust statistics.
//! A change becomes one step once it settles (no mouse button held), so dragging a
//! slider across ten orders is undone in one step.

use crate::settings::UiSettings;
use boresight_core::ManualSpan;

/// Steps kept; older ones are forgotten.
const MAX_STEPS: usize = 200;

/// The settings one step restores.
#[derive(Debug, Clone, PartialEq)]
struct Edit {
    reference: Option<String>,
    order: usize,
    window_len: usize,
    manual_windows: bool,
    manual_spans: Vec<ManualSpan>,
    selected_window: Option<usize>,
    target_filter: Option<String>,
    robust: bool,
}

impl Edit {
    fn of(settings: &UiSettings) -> Self {
        Edit {
            reference: settings.reference.clone(),
            order: settings.order,
            window_len: settings.window_len,
            manual_windows: settings.manual_windows,
            manual_spans: settings.manual_spans.clone(),
            selected_window: settings.selected_window,
            target_filter: settings.target_filter.clone(),
            robust: settings.robust,
        }
    }

    fn apply_to(self, settings: &mut UiSettings) {
        settings.reference = self.reference;
        settings.order = self.order;
        settings.window_len = self.window_len;
        settings.manual_windows = self.manual_windows;
        settings.manual_spans = self.manual_spans;
        settings.selected_window = self.selected_window;
        settings.target_filter = self.target_filter;
        settings.robust = self.robust;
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
        settings.manual_spans.push(span(1.0));
        history.record(&settings);
        settings.manual_spans.push(span(20.0));
        settings.order = 3;
        history.record(&settings);
        assert!(history.undo(&mut settings));
        assert_eq!(settings.manual_spans, vec![span(1.0)]);
        assert_eq!(settings.order, UiSettings::default().order);
        assert!(history.undo(&mut settings));
        assert!(settings.manual_spans.is_empty());
        assert!(!history.undo(&mut settings), "nothing before the first state");
        assert!(history.redo(&mut settings));
        assert!(history.redo(&mut settings));
        assert_eq!(settings.manual_spans.len(), 2);
        assert_eq!(settings.order, 3);
        assert!(!history.redo(&mut settings));
    }

    #[test]
    fn a_new_edit_after_undo_drops_the_steps_ahead_and_selection_is_no_step() {
        let mut settings = UiSettings::default();
        let mut history = History::default();
        history.record(&settings);
        settings.order = 4;
        history.record(&settings);
        settings.selected_window = Some(2);
        history.record(&settings);
        assert!(history.undo(&mut settings));
        assert_eq!(
            settings.order,
            UiSettings::default().order,
            "selection was no step"
        );
        settings.robust = true;
        history.record(&settings);
        assert!(!history.can_redo());
        // A change not yet recorded is kept as a step before going back.
        settings.window_len = 12;
        assert!(history.undo(&mut settings));
        assert_eq!(settings.window_len, UiSettings::default().window_len);
        assert!(settings.robust);
    }
}
