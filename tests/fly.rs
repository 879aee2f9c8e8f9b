//! The Fly view driven by the keyboard as a student drives it (egui_kittest): Ctrl+6 opens it, Enter takes
//! off, the arrows, A D and Q E held and let go frame by frame fly the classic takeoff past X, and the score card
//! shows it; the flight joins the session's, is recorded for the Rerun viewer, and its controls fly again to the
//! same H(X); the on-screen stick follows a drag; a small window flies too, and another view holds the flight.

mod common;

use common::student::student;
use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gyrolab::app::{Memory, Rerun, Tab, Workbench};
use rerun::StoreKind;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::path::{Path, PathBuf};

fn presets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("presets")
}

/// The window on the classic takeoff at `size` points, its frames 1/60 s apart.
fn window(size: [f32; 2]) -> Harness<'static, Workbench> {
    let mut app = Workbench::new(Memory::default(), &presets());
    app.open(&presets().join("classic.toml"));
    Harness::builder()
        .with_size(size)
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app)
}

/// A control moved by two keys toward where the student wants it: the key that moves it that way held while
/// it is more than `band` off, both let go inside it.
fn steer(
    h: &Harness<Workbench>,
    held: &mut [bool; 2],
    keys: [Key; 2],
    now: f64,
    wanted: f64,
    band: f64,
) {
    let want = [wanted > now + band, wanted < now - band];
    for k in 0..2 {
        if want[k] != held[k] {
            if want[k] {
                h.key_down(keys[k]);
            } else {
                h.key_up(keys[k]);
            }
            held[k] = want[k];
        }
    }
}

#[test]
fn the_keyboard_flies_a_takeoff_past_x_in_the_fly_view() {
    let mut h = window([1440.0, 900.0]);
    h.step();
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num6);
    h.step();
    assert_eq!(h.state().memory.tab, Tab::Fly);
    // Recorded for the Rerun viewer as a simulation is.
    let dir = common::scratch("fly-recording");
    let rrd = dir.join("trainer.rrd");
    h.state_mut().memory.rerun = Rerun::File(rrd.clone());
    h.key_press(Key::Enter);
    h.step();
    let took_off = h.ctx.input(|i| i.time);
    assert!(h.state().fly.is_flying(), "{:?}", h.state().fly.error);
    let study = h.state().doc.as_ref().unwrap().study();
    // Back and forward, right and left, right and left pedal.
    let (mut pitch, mut roll, mut pedal) = ([false; 2], [false; 2], [false; 2]);
    let mut frames = 0;
    while h.state().fly.is_flying() {
        frames += 1;
        assert!(frames < 60 * 90, "still flying after 90 s");
        let fly = &h.state().fly;
        let wanted = student(&study, fly.flight().and_then(|f| f.samples().last()));
        let hands = fly.hands;
        steer(
            &h,
            &mut pitch,
            [Key::ArrowDown, Key::ArrowUp],
            hands.stick_pitch,
            wanted.stick_pitch,
            0.02,
        );
        steer(
            &h,
            &mut roll,
            [Key::D, Key::A],
            hands.stick_roll,
            wanted.stick_roll,
            0.05,
        );
        steer(
            &h,
            &mut pedal,
            [Key::E, Key::Q],
            hands.pedal,
            wanted.pedal,
            0.05,
        );
        h.step();
    }
    let landed = h.ctx.input(|i| i.time);
    let fly = &h.state().fly;
    let (score, _, kept) = fly.score.as_ref().expect("a score card");
    let height = score.height_at_target_m.expect("past X");
    assert!(score.failure.is_none() && *kept, "{score:?}");
    assert!(height > 0.3, "H(X) = {height} m");
    h.step();
    h.get_by_label("Fit a procedure to this flight");
    let w = h.state();
    let kept = w.results.flights.last().expect("the flight is kept");
    assert!(kept.name.starts_with("pilot flight"));
    assert_eq!(kept.evaluation.objective_m.to_bits(), height.to_bits());
    // The flight's clock is the frames' time from the takeoff to the end (to the frame or two a key press
    // takes), and the physics is within a step of it.
    let flight = w.fly.flight().unwrap();
    let elapsed = landed - took_off;
    assert!(
        (w.fly.clock - elapsed).abs() <= 2.0 / 60.0 + 1e-9,
        "{} s flown in {elapsed} s",
        w.fly.clock
    );
    assert!(w.fly.clock - flight.time() < flight.step_s());
    // The recording holds the rotor's speed every 0.1 s of the flight, to its end.
    let rows = rows_of(&rrd, "rotor/rpm/simulation");
    let every = (flight.time() / 0.1 + 1e-6).floor() as usize + 1;
    assert_eq!(rows, every, "{} s flown", flight.time());
    // What the keys flew flies again from its controls, to the same bits.
    let again = study
        .from_cockpit(flight.history().clone())
        .unwrap()
        .evaluate(&[])
        .unwrap();
    assert_eq!(again.objective_m.to_bits(), height.to_bits());
    // The procedure fitted to the flight goes into the editor, inside its boxes: the student held the disc at
    // 16° from 4 s on, the collective at 3°.
    let fitted = study.fit_procedure(&flight.trajectory()).unwrap();
    h.get_by_label("Fit a procedure to this flight").click();
    h.step();
    h.step();
    let w = h.state();
    assert_eq!(w.memory.tab, Tab::Editor);
    let draft = &w.doc.as_ref().unwrap().draft.params;
    assert_eq!(draft, &fitted);
    for (v, p) in draft.iter().zip(&study.parameters) {
        assert!((p.min..=p.max).contains(v), "{} = {v}", p.name);
    }
    assert!(
        (draft[1] - 16.0).abs() < 1.0 && (draft[2] - 3.0).abs() < 1e-3,
        "{draft:?}"
    );
}

