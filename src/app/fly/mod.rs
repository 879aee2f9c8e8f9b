//! The Fly view: the student flies the takeoff in real time from the keyboard or the on-screen stick, the
//! physics at its own fixed step, the flight's clock kept to the wall clock (times the slow motion) whatever the
//! frame rate; a flight of the session (the latest optimum by default) flies alongside as a ghost, with a coach
//! line saying how far the disc and the collective are from its; after the flight, the score card.

mod chase;
mod controls;
mod gauges;
mod score;

use controls::{Keys, moved};
use score::Next;

use crate::app::document::Document;
use crate::app::playback::scene::{self, Camera};
use crate::app::playback::{Pose, Shown};
use crate::app::results::Flight;
use crate::app::widgets::speed_choice;
use crate::control::{Assist, Cockpit, TrainerSpec};
use crate::sim::Trajectory;
use crate::study::Study;
use crate::study::trainer::{PilotFlight, Score};
use crate::study::{FlightId, RunEvent};
use crate::viz::{Recording, Target};
use chase::Chase;
use egui::{Key, Modifiers, Rect, RichText, Sense, UiBuilder};
use gauges::Reading;
use std::sync::Arc;

/// The slow motions offered, times real time.
pub const SPEEDS: [f64; 3] = [1.0, 0.5, 0.25];
/// A frame longer than this (a stall, a dragged window) moves the flight on by this only, so that the student
/// is never flown past what they saw [s].
pub const MAX_FRAME_S: f64 = 0.25;
const PANEL_WIDTH: f32 = 320.0;
const SIDE_VIEW_HEIGHT: f32 = 130.0;
/// The ghost drawn at this opacity.
const GHOST_ALPHA: f32 = 0.4;

/// What the Fly view reports to the workbench.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlyAction {
    /// A flight ended past X: keep it with the session's flights ([`Fly::finished`]).
    Landed,
    /// Save the flight's controls as pilot.csv (a dialog).
    SavePilot,
    /// Fit the paper-form procedure to the flight and take it into the editor.
    FitProcedure,
}

pub struct Fly {
    flight: Option<PilotFlight>,
    /// The study the flight was started from (the views draw its aircraft and limits).
    study: Option<Arc<Study>>,
    /// The flight so far, as the views read it.
    shown: Trajectory,
    /// The flight time the physics is flown to [s]: the wall clock's since the start, times the slow motion,
    /// paused time and time in other views left out.
    pub clock: f64,
    /// The window's frame number and the input's time [s] when the view was last drawn.
    last_frame: Option<(u64, f64)>,
    pub paused: bool,
    /// Times real time, one of `SPEEDS`.
    pub speed: f64,
    /// The controls as the student holds them.
    pub hands: Cockpit,
    /// The flight of the session flown alongside (an index into its flights); none: none.
    pub ghost: Option<usize>,
    /// Whether the student picked the ghost (else it is the latest optimum, or the latest flight).
    ghost_picked: bool,
    /// The score of the flight just ended, the ghost's beside it, and whether it was kept.
    pub score: Option<(Score, Option<Score>, bool)>,
    pub error: Option<String>,
    /// Where each flight is streamed for the Rerun viewer (the window's Rerun choice), and the flight's
    /// recording under way.
    pub record: Option<Target>,
    recording: Option<Recording>,
}

impl Default for Fly {
    fn default() -> Fly {
        Fly {
            flight: None,
            study: None,
            shown: Trajectory {
                samples: Vec::new(),
                liftoff: None,
                target: None,
            },
            clock: 0.0,
            last_frame: None,
            paused: false,
            speed: 1.0,
            hands: Cockpit::default(),
            ghost: None,
            ghost_picked: false,
            score: None,
            error: None,
            record: None,
            recording: None,
        }
    }
}

