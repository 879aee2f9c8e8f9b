//! The workbench's frame time while an optimization runs in the background and while the playback plays, and
//! the live preview's latency after an edit (in 3 DOF and in 6 DOF). The window runs headless under egui_kittest at 1440 × 900 points: a frame here is the UI pass
//! and its tessellation, the CPU work of a real frame (the GPU's painting is not included). Targets: a frame
//! under 16 ms while optimizing, a playback frame under 8 ms, a 25 × 25 landscape within 10 s, a preview's H(X) shown within one 60 Hz frame (16 ms) of the edit (the whole flight, to the safety horizon, follows), a Stop within a
//! fraction of a second.
//!
//! `cargo bench --bench gui` prints the distributions.

mod common;

use common::{frame, report};
use egui_kittest::Harness;
use gyrolab::app::playback::Layout;
use gyrolab::app::{Memory, Tab, Workbench};
use gyrolab::study::Model;
use std::path::Path;
use std::time::{Duration, Instant};

/// Frames while `preset` is optimized a second time, the window showing `tab` with the first optimization's
/// results (the Results view redraws its six plots and the live objective every frame).
fn frames_while_optimizing(preset: &Path, tab: Tab) -> Vec<Duration> {
    let mut h = harness(preset);
    let ctx = h.ctx.clone();
    let mut frames = Vec::new();
    for measured in [false, true] {
        h.state_mut()
            .start(gyrolab::app::jobs::Kind::Optimize, &ctx);
        while h.state().is_running() {
            h.state_mut().memory.tab = tab;
            let f = frame(&mut h);
            if measured {
                frames.push(f);
            }
            std::thread::sleep(Duration::from_millis(16));
        }
    }
    frames
}

/// Drags D1 across its box at 60 frames a second, as a hand does, the study flying `dynamics`; returns the
/// preview's latency for each flight it showed, to the frame that shows its H(X) and to the one that shows it
/// whole.
fn preview_latencies(preset: &Path, dynamics: Model) -> (Vec<Duration>, Vec<Duration>) {
    let mut h = harness(preset);
    h.state_mut().doc.as_mut().unwrap().draft.dynamics = dynamics;
    for _ in 0..10 {
        frame(&mut h);
    }
    let (mut latencies, mut whole) = (Vec::new(), Vec::new());
    let (lo, hi) = {
        let p = &h.state().doc.as_ref().unwrap().loaded().parameters[0];
        (p.min, p.max)
    };
    for k in 0..=240 {
        let d1 = lo + (hi - lo) * (k % 120) as f64 / 120.0;
        h.state_mut().doc.as_mut().unwrap().draft.params[0] = (d1 * 100.0).round() / 100.0;
        // The frame that takes the edit asks for its preview; the window repaints when the flight arrives
        // (the preview thread requests it), so the latency is from the edit to the frame after the arrival.
        let edited = Instant::now();
        frame(&mut h);
        let mut shown = false;
        while h.state().preview.is_busy() && edited.elapsed() < Duration::from_millis(100) {
            std::thread::sleep(Duration::from_micros(200));
            h.state_mut().preview.poll();
            if !shown && h.state().preview.shows_newest() {
                frame(&mut h);
                latencies.push(edited.elapsed());
                shown = true;
            }
        }
        frame(&mut h);
        if !h.state().preview.is_busy() {
            if !shown {
                latencies.push(edited.elapsed());
            }
            whole.push(edited.elapsed());
        }
        // Edits come at 60 a second.
        std::thread::sleep(Duration::from_millis(16).saturating_sub(edited.elapsed()));
    }
    (latencies, whole)
}

/// From Stop, pressed after the optimizer's third iteration, to the frame that shows the kept result (which
/// includes flying the start and the best procedure whole).
fn stop_latencies(preset: &Path, runs: usize) -> Vec<Duration> {
    let mut h = harness(preset);
    let ctx = h.ctx.clone();
    (0..runs)
        .map(|_| {
            h.state_mut()
                .start(gyrolab::app::jobs::Kind::Optimize, &ctx);
            while h
                .state()
                .job
                .as_ref()
                .is_some_and(|j| j.progress.iterations.len() < 4)
            {
                frame(&mut h);
                std::thread::sleep(Duration::from_millis(16));
            }
            let pressed = Instant::now();
            h.state_mut().stop();
            while h.state().is_running() {
                frame(&mut h);
                std::thread::sleep(Duration::from_millis(1));
            }
            pressed.elapsed()
        })
        .collect()
}

