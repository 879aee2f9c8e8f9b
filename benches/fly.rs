//! The Fly view in real time: frames at the display's rate (60 Hz, slept between) with the wall clock as the
//! window's time, while the physics flies the student's takeoff under them. A frame here is the UI pass (which
//! flies the physics on to the frame's time) and its tessellation, the CPU work of a real frame (the GPU's
//! painting is not included). Targets: a frame under 8 ms; the flight's clock within one physics step per second
//! of the wall clock at ×1.
//!
//! `cargo bench --bench fly` prints the frame times' distribution and the clock's drift.

mod common;

use common::{frame, report};
use egui::Key;
use egui_kittest::Harness;
use gyrolab::app::{Memory, Tab, Workbench};
use std::path::Path;
use std::time::{Duration, Instant};

fn main() {
    let presets = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
    let mut app = Workbench::new(Memory::default(), &presets);
    app.open(&presets.join("classic.toml"));
    app.memory.tab = Tab::Fly;
    let mut h = Harness::builder()
        .with_size([1440.0, 900.0])
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    let wall = Instant::now();
    let step = |h: &mut Harness<Workbench>| {
        h.input_mut().time = Some(wall.elapsed().as_secs_f64());
        frame(h)
    };
    // An optimum for the ghost, then the takeoff: the stick pulled back for 1.07 s (to the disc at 16°).
    let ctx = h.ctx.clone();
    h.state_mut()
        .start(gyrolab::app::jobs::Kind::Optimize, &ctx);
    while h.state().is_running() {
        step(&mut h);
        std::thread::sleep(Duration::from_millis(16));
    }
    h.state_mut().memory.tab = Tab::Fly;
    h.key_press(Key::Enter);
    step(&mut h);
    let took_off = wall.elapsed().as_secs_f64();
    h.key_down(Key::ArrowDown);
    let mut frames = Vec::new();
    let mut released = false;
    while h.state().fly.is_flying() {
        let frame_start = Instant::now();
        if !released && wall.elapsed().as_secs_f64() - took_off > 1.07 {
            h.key_up(Key::ArrowDown);
            released = true;
        }
        frames.push(step(&mut h));
        std::thread::sleep(Duration::from_micros(16_667).saturating_sub(frame_start.elapsed()));
    }
    let flown = wall.elapsed().as_secs_f64() - took_off;
    let fly = &h.state().fly;
    let flight = fly.flight().expect("a flight");
    let score = fly.score.as_ref().map(|s| s.0.clone());
    report(
        "Fly view frame, classic.toml with the optimum as the ghost",
        frames,
    );
    println!(
        "the flight's clock {:.3} s, its physics {:.3} s (step {} s), the wall clock {flown:.3} s from the takeoff \
         to the frame that ended it: drift {:+.4} s, {:+.5} s per second; H(X) {:?} m",
        fly.clock,
        flight.time(),
        flight.step_s(),
        fly.clock - flown,
        (fly.clock - flown) / flown,
        score.and_then(|s| s.height_at_target_m)
    );
}