impl Fly {
    /// A new flight of `study` from its start, the controls where the start has them; an error (a 3-DOF study)
    /// is shown in the view.
    pub fn start(&mut self, study: Study) {
        self.score = None;
        self.clock = 0.0;
        self.last_frame = None;
        self.paused = false;
        self.hands = study.cockpit_at_start();
        self.end_recording();
        match PilotFlight::new(&study, self.hands) {
            Ok(flight) => {
                // Recorded as a simulation is: a viewer that cannot be reached is said, and the flight flies.
                let warned = std::cell::RefCell::new(None);
                let opened = Recording::open(
                    self.record.as_ref(),
                    flight.study(),
                    FlightId::SIMULATION,
                    &|w| *warned.borrow_mut() = Some(w),
                );
                self.recording = opened.unwrap_or_else(|e| {
                    *warned.borrow_mut() = Some(e.to_string());
                    None
                });
                self.error = warned.into_inner();
                let mut record = Recording::sink(&mut self.recording);
                record(&RunEvent::FlightStarted {
                    flight: FlightId::SIMULATION,
                });
                for sample in flight.samples() {
                    record(&RunEvent::Sample {
                        flight: FlightId::SIMULATION,
                        sample,
                    });
                }
                self.study = Some(Arc::new(study));
                self.shown = Trajectory {
                    samples: flight.samples().to_vec(),
                    liftoff: None,
                    target: None,
                };
                self.flight = Some(flight);
            }
            Err(e) => {
                self.flight = None;
                self.error = Some(e.to_string());
            }
        }
    }

    /// The flight under way or just ended.
    pub fn flight(&self) -> Option<&PilotFlight> {
        self.flight.as_ref()
    }

    pub fn is_flying(&self) -> bool {
        self.flight.as_ref().is_some_and(|f| !f.ended())
    }

    /// The flight just ended, as the session keeps it: its study (from the cockpit) and its evaluation.
    pub fn finished(&self) -> Option<(Study, crate::study::Evaluation)> {
        let flight = self.flight.as_ref().filter(|f| f.ended())?;
        let evaluation = flight.evaluation().ok()?;
        Some((flight.study().clone(), evaluation))
    }

