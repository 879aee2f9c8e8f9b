//! The playback: a flight of the session (or the one being flown) shown as the gyroplane taking off, with a
//! second flight beside it as a ghost on the same runway or in a lane of its own, instruments beside the view,
//! and a transport (play, pause, scrub, speed, loop). Its time is the cursor of the results' and the
//! comparison's plots.

mod instruments;
mod pose;
pub mod scene;

pub use pose::Pose;

use crate::app::flow_pictures::planes_at;
use crate::app::results::Flight;
use crate::app::widgets::speed_choice;
use crate::flow::{Plane, PlaneField};
use crate::sim::Trajectory;
use crate::study::{Model, Study};
use crate::viz::colormap::{FLOW_SPEED, plane_rgb};
use egui::{Key, Modifiers, Rect, Sense, UiBuilder, vec2};

/// The playback speeds offered, times real time.
pub const SPEEDS: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];
/// A frame's time step is capped at this, so that a stalled frame does not jump the playback [s].
const MAX_FRAME_S: f64 = 0.1;
/// The arrow keys move the playback by this; with Shift, ten times more [s].
pub const KEY_STEP_S: f64 = 0.1;
const INSTRUMENTS_WIDTH: f32 = 260.0;
const SKY: egui::Color32 = egui::Color32::from_rgb(28, 34, 44);
/// The opacity of a ghost.
const GHOST_ALPHA: f32 = 0.35;
const OVERVIEW_HEIGHT: f32 = 72.0;
/// How much of the runway the view shows, and its bounds [m].
const DEFAULT_WIDTH_M: f64 = 40.0;
const WIDTH_RANGE_M: (f64, f64) = (12.0, 400.0);

/// How the second flight is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// On the same runway, translucent.
    Ghost,
    /// In a lane of its own above, at the same scale.
    Lanes,
}

/// A flight as the playback draws it.
#[derive(Clone, Copy)]
pub struct Shown<'a> {
    pub name: &'a str,
    pub study: &'a Study,
    pub trajectory: &'a Trajectory,
    /// H at the target distance, for a flight that got there.
    pub objective_m: Option<f64>,
    /// The flow's planes over the flight (flown in the flow): the symmetry plane is drawn behind the aircraft.
    pub flow: &'a [(f64, Vec<PlaneField>)],
}

impl<'a> Shown<'a> {
    pub fn of(flight: &'a Flight) -> Shown<'a> {
        Shown {
            name: &flight.name,
            study: &flight.study,
            trajectory: &flight.evaluation.trajectory,
            objective_m: Some(flight.evaluation.objective_m),
            flow: &flight.flow,
        }
    }
}

pub struct Playback {
    /// The flight time shown [s].
    pub t: f64,
    pub playing: bool,
    /// Times real time, one of `SPEEDS`.
    pub speed: f64,
    pub looping: bool,
    /// The flight of interest and the one shown with it (indices into the results' flights).
    pub main: Option<usize>,
    pub other: Option<usize>,
    pub layout: Layout,
    /// How much of the runway the view shows [m].
    pub width_m: f64,
    /// The flow picture drawn last: its flight, its time, its texture.
    flow_picture: Option<(String, f64, egui::TextureHandle)>,
}

impl Default for Playback {
    fn default() -> Self {
        Playback {
            t: 0.0,
            playing: false,
            speed: 1.0,
            looping: false,
            main: None,
            other: None,
            layout: Layout::Ghost,
            width_m: DEFAULT_WIDTH_M,
            flow_picture: None,
        }
    }
}

impl Playback {
    /// Shows a new run from its start, playing: its last flight (the optimum or the simulation) and, for an
    /// optimization, the start beside it.
    pub fn show_run(&mut self, flights: usize, optimization: bool) {
        self.main = flights.checked_sub(1);
        self.other = if optimization {
            flights.checked_sub(2)
        } else {
            None
        };
        self.t = 0.0;
        self.playing = true;
    }

    /// Moves the playback to `t` and holds it there.
    pub fn seek(&mut self, t: f64) {
        self.t = t.max(0.0);
        self.playing = false;
    }

