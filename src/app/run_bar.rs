//! The run bar: Simulate, Optimize, Stop, the progress of the run under way, the status and the last error.

use super::action::Action;
use super::jobs::{BATCH_SHOWN_AFTER, Job, Kind};
use super::plots::{self, palette};
use crate::study::TaskState;

pub struct RunBar<'a> {
    pub job: Option<&'a Job>,
    /// Whether a run can start (a preset is open and nothing runs).
    pub can_start: bool,
    pub status: &'a str,
    pub error: Option<&'a str>,
    /// CPU time of the last frame [s].
    pub frame_cpu: Option<f32>,
    /// The flights of the open study's optimization that was cut short, when one was.
    pub interrupted: Option<usize>,
}

impl RunBar<'_> {
    pub fn ui(&self, ui: &mut egui::Ui) -> Vec<Action> {
        let mut actions = Vec::new();
        ui.horizontal(|ui| {
            for (label, key, kind) in [
                ("Simulate", "F5", Kind::Simulate),
                ("Optimize", "F6", Kind::Optimize),
            ] {
                if ui
                    .add_enabled(self.can_start, egui::Button::new(label))
                    .on_hover_text(key)
                    .clicked()
                {
                    actions.push(Action::Run(kind));
                }
            }
            let stoppable = self.job.is_some_and(|j| !j.is_stopping());
            if ui
                .add_enabled(stoppable, egui::Button::new("Stop"))
                .on_hover_text("Esc: an optimization keeps the best procedure found")
                .clicked()
            {
                actions.push(Action::Stop);
            }
            if let Some(job) = self.job {
                progress(ui, job);
                match job.progress.slow_batch() {
                    Some(states) => tasks(ui, states),
                    // Drawn when it has lasted, even if nothing is heard of it meanwhile.
                    None if job.progress.in_batch() => {
                        ui.ctx().request_repaint_after(BATCH_SHOWN_AFTER)
                    }
                    None => {}
                }
            }
            ui.label(self.status);
            if let Some(cpu) = self.frame_cpu {
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    ui.weak(format!("frame {:.1} ms", cpu * 1e3)).on_hover_text(
                        "CPU time of the last frame: layout, tessellation and the paint call",
                    );
                });
            }
        });
        if let Some(flights) = self.interrupted {
            ui.horizontal(|ui| {
                ui.label(format!(
                    "An optimization of this study was cut short after {flights} flights (the window closed \
                     while it ran)."
                ));
                if ui
                    .button("Resume")
                    .on_hover_text("go on from its flights: none is flown again")
                    .clicked()
                {
                    actions.push(Action::Resume);
                }
                if ui.button("Discard").clicked() {
                    actions.push(Action::DiscardInterrupted);
                }
            });
        }
        if let Some(e) = self.error {
            ui.horizontal(|ui| {
                ui.colored_label(plots::LIMIT, format!("Error: {e}"));
            });
        }
        actions
    }
}

/// The run's progress bar: how far the flight or the optimization has got, and the time left.
fn progress(ui: &mut egui::Ui, job: &Job) {
    let (fraction, left) = job.estimate();
    let p = &job.progress;
    let text = match job.kind {
        Kind::Simulate => format!("flying: x = {:.0} m", p.distance_m),
        Kind::Front(limit, count) if let Some((done, of)) = p.front_solved => format!(
            "Pareto front against {} on {count} points: {done} of {of} optimizations",
            limit.key().replace('_', " ")
        ),
        Kind::Optimize | Kind::Front(..) | Kind::FreeForm(_) => {
            let best = p
                .iterations
                .last()
                .map_or("–".into(), |it| format!("{:.3} m", it.value));
            let stage = p
                .stage
                .as_ref()
                .filter(|s| s.count > 1)
                .map_or(String::new(), |s| {
                    format!("{} stage {}/{} · ", s.fidelity.name(), s.index + 1, s.count)
                });
            let stage = match p.phase {
                Some(phase) => format!("{phase} · "),
                None => stage,
            };
            format!(
                "{stage}iteration {} · best H(X) {best} · {} simulations",
                p.iterations.len().saturating_sub(1),
                p.evaluations
            )
        }
    };
    let eta = left.map_or(String::new(), |d| match job.kind {
        Kind::Simulate => format!(" · {:.1} s left", d.as_secs_f64()),
        Kind::Optimize | Kind::Front(..) | Kind::FreeForm(_) => {
            format!(" · at most {:.0} s left", d.as_secs_f64())
        }
    });
    ui.add(
        egui::ProgressBar::new(fraction)
            .desired_width(520.0)
            .text(format!(
                "{text} · {:.1} s{eta}",
                job.elapsed().as_secs_f64()
            )),
    );
}

/// The batch under way, a square per flight coloured by how it stands (a cluster's queue shows here).
fn tasks(ui: &mut egui::Ui, states: &[TaskState]) {
    let count = |state| states.iter().filter(|s| **s == state).count();
    let side = 9.0;
    let shown = states.len().min(MAX_SQUARES);
    let (rect, response) = ui.allocate_exact_size(
        egui::vec2(shown as f32 * (side + 2.0), side),
        egui::Sense::hover(),
    );
    for (k, state) in states.iter().take(shown).enumerate() {
        let min = rect.min + egui::vec2(k as f32 * (side + 2.0), 0.0);
        let colour = match state {
            TaskState::Queued => palette::GREY,
            TaskState::Running => palette::BLUE,
            TaskState::Retrying => palette::ORANGE,
            TaskState::Done => palette::BLUISH_GREEN,
        };
        ui.painter().rect_filled(
            egui::Rect::from_min_size(min, egui::vec2(side, side)),
            1.0,
            colour,
        );
    }
    response.on_hover_text(format!(
        "this batch's {} flights: {} queued, {} running, {} sent again, {} done",
        states.len(),
        count(TaskState::Queued),
        count(TaskState::Running),
        count(TaskState::Retrying),
        count(TaskState::Done)
    ));
}

/// Most flights of a batch drawn as squares.
const MAX_SQUARES: usize = 64;