/// Frames of the playback of `preset`'s optimum beside its start (ghost or lanes), played at ×1 from the start
/// to the end of the flights.
fn playback_frames(preset: &Path, layout: Layout) -> Vec<Duration> {
    let mut h = harness(preset);
    let ctx = h.ctx.clone();
    h.state_mut()
        .start(gyrolab::app::jobs::Kind::Optimize, &ctx);
    while h.state().is_running() {
        frame(&mut h);
        std::thread::sleep(Duration::from_millis(5));
    }
    let w = h.state_mut();
    w.memory.tab = Tab::Playback;
    w.playback.layout = layout;
    w.playback.seek(0.0);
    w.playback.playing = true;
    let mut frames = Vec::new();
    while h.state().playback.playing {
        frames.push(frame(&mut h));
    }
    frames
}

/// From Compute to the frame that shows the whole 25 × 25 landscape of `preset` over its first two
/// parameters, the window showing it; and the frames meanwhile.
fn landscape_time(preset: &Path) -> (Duration, Vec<Duration>) {
    let mut h = harness(preset);
    h.state_mut().memory.tab = Tab::Landscape;
    frame(&mut h);
    let study = std::sync::Arc::new(h.state().doc.as_ref().unwrap().study());
    let started = Instant::now();
    let ctx = h.ctx.clone();
    h.state_mut().landscape.start(study, &ctx);
    let mut frames = Vec::new();
    while h.state().landscape.is_running() {
        frames.push(frame(&mut h));
        std::thread::sleep(Duration::from_millis(16));
    }
    frame(&mut h);
    (started.elapsed(), frames)
}

fn harness(preset: &Path) -> Harness<'static, Workbench> {
    let presets = preset.parent().unwrap();
    let mut app = Workbench::new(Memory::default(), presets);
    app.open(preset);
    let mut h = Harness::builder()
        .with_size([1440.0, 900.0])
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    for _ in 0..10 {
        frame(&mut h);
    }
    h
}

fn main() {
    // `cargo bench` passes --bench; a filter argument is not supported by this plain harness.
    let presets = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
    println!(
        "{} threads; 1440 x 900 points",
        rayon::current_num_threads()
    );
    for (preset, tab) in [
        ("jump.toml", Tab::Results),
        ("jump.toml", Tab::Editor),
        ("classic.toml", Tab::Results),
    ] {
        let frames = frames_while_optimizing(&presets.join(preset), tab);
        report(
            &format!("frame while optimizing {preset}, {tab:?} view"),
            frames,
        );
    }
    for layout in [Layout::Ghost, Layout::Lanes] {
        let frames = playback_frames(&presets.join("classic.toml"), layout);
        report(
            &format!("playback frame, classic.toml, start and optimum, {layout:?}"),
            frames,
        );
    }
    let (took, frames) = landscape_time(&presets.join("classic.toml"));
    println!(
        "landscape 25 x 25 of classic.toml (D1 x F1): {:.2} s to the last point shown",
        took.as_secs_f64()
    );
    report("frame while the landscape fills", frames);
    for (preset, dynamics) in [
        ("classic.toml", Model::ThreeDof),
        ("jump.toml", Model::ThreeDof),
        ("classic.toml", Model::SixDof),
        ("jump.toml", Model::SixDof),
    ] {
        let (latencies, whole) = preview_latencies(&presets.join(preset), dynamics);
        let model = dynamics.key();
        report(
            &format!("preview latency, dragging D1 of {preset} in {model}, to H(X) shown"),
            latencies,
        );
        report(
            &format!(
                "preview latency, dragging D1 of {preset} in {model}, to the whole flight shown"
            ),
            whole,
        );
    }
    report(
        "stop of a jump optimization, to the result shown",
        stop_latencies(&presets.join("jump.toml"), 5),
    );
}