    /// The playback view of the session's `flights`; `live` is the flight being flown, which the playback then
    /// follows.
    pub fn ui(&mut self, ui: &mut egui::Ui, flights: &[Flight], live: Option<Shown>) {
        let last = flights.len().checked_sub(1);
        // Indices into the flights kept (a flight dropped from the front leaves none past their end).
        self.main = self.main.filter(|&i| i < flights.len()).or(last);
        self.other = self.other.filter(|&i| i < flights.len());
        let (main, other) = match live {
            Some(l) => (Some(l), None),
            None => (
                self.main.map(|i| Shown::of(&flights[i])),
                self.other.map(|i| Shown::of(&flights[i])),
            ),
        };
        let Some(main) = main else {
            ui.label("Run a simulation (F5) or an optimization (F6) to watch it take off here.");
            return;
        };
        let end = main
            .trajectory
            .final_time()
            .max(other.map_or(0.0, |o| o.trajectory.final_time()));
        if live.is_some() {
            self.t = main.trajectory.final_time();
        } else {
            self.keys(ui, end);
            self.advance(ui, end);
        }
        self.transport(ui, flights, end, live.is_some());
        ui.separator();
        self.view(ui, main, other);
    }

    fn keys(&mut self, ui: &egui::Ui, end: f64) {
        if ui.ctx().text_edit_focused() {
            return;
        }
        ui.input_mut(|i| {
            if i.consume_key(Modifiers::NONE, Key::Space) {
                self.playing = !self.playing;
                if self.playing && self.t >= end {
                    self.t = 0.0;
                }
            }
            for (key, sign) in [(Key::ArrowLeft, -1.0), (Key::ArrowRight, 1.0)] {
                if i.consume_key(Modifiers::SHIFT, key) {
                    self.seek((self.t + sign * 10.0 * KEY_STEP_S).min(end));
                } else if i.consume_key(Modifiers::NONE, key) {
                    self.seek((self.t + sign * KEY_STEP_S).min(end));
                }
            }
            if i.consume_key(Modifiers::NONE, Key::Home) {
                self.seek(0.0);
            }
            if i.consume_key(Modifiers::NONE, Key::End) {
                self.seek(end);
            }
            if i.consume_key(Modifiers::NONE, Key::L) {
                self.layout = match self.layout {
                    Layout::Ghost => Layout::Lanes,
                    Layout::Lanes => Layout::Ghost,
                };
            }
        });
    }

    /// Moves the time on by the frame's, times the speed; at the end, loops or stops.
    fn advance(&mut self, ui: &egui::Ui, end: f64) {
        if !self.playing {
            return;
        }
        let dt = f64::from(ui.input(|i| i.stable_dt)).min(MAX_FRAME_S);
        self.t += dt * self.speed;
        if self.t >= end {
            if self.looping {
                self.t = 0.0;
            } else {
                self.t = end;
                self.playing = false;
            }
        }
        ui.ctx().request_repaint();
    }

    fn transport(&mut self, ui: &mut egui::Ui, flights: &[Flight], end: f64, live: bool) {
        // Wrapped, so that a zoomed window keeps the view and the instruments inside it.
        ui.horizontal_wrapped(|ui| {
            ui.add_enabled_ui(!live, |ui| {
                let label = if self.playing { "Pause" } else { "Play" };
                if ui.button(label).on_hover_text("Space").clicked() {
                    self.playing = !self.playing;
                    if self.playing && self.t >= end {
                        self.t = 0.0;
                    }
                }
                let time = ui.label("time");
                // The slider rounds what it shows: it edits a copy, and only the user's own move is taken.
                let mut t = self.t;
                let slider = egui::Slider::new(&mut t, 0.0..=end.max(0.01))
                    .suffix(" s")
                    .fixed_decimals(2);
                let scrub = ui
                    .add(slider)
                    .labelled_by(time.id)
                    .on_hover_text("← → 0.1 s, Shift 1 s, Home, End");
                if scrub.changed() && (scrub.dragged() || scrub.clicked() || scrub.has_focus()) {
                    self.seek(t);
                }
                speed_choice(ui, &mut self.speed, &SPEEDS);
                ui.checkbox(&mut self.looping, "loop");
            });
            if live {
                ui.weak("following the flight under way");
                return;
            }
            ui.separator();
            pick(ui, "flight", flights, &mut self.main, false);
            pick(ui, "with", flights, &mut self.other, true);
            ui.selectable_value(&mut self.layout, Layout::Ghost, "ghost")
                .on_hover_text("L");
            ui.selectable_value(&mut self.layout, Layout::Lanes, "lanes")
                .on_hover_text("L");
            let width = ui.label("view");
            ui.add(
                egui::Slider::new(&mut self.width_m, WIDTH_RANGE_M.0..=WIDTH_RANGE_M.1)
                    .logarithmic(true)
                    .suffix(" m"),
            )
            .labelled_by(width.id);
        });
    }

