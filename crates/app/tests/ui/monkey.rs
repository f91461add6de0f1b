//! A seeded monkey: thousands of random clicks, drags, scrolls and keys on the
//! workbench with the demo trial. It must keep drawing, and its state must stay
//! consistent.

use boresight_app::Workbench;
use boresight_app::dialogs::FixedDialogs;
use boresight_app::settings::UiSettings;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SIZE: egui::Vec2 = egui::vec2(1400.0, 900.0);

/// Keys only, never `Event::Text`: the monkey cannot type a path, so it cannot make
/// the workbench write files wherever the test runs.
const KEYS: [egui::Key; 14] = [
    egui::Key::Tab,
    egui::Key::Enter,
    egui::Key::Escape,
    egui::Key::Space,
    egui::Key::Backspace,
    egui::Key::Delete,
    egui::Key::ArrowUp,
    egui::Key::ArrowDown,
    egui::Key::ArrowLeft,
    egui::Key::ArrowRight,
    egui::Key::Home,
    egui::Key::End,
    egui::Key::PageUp,
    egui::Key::PageDown,
];

fn random_pos(rng: &mut ChaCha8Rng) -> egui::Pos2 {
    egui::pos2(rng.random_range(0.0..SIZE.x), rng.random_range(0.0..SIZE.y))
}

fn check_consistent(app: &Workbench) {
    let s = &app.settings;
    assert!(s.choice.order <= 12, "order {}", s.choice.order);
    assert!(
        (3..=200).contains(&s.choice.window_len),
        "window {}",
        s.choice.window_len
    );
    if let (Some(report), Some(loaded)) = (&app.trial.report, &app.trial.loaded) {
        let sensors = loaded.corrected.trial.sensors();
        assert!(sensors.contains(&report.reference.as_str()));
        assert!(
            report
                .windows
                .iter()
                .enumerate()
                .all(|(i, w)| w.window.number == i + 1)
        );
    }
    for span in &s.choice.manual_spans {
        assert!(span.t0 <= span.t1 && span.t0.is_finite() && span.t1.is_finite());
    }
}

/// SHA-256 of each file.
fn hashes(paths: &[std::path::PathBuf]) -> Vec<String> {
    use sha2::Digest as _;
    paths
        .iter()
        .map(|p| format!("{:x}", sha2::Sha256::digest(std::fs::read(p).unwrap())))
        .collect()
}

#[test]
fn thousands_of_random_inputs_never_panic_and_keep_the_state_consistent() {
    // Every Open… loads these files and every save dialog answers with the first of
    // them: whatever the monkey clicks, no input may change.
    let dir = tempfile::tempdir().unwrap();
    let inputs: Vec<std::path::PathBuf> = boresight_sim::simulate::simulate(
        boresight_sim::simulate::Scenario::ShipPartial,
        boresight_app::DEMO_SEED,
    )
    .write_to(dir.path())
    .unwrap()
    .into_iter()
    .filter(|p| p.extension().is_some_and(|e| e == "csv"))
    .collect();
    let before = hashes(&inputs);
    let app = Workbench::with(
        UiSettings::default(),
        Box::new(FixedDialogs {
            open: Some(inputs.clone()),
            save: Some(inputs[0].clone()),
        }),
    );
    let mut h = Harness::builder()
        .with_size(SIZE)
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    h.run_steps(2);
    let mut rng = ChaCha8Rng::seed_from_u64(20_261_213);
    let mut events = 0;
    for step in 0..1200 {
        match rng.random_range(0..10) {
            0..=3 => {
                let pos = random_pos(&mut rng);
                h.hover_at(pos);
                h.drag_at(pos);
                h.drop_at(pos);
                events += 3;
            }
            4 | 5 => {
                let (from, to) = (random_pos(&mut rng), random_pos(&mut rng));
                h.hover_at(from);
                h.drag_at(from);
                h.step();
                h.hover_at(from.lerp(to, 0.5));
                h.step();
                h.hover_at(to);
                h.drop_at(to);
                events += 5;
            }
            6 => {
                h.hover_at(random_pos(&mut rng));
                h.event(egui::Event::MouseWheel {
                    unit: egui::MouseWheelUnit::Line,
                    delta: egui::vec2(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)),
                    phase: egui::TouchPhase::Move,
                    modifiers: egui::Modifiers::NONE,
                    source: egui::MouseWheelSource::Unknown,
                });
                events += 2;
            }
            7 => {
                let pos = random_pos(&mut rng);
                h.hover_at(pos);
                for pressed in [true, false, true, false] {
                    h.event(egui::Event::PointerButton {
                        pos,
                        button: egui::PointerButton::Primary,
                        pressed,
                        modifiers: egui::Modifiers::NONE,
                    });
                }
                events += 5;
            }
            _ => {
                h.key_press(KEYS[rng.random_range(0..KEYS.len())]);
                events += 1;
            }
        }
        h.step();
        if step % 50 == 0 {
            check_consistent(h.state());
            assert_eq!(hashes(&inputs), before, "an input changed by step {step}");
        }
    }
    assert_eq!(hashes(&inputs), before, "an input changed");
    check_consistent(h.state());
    assert!(events > 3000, "{events} events sent");
    // Still drawing and still answering: reload the demo and see the results again.
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    h.state_mut().trial.load_demo();
    h.state_mut().settings = UiSettings::default();
    h.run_steps(3);
    assert!(
        h.state().trial.report.is_some(),
        "{:?}",
        h.state().trial.analysis_error
    );
    assert!(h.query_all_by_label_contains("Reference fit").count() >= 1);
}