/// In a small, zoomed window the view still lays out and flies to the score card; while another view is shown
/// the flight waits, and it goes on from where it was when the Fly view is back.
#[test]
fn a_small_window_flies_and_another_view_holds_the_flight() {
    let mut h = window([640.0, 420.0]);
    h.ctx.set_zoom_factor(1.5);
    h.step();
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num6);
    h.key_press(Key::Enter);
    h.step();
    assert!(h.state().fly.is_flying(), "{:?}", h.state().fly.error);
    for _ in 0..60 {
        h.step();
    }
    assert!(
        h.state().fly.clock > 0.9,
        "{} s after a second",
        h.state().fly.clock
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num4);
    h.step();
    assert_eq!(h.state().memory.tab, Tab::Playback);
    let before = h.state().fly.clock;
    for _ in 0..120 {
        h.step();
    }
    assert_eq!(
        h.state().fly.clock,
        before,
        "the flight waits in another view"
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num6);
    h.step();
    let after = h.state().fly.clock - before;
    assert!(
        (0.0..1.5 / 60.0).contains(&after),
        "it goes on from where it was: {after} s"
    );
    let mut frames = 0;
    while h.state().fly.is_flying() {
        frames += 1;
        assert!(frames < 60 * 90, "still flying after 90 s");
        h.step();
    }
    h.step();
    assert!(h.state().fly.score.is_some());
}

/// Dragging the on-screen stick moves the stick: to the top right of its box is forward and right.
#[test]
fn dragging_the_on_screen_stick_moves_it() {
    let mut h = window([1440.0, 900.0]);
    h.step();
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num6);
    h.key_press(Key::Enter);
    h.step();
    h.step();
    let stick = h.get_by_label("stick").rect();
    let (from, to) = (
        stick.center(),
        egui::pos2(
            stick.center().x + 0.25 * stick.width(),
            stick.top() + 0.1 * stick.height(),
        ),
    );
    h.hover_at(from);
    h.step();
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    };
    h.event(button(from, true));
    h.step();
    for k in 1..=5 {
        h.event(egui::Event::PointerMoved(
            from + (to - from) * (k as f32 / 5.0),
        ));
        h.step();
    }
    let hands = h.state().fly.hands;
    assert!(hands.stick_pitch < -0.8, "forward: {hands:?}");
    assert!(hands.stick_roll > 0.5, "right: {hands:?}");
    h.event(button(to, false));
    h.step();
}

/// The temporal rows of `entity` in the recording at `path`.
fn rows_of(path: &Path, entity: &str) -> usize {
    let reader =
        std::io::BufReader::new(std::fs::File::open(path).expect("the recording is written"));
    let mut rows = 0;
    for msg in DecoderApp::decode_lazy(reader) {
        if let LogMsg::ArrowMsg(store, arrow) = msg.expect("a valid recording")
            && store.kind() == StoreKind::Recording
        {
            let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
            if !chunk.is_static()
                && chunk.entity_path().to_string().trim_start_matches('/') == entity
            {
                rows += chunk.num_rows();
            }
        }
    }
    rows
}