    /// The side view (one lane, or two), its overview strip and the instruments.
    fn view(&mut self, ui: &mut egui::Ui, main: Shown, other: Option<Shown>) {
        let area = ui.available_rect_before_wrap();
        let (scene_rect, side) = area.split_left_right_at_x(area.right() - INSTRUMENTS_WIDTH);
        let (lanes_rect, overview_rect) =
            scene_rect.split_top_bottom_at_y(scene_rect.bottom() - OVERVIEW_HEIGHT);
        let response = ui.allocate_rect(scene_rect, Sense::hover());
        let painter = ui.painter_at(scene_rect);
        let pose_of = |s: Shown| Pose::at(s.trajectory, self.t);
        let (main_pose, other_pose) = (pose_of(main), other.and_then(pose_of));
        let target = main.study.setup.target_distance_m;
        let on = OnRunway::new;
        let main_on = on(main, main_pose, false, false);
        let lanes: Vec<(Rect, Vec<OnRunway>)> = match (other, self.layout) {
            (Some(o), Layout::Lanes) => {
                let (top, bottom) = lanes_rect.split_top_bottom_at_fraction(0.5);
                vec![
                    (top.shrink(2.0), vec![on(o, other_pose, true, false)]),
                    (bottom.shrink(2.0), vec![main_on]),
                ]
            }
            (Some(o), Layout::Ghost) => {
                vec![(lanes_rect, vec![on(o, other_pose, true, true), main_on])]
            }
            (None, _) => vec![(lanes_rect, vec![main_on])],
        };
        let mut shown = (0.0, 0.0);
        for (rect, flights) in &lanes {
            if let Some(cam) = self.lane(&painter, *rect, flights, target) {
                shown = (cam.left_m, cam.left_m + self.width_m);
            }
        }
        scene::force_key(&painter, lanes_rect);
        let overview: Vec<(&Trajectory, Option<Pose>, bool)> = other
            .map(|o| (o.trajectory, other_pose, true))
            .into_iter()
            .chain(Some((main.trajectory, main_pose, false)))
            .collect();
        // In 6 DOF the strip is shared with the track seen from above.
        let (side_rect, above_rect) = if main.study.dynamics.model == Model::SixDof {
            let (a, b) = overview_rect.split_left_right_at_fraction(0.5);
            (a, Some(b))
        } else {
            (overview_rect, None)
        };
        scene::overview(&painter, side_rect.shrink(2.0), &overview, target, shown);
        if let Some(rect) = above_rect {
            scene::from_above(&painter, rect.shrink(2.0), &overview, target);
        }
        response.on_hover_text("the takeoff at the playback's time");
        ui.scope_builder(UiBuilder::new().max_rect(side.shrink(6.0)), |ui| {
            ui.strong(main.name);
            let top = [Some(main), other]
                .into_iter()
                .flatten()
                .flat_map(|f| f.trajectory.samples.iter().map(|s| s.height()))
                .fold(10.0, f64::max);
            instruments::ui(
                ui,
                main.study,
                main_pose.as_ref(),
                other_pose.as_ref(),
                5.0 * (top / 5.0).ceil(),
            );
        });
    }
}

impl Playback {
    /// One runway of the view with its flights, the camera on the last of them; none without a pose to follow.
    fn lane(
        &mut self,
        painter: &egui::Painter,
        rect: Rect,
        flights: &[OnRunway],
        target: f64,
    ) -> Option<scene::Camera> {
        let lead = flights.last()?.pose?;
        let cam = scene::Camera::following(rect, &lead, self.width_m);
        let painter = painter.with_clip_rect(rect);
        painter.rect_filled(rect, 0.0, SKY);
        let flow_t = flights
            .last()
            .and_then(|f| self.flow_behind(&painter, &cam, &f.flight, &lead));
        scene::runway(&painter, &cam, target);
        if let Some(t) = flow_t {
            painter.text(
                rect.left_top() + vec2(8.0, 130.0),
                egui::Align2::LEFT_TOP,
                format!("behind: the flow's speed on the symmetry plane at t = {t:.1} s, 0-40 m/s (viridis)"),
                egui::FontId::proportional(12.0),
                egui::Color32::WHITE,
            );
        }
        for f in flights {
            scene::trail(&painter, &cam, f.flight.trajectory, self.t, f.reference);
            if let Some(h) = f
                .flight
                .objective_m
                .filter(|_| self.t >= target_time(&f.flight))
            {
                scene::height_at_target(&painter, &cam, target, h, egui::Color32::WHITE);
            }
            if let Some(pose) = &f.pose {
                let alpha = if f.ghost { GHOST_ALPHA } else { 1.0 };
                scene::aircraft(&painter, &cam, &f.flight.study.aircraft, pose, alpha);
                if !f.ghost {
                    scene::forces(&painter, &cam, &f.flight.study.aircraft, pose);
                }
            }
        }
        let names: Vec<String> = flights
            .iter()
            .map(|f| match (f.ghost, f.reference) {
                (true, _) => format!("{} (ghost, dashed)", f.flight.name),
                (false, true) => format!("{} (dashed)", f.flight.name),
                (false, false) => f.flight.name.to_string(),
            })
            .collect();
        painter.text(
            rect.right_top() + vec2(-8.0, 8.0),
            egui::Align2::RIGHT_TOP,
            format!("{}  ·  t = {:.2} s", names.join(" / "), self.t),
            egui::FontId::proportional(14.0),
            egui::Color32::WHITE,
        );
        Some(cam)
    }
}

impl Playback {
    /// The flow's speed on the symmetry plane at the playback's time (the last picture sent before it), drawn
    /// to scale around the hub of the aircraft at `pose`, on the flow's 0-40 m/s viridis scale; returns the
    /// picture's time.
    fn flow_behind(
        &mut self,
        painter: &egui::Painter,
        cam: &scene::Camera,
        flight: &Shown,
        pose: &Pose,
    ) -> Option<f64> {
        let (t, planes) = planes_at(flight.flow, self.t)?;
        let plane: &PlaneField = planes.iter().find(|p| p.plane == Plane::Symmetry)?;
        let fresh = !matches!(&self.flow_picture, Some((n, at, _)) if n == flight.name && at == t);
        if fresh {
            let pixels: Vec<egui::Color32> = plane_rgb(plane, &FLOW_SPEED)
                .into_iter()
                .map(|[r, g, b]| egui::Color32::from_rgb(r, g, b))
                .collect();
            let image = egui::ColorImage::new([plane.width, plane.height], pixels);
            let texture =
                painter
                    .ctx()
                    .load_texture("playback flow", image, egui::TextureOptions::LINEAR);
            self.flow_picture = Some((flight.name.to_string(), *t, texture));
        }
        let (_, _, texture) = self.flow_picture.as_ref()?;
        let hub = cam.pos(
            pose.x,
            pose.z + flight.study.aircraft.rotor.spec.hub_height_m,
        );
        let cell = plane.cell_m as f32 * cam.px_per_m;
        let min = hub - vec2(plane.through[0] as f32, plane.through[1] as f32) * cell;
        let rect = Rect::from_min_size(min, vec2(plane.width as f32, plane.height as f32) * cell);
        let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        painter.image(texture.id(), rect, uv, egui::Color32::from_white_alpha(170));
        Some(*t)
    }
}

/// A flight on a runway of the view.
struct OnRunway<'a> {
    flight: Shown<'a>,
    pose: Option<Pose>,
    /// The flight the other is measured against: its path dashed.
    reference: bool,
    /// Drawn translucent over the other's runway.
    ghost: bool,
}

impl<'a> OnRunway<'a> {
    fn new(flight: Shown<'a>, pose: Option<Pose>, reference: bool, ghost: bool) -> OnRunway<'a> {
        OnRunway {
            flight,
            pose,
            reference,
            ghost,
        }
    }
}

/// When a flight reached the target distance (never, for one that did not).
fn target_time(flight: &Shown) -> f64 {
    flight.trajectory.target.map_or(f64::INFINITY, |c| c.t)
}

/// A flight picked from the session's; `optional` adds "none".
fn pick(
    ui: &mut egui::Ui,
    label: &str,
    flights: &[Flight],
    choice: &mut Option<usize>,
    optional: bool,
) {
    let label = ui.label(label);
    let name = |c: &Option<usize>| c.map_or("none", |i| flights[i].name.as_str()).to_string();
    egui::ComboBox::from_id_salt(label.id)
        .selected_text(name(choice))
        .width(170.0)
        .show_ui(ui, |ui| {
            if optional {
                ui.selectable_value(choice, None, "none");
            }
            for (i, f) in flights.iter().enumerate() {
                ui.selectable_value(choice, Some(i), &f.name);
            }
        })
        .response
        .labelled_by(label.id);
}
