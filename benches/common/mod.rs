//! What the window's benches share: a frame's CPU time and the distribution's report.

use egui_kittest::Harness;
use gyrolab::app::Workbench;
use std::time::{Duration, Instant};

/// A frame: the UI pass, then tessellation of what it drew.
pub fn frame(h: &mut Harness<Workbench>) -> Duration {
    let start = Instant::now();
    h.step();
    let shapes = h.output().shapes.clone();
    let ppp = h.output().pixels_per_point;
    std::hint::black_box(h.ctx.tessellate(shapes, ppp));
    start.elapsed()
}

/// Prints the samples' count, median, 95th percentile and maximum.
pub fn report(what: &str, mut samples: Vec<Duration>) {
    samples.sort();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let at = |q: f64| ms(samples[((samples.len() - 1) as f64 * q).round() as usize]);
    println!(
        "{what}: {} samples, median {:.2} ms, p95 {:.2} ms, max {:.2} ms",
        samples.len(),
        at(0.5),
        at(0.95),
        at(1.0)
    );
}