    /// The view; `doc` is the open study (its `[trainer]` settings edited here), `flights` the session's (for
    /// the ghost).
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        doc: Option<&mut Document>,
        flights: &[Flight],
    ) -> Vec<FlyAction> {
        let mut actions = Vec::new();
        let Some(doc) = doc else {
            ui.label("Open a preset (Ctrl+O) to fly it.");
            return actions;
        };
        self.ghost = self.ghost.filter(|&i| i < flights.len());
        if !self.ghost_picked {
            let optimum = flights
                .iter()
                .rposition(|f| f.name.starts_with("optimized"));
            self.ghost = optimum.or(flights.len().checked_sub(1));
        }
        let keys = self.keys(ui);
        if self.toolbar(ui, &mut doc.draft.trainer, flights) || keys {
            self.start(doc.study());
        }
        // The frame's time, taken after a start (which forgets the last frame's) so that a flight starts at 0 s;
        // none after frames in another view, which hold the flight where it was.
        let (number, now) = (ui.ctx().cumulative_frame_nr(), ui.input(|i| i.time));
        let frame = match self.last_frame {
            Some((last, t)) if number <= last + 1 => (now - t).clamp(0.0, MAX_FRAME_S),
            _ => 0.0,
        };
        self.last_frame = Some((number, now));
        if let Some(e) = &self.error {
            ui.colored_label(crate::app::plots::LIMIT, e);
        }
        self.fly_on(ui, frame, &mut actions);
        if self.flight.is_none() {
            ui.label(
                "Press Fly (Enter) to take off. The stick: arrows or W A S D; pedals Q E; throttle Page Up / \
                 Page Down, with Shift the collective; P the pre-rotator, B the brakes; Space pauses, R \
                 restarts, M slows the flight down.",
            );
            return actions;
        }
        let ghost = self.ghost.map(|i| Shown::of(&flights[i]));
        let Some(study) = self.study.clone() else {
            return actions;
        };
        if self.view(ui, &study, ghost, &mut actions) {
            self.start(doc.study());
        }
        actions
    }

    /// The view's own keys: Enter flies, R restarts, Space pauses, M steps through the slow motions; whether
    /// a flight is to start.
    fn keys(&mut self, ui: &egui::Ui) -> bool {
        if ui.ctx().text_edit_focused() {
            return false;
        }
        let (enter, restart, pause, slow) = ui.input_mut(|i| {
            (
                i.consume_key(Modifiers::NONE, Key::Enter),
                i.consume_key(Modifiers::NONE, Key::R),
                i.consume_key(Modifiers::NONE, Key::Space),
                i.consume_key(Modifiers::NONE, Key::M),
            )
        });
        if pause && self.is_flying() {
            self.paused = !self.paused;
        }
        if slow {
            let k = SPEEDS.iter().position(|&s| s == self.speed).unwrap_or(0);
            self.speed = SPEEDS[(k + 1) % SPEEDS.len()];
        }
        restart || (enter && !self.is_flying())
    }

    /// The buttons, the slow motion, the ghost and the next flight's `[trainer]` settings; whether Fly was
    /// pressed.
    fn toolbar(
        &mut self,
        ui: &mut egui::Ui,
        trainer: &mut TrainerSpec,
        flights: &[Flight],
    ) -> bool {
        let mut fly = false;
        ui.horizontal_wrapped(|ui| {
            let label = if self.flight.is_some() {
                "Fly again"
            } else {
                "Fly"
            };
            fly = ui.button(label).on_hover_text("Enter, R").clicked();
            ui.add_enabled_ui(self.is_flying(), |ui| {
                let label = if self.paused { "Resume" } else { "Pause" };
                if ui.button(label).on_hover_text("Space").clicked() {
                    self.paused = !self.paused;
                }
            });
            speed_choice(ui, &mut self.speed, &SPEEDS).on_hover_text("M");
            ui.separator();
            let ghost = ui.label("ghost");
            let name = |i: Option<usize>| i.map_or("none".to_string(), |i| flights[i].name.clone());
            egui::ComboBox::from_id_salt(ghost.id)
                .selected_text(name(self.ghost))
                .width(200.0)
                .show_ui(ui, |ui| {
                    let mut picked = ui.selectable_value(&mut self.ghost, None, "none").clicked();
                    for (i, f) in flights.iter().enumerate().rev() {
                        picked |= ui
                            .selectable_value(&mut self.ghost, Some(i), &f.name)
                            .clicked();
                    }
                    self.ghost_picked |= picked;
                })
                .response
                .labelled_by(ghost.id);
            ui.separator();
            let assist = ui.label("assist");
            egui::ComboBox::from_id_salt(assist.id)
                .selected_text(trainer.assist.key())
                .width(80.0)
                .show_ui(ui, |ui| {
                    for a in Assist::ALL {
                        ui.selectable_value(&mut trainer.assist, a, a.key());
                    }
                })
                .response
                .labelled_by(assist.id)
                .on_hover_text(
                    "what the pilot model flies for you, from the next flight: attitude (the stick asks for \
                     the disc's pitch to the horizon; wings level, centre line), lateral (wings level, centre \
                     line), none",
                );
            engine_failure(ui, trainer);
            if let Some(f) = &self.flight {
                ui.separator();
                ui.monospace(format!("t = {:.2} s", f.time()));
                if self.paused {
                    ui.strong("paused");
                }
            }
        });
        fly
    }

    /// Moves the controls by the keys held and the flight on by the frame's time (none while paused or over).
    fn fly_on(&mut self, ui: &egui::Ui, frame_s: f64, actions: &mut Vec<FlyAction>) {
        let Some(flight) = &mut self.flight else {
            return;
        };
        if flight.ended() || self.paused {
            return;
        }
        let keys = Keys::read(ui.ctx());
        let dt = frame_s * self.speed;
        self.hands = moved(self.hands, &keys, dt);
        self.clock += dt;
        if let Err(e) = flight.advance(self.clock, self.hands) {
            self.error = Some(e.to_string());
        }
        let samples = flight.samples();
        let new = self.shown.samples.len()..samples.len();
        self.shown.samples.extend_from_slice(&samples[new.clone()]);
        (self.shown.liftoff, self.shown.target) = flight.crossings();
        let mut record = Recording::sink(&mut self.recording);
        for sample in &samples[new] {
            record(&RunEvent::Sample {
                flight: FlightId::SIMULATION,
                sample,
            });
        }
        if !flight.ended() {
            ui.ctx().request_repaint();
            return;
        }
        if let Ok(evaluation) = flight.evaluation() {
            record(&RunEvent::FlightFinished {
                flight: FlightId::SIMULATION,
                evaluation: &evaluation,
            });
        }
        drop(record);
        let score = flight.score();
        let kept = score.height_at_target_m.is_some();
        self.score = Some((score, None, kept));
        if kept {
            actions.push(FlyAction::Landed);
        }
        self.end_recording();
    }

    /// Closes the flight's recording (a file is renamed into place).
    fn end_recording(&mut self) {
        if let Err(e) = Recording::close(self.recording.take(), Ok(()), &|_| {}) {
            self.error = Some(e.to_string());
        }
    }

    /// The chase view over the side view, the instruments and the coach line beside them, the score card
    /// over the chase view once the flight is over; whether the card asks to fly again.
    fn view(
        &mut self,
        ui: &mut egui::Ui,
        study: &Study,
        ghost: Option<Shown>,
        actions: &mut Vec<FlyAction>,
    ) -> bool {
        let t = self.shown.final_time();
        let Some(me) = Reading::at(study, &self.shown, t) else {
            return false;
        };
        // The ghost while it flies: past its end it is gone, not held where it stopped.
        let other = ghost
            .filter(|g| t <= g.trajectory.final_time())
            .and_then(|g| Reading::at(g.study, g.trajectory, t));
        let area = ui.available_rect_before_wrap();
        // A small window keeps a share of itself for the views.
        let panel = PANEL_WIDTH.min(0.45 * area.width());
        let side_height = SIDE_VIEW_HEIGHT.min(0.3 * area.height());
        let (scene_rect, side) = area.split_left_right_at_x(area.right() - panel);
        let (chase_rect, side_view) =
            scene_rect.split_top_bottom_at_y(scene_rect.bottom() - side_height);
        ui.allocate_rect(scene_rect, Sense::hover());
        let painter = ui.painter_at(scene_rect);
        let target = study.setup.target_distance_m;
        let chase = Chase::behind(chase_rect, &me.pose);
        chase.world(&painter, target);
        if let (Some(g), Some(o)) = (ghost, &other) {
            let lane = chase::GHOST_LANE_M;
            chase.aircraft(&painter, &g.study.aircraft, &o.pose, GHOST_ALPHA, lane);
        }
        chase.aircraft(&painter, &study.aircraft, &me.pose, 1.0, 0.0);
        side_strip(
            &painter,
            side_view,
            study,
            &self.shown,
            &me.pose,
            ghost,
            other.as_ref(),
        );
        ui.scope_builder(UiBuilder::new().max_rect(side.shrink(6.0)), |ui| {
            if let Some(stick) = gauges::panel(ui, study, &me, other.as_ref(), &self.hands) {
                [self.hands.stick_pitch, self.hands.stick_roll] = stick;
            }
            ui.separator();
            coach(ui, &me.pose, other.as_ref().map(|o| &o.pose));
        });
        if let Some((mine, theirs, kept)) = &mut self.score {
            if theirs.is_none() {
                *theirs = ghost.map(|g| Score::of(g.study, g.trajectory));
            }
            let card = Rect::from_center_size(chase_rect.center(), egui::vec2(520.0, 380.0))
                .intersect(chase_rect);
            let mut next = None;
            ui.scope_builder(UiBuilder::new().max_rect(card), |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    next = score::card(ui, mine, theirs.as_ref(), *kept);
                });
            });
            match next {
                Some(Next::FlyAgain) => return true,
                Some(Next::SavePilot) => actions.push(FlyAction::SavePilot),
                Some(Next::FitProcedure) => actions.push(FlyAction::FitProcedure),
                None => {}
            }
        }
        false
    }
}

/// The next flight's engine failure: none, at a flight time, or once the wheels reach a height.
fn engine_failure(ui: &mut egui::Ui, trainer: &mut TrainerSpec) {
    optional(
        ui,
        "engine fails at",
        &mut trainer.engine_failure_s,
        (12.0, 600.0),
        " s",
    );
    optional(
        ui,
        "or at",
        &mut trainer.engine_failure_height_m,
        (5.0, 1000.0),
        " m up",
    );
}

/// A value that may be set: a checkbox, and the value (`default` when first set, 0 to `max`) beside it.
fn optional(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut Option<f64>,
    (default, max): (f64, f64),
    unit: &str,
) {
    let mut set = value.is_some();
    ui.checkbox(&mut set, label);
    let mut v = value.unwrap_or(default);
    ui.add_enabled(
        set,
        egui::DragValue::new(&mut v)
            .range(0.0..=max)
            .suffix(unit)
            .speed(0.1),
    );
    *value = set.then_some(v);
}

/// The side view of the takeoff as the playback draws it: the runway, the path so far, the aircraft and the
/// ghost.
fn side_strip(
    painter: &egui::Painter,
    rect: Rect,
    study: &Study,
    shown: &Trajectory,
    me: &Pose,
    ghost: Option<Shown>,
    other: Option<&Reading>,
) {
    let painter = painter.with_clip_rect(rect);
    let painter = &painter;
    painter.rect_filled(rect, 0.0, egui::Color32::from_rgb(28, 34, 44));
    let cam = Camera::following(rect, me, 60.0);
    scene::runway(painter, &cam, study.setup.target_distance_m);
    scene::trail(painter, &cam, shown, me.t, false);
    if let (Some(g), Some(o)) = (ghost, other) {
        scene::trail(painter, &cam, g.trajectory, me.t, true);
        scene::aircraft(painter, &cam, &g.study.aircraft, &o.pose, GHOST_ALPHA);
    }
    scene::aircraft(painter, &cam, &study.aircraft, me, 1.0);
}

/// How far the disc's pitch and the collective are from the ghost's at this moment.
fn coach(ui: &mut egui::Ui, me: &Pose, ghost: Option<&Pose>) {
    let deg = f64::to_degrees;
    ui.label(format!(
        "disc {:.1}° to the horizon, collective {:.1}°",
        deg(me.disc_pitch),
        deg(me.theta0)
    ));
    let Some(g) = ghost else {
        ui.weak("pick a ghost to be coached against it");
        return;
    };
    let disc = deg(g.disc_pitch - me.disc_pitch);
    let collective = deg(g.theta0 - me.theta0);
    let say = |d: f64, more: &str, less: &str| {
        if d.abs() < 0.5 {
            "as the ghost".to_string()
        } else if d > 0.0 {
            format!("{more} {:.1}°", d.abs())
        } else {
            format!("{less} {:.1}°", d.abs())
        }
    };
    ui.label(
        RichText::new(format!(
            "coach: disc {} · collective {}",
            say(disc, "back", "forward"),
            say(collective, "up", "down")
        ))
        .color(crate::app::plots::palette::SKY_BLUE),
    );
}
