//! The Rerun recorder: a sink that logs run events to a Rerun recording — a viewer (one already running, or one
//! spawned from `rerun` on PATH) or an `.rrd` file — with a blueprint sent from Rust so the viewer opens laid out.
//!
//! Timelines: `sim_time` (seconds of flight) for flights, `evaluation` and `iteration` for the optimizer. High-rate
//! data is decimated in flight time (scalars every 0.1 s, poses every 0.5 s, paths and disc fields every 2 s) and
//! the scalars are sent in columns at most four times a second of wall time, so that recording costs a run little
//! whether a flight takes 30 ms (BET) or minutes (flow solver); what is kept between sends is one flight's path,
//! so memory stays bounded.

use super::colormap::{DiscRaster, FLOW_SPEED, FieldScale};
use crate::events::{RunEvent, Sink};
use crate::flow::fields::{Plane, PlaneField};
use crate::model::rotor::{BetRotor, RotorCondition};
use crate::optim::{self, Event};
use crate::sim::Sample;
use crate::study::{Fidelity, Study};
use rerun::blueprint::{
    Blueprint, Horizontal, Spatial2DView, Spatial3DView, Tabs, TextDocumentView, TextLogView,
    TimeSeriesView, Vertical,
};
use rerun::log::ChunkBatcherConfig;
use rerun::{
    Angle, Boxes3D, Color, Image, LineStrips2D, LineStrips3D, Points2D, RecordingStream,
    RecordingStreamBuilder, RotationAxisAngle, Scalars, SeriesLines, TextDocument, TextLog,
    TimeColumn, Transform3D, ViewCoordinates,
};
use std::net::{SocketAddr, TcpStream};
use std::path::PathBuf;
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// An `.rrd` file, for `rerun FILE` later.
    File(PathBuf),
    /// A live viewer: the one listening on Rerun's default port, else one spawned from `rerun` on PATH.
    Viewer,
}

/// Flight-time intervals between logged scalars, aircraft poses, paths (whole, so they grow) and disc fields [s].
const SCALAR_INTERVAL_S: f64 = 0.1;
const POSE_INTERVAL_S: f64 = 1.0;
const PATH_INTERVAL_S: f64 = 2.0;
const FIELD_INTERVAL_S: f64 = 4.0;
/// Wall time between sends of the buffered scalars.
const SEND_INTERVAL: Duration = Duration::from_millis(250);
/// Vertical exaggeration of the 2-D trajectory view (a takeoff is 200 m long and 10 m high).
const HEIGHT_EXAGGERATION: f64 = 5.0;
/// Pixels across a disc-field image.
const FIELD_PIXELS: usize = 64;
/// The disc fields the BET model produces, with their fixed colour ranges.
const DISC_LOADING: FieldScale = FieldScale {
    name: "disc_loading",
    unit: "N/m²",
    range: (0.0, 300.0),
};
const DISC_INFLOW: FieldScale = FieldScale {
    name: "inflow",
    unit: "m/s down",
    range: (-15.0, 15.0),
};
/// Entity root of the velocity-magnitude planes of a flight flown with the flow solver (nothing is logged there
/// by the BET model: it has no flow field).
const FLOW_FIELDS: &str = "fields/flow";

fn plane_name(plane: Plane) -> &'static str {
    match plane {
        Plane::Symmetry => "symmetry_plane",
        Plane::Horizontal => "horizontal_plane",
    }
}

/// The time series of a flight: entity (under its label), value of a sample.
type Series = (&'static str, fn(&Sample) -> f64);
const SERIES: [Series; 8] = [
    ("controls/phi_r_deg", |s| s.controls.phi_r.to_degrees()),
    ("controls/theta0_deg", |s| s.controls.theta0.to_degrees()),
    ("controls/theta_p_deg", |s| s.controls.theta_p.to_degrees()),
    ("rotor/rpm", |s| s.rotor_rpm()),
    ("rotor/thrust_n", |s| s.rotor.thrust),
    ("propeller/thrust_n", |s| s.propeller.thrust),
    ("flight/airspeed_mps", |s| s.airspeed()),
    ("flight/altitude_m", |s| s.height()),
];

/// What is kept of the flight being logged.
struct FlightLog {
    label: String,
    color: Color,
    /// Times and values of the scalars not yet sent.
    times: Vec<f64>,
    values: [Vec<f64>; SERIES.len()],
    path: Vec<[f64; 2]>,
    last_send: Instant,
    next_scalar: f64,
    next_pose: f64,
    next_path: f64,
    next_field: f64,
}

/// The logging side, on its own thread: owns the recording and turns messages into Rerun data.
struct Log {
    rec: RecordingStream,
    rotor: BetRotor,
    hub_height: f64,
    names: Vec<String>,
    flight: Option<FlightLog>,
    /// The disc-field pixel layout, made with the first field.
    raster: Option<DiscRaster>,
    best: f64,
    /// Where the iteration and evaluation timelines of the optimization's stage under way start, and where
    /// they are: a multi-fidelity study's stages follow one another on them.
    stage_start: [i64; 2],
    timeline_end: [i64; 2],
    /// One markdown row per optimizer iteration, for the summary that shows on every timeline.
    summary: Vec<String>,
    /// The first logging error, reported when the recording is closed.
    error: Option<String>,
}

impl Log {
    /// Opens the recording on a destination already checked (a writable file, or a viewer's address).
    fn open(destination: &Destination, study: &Study) -> Result<Log, String> {
        // Batches leave every 8 ms instead of 200 ms, so that encoding and writing overlap the run on the other
        // core instead of piling up for the close.
        let builder = RecordingStreamBuilder::new("gyrolab")
            .batcher_config(ChunkBatcherConfig::LOW_LATENCY)
            .with_blueprint(blueprint());
        let rec = match destination {
            Destination::File(path) => builder
                .save(path)
                .map_err(|e| format!("cannot record to {}: {e}", path.display()))?,
            Destination::Viewer(addr) => builder
                .connect_grpc_opts(format!("rerun+http://{addr}/proxy"))
                .map_err(|e| format!("cannot stream to the Rerun viewer: {e}"))?,
        };
        // Only the run's own timelines: no wall-clock `log_time`, which would also make two recordings differ.
        rec.set_log_time_enabled(false);
        let mut log = Log {
            rec,
            rotor: study.aircraft.rotor.clone(),
            hub_height: study.aircraft.rotor.spec.hub_height_m,
            names: study.parameters.iter().map(|p| p.name.clone()).collect(),
            flight: None,
            raster: None,
            best: f64::NEG_INFINITY,
            stage_start: [0; 2],
            timeline_end: [-1; 2],
            summary: Vec::new(),
            error: None,
        };
        log.log_scene(study);
        log.log_colorbars();
        Ok(log)
    }

    /// Sends what is buffered and closes the recording, waiting at most two seconds for a viewer.
    fn close(mut self) -> Result<(), String> {
        self.flush_series();
        let flushed = self.rec.flush_with_timeout(Duration::from_secs(2));
        match (self.error.take(), flushed) {
            (Some(e), _) => Err(e),
            (None, Err(e)) => Err(format!("the recording did not flush: {e}")),
            (None, Ok(())) => Ok(()),
        }
    }

    fn check(&mut self, result: rerun::RecordingStreamResult<()>) {
        if let Err(e) = result
            && self.error.is_none()
        {
            self.error = Some(e.to_string());
        }
    }

    /// The runway, the target line and the coordinate frame (static).
    fn log_scene(&mut self, study: &Study) {
        let x = study.sim.target_distance_m as f32;
        let w = 10.0f32;
        let runway = [
            [-20.0, -w, 0.0],
            [x + 100.0, -w, 0.0],
            [x + 100.0, w, 0.0],
            [-20.0, w, 0.0],
            [-20.0, -w, 0.0],
        ];
        let results = [
            self.rec.log_static("scene", &ViewCoordinates::FLU()),
            self.rec.log_static(
                "scene/runway",
                &LineStrips3D::new([runway]).with_colors([Color::from_rgb(120, 120, 120)]),
            ),
            self.rec.log_static(
                "scene/target",
                &LineStrips3D::new([[[x, -w, 0.0], [x, w, 0.0], [x, w, 15.0], [x, -w, 15.0]]])
                    .with_colors([Color::from_rgb(220, 60, 60)]),
            ),
            self.rec.log_static(
                "trajectory/target",
                &LineStrips2D::new([[[x, 0.0], [x, -(15.0 * HEIGHT_EXAGGERATION) as f32]]])
                    .with_colors([Color::from_rgb(220, 60, 60)]),
            ),
        ];
        for r in results {
            self.check(r);
        }
    }

    fn flight_started(&mut self, label: &str) {
        self.flush_series();
        // An earlier stage's flights ("optimized_bet") in lighter or other colours than the result's.
        let color = match label {
            "initial" => Color::from_rgb(150, 150, 150),
            "optimized" => Color::from_rgb(220, 60, 60),
            l if l.starts_with("initial") => Color::from_rgb(200, 200, 200),
            l if l.starts_with("optimized") => Color::from_rgb(230, 150, 40),
            _ => Color::from_rgb(40, 120, 220),
        };
        let r = self.rotor.spec.radius_m as f32;
        let circle = |radius: f32, center: [f32; 3], plane_yz: bool| -> Vec<[f32; 3]> {
            (0..=48)
                .map(|k| {
                    let a = k as f32 / 48.0 * std::f32::consts::TAU;
                    let (s, c) = a.sin_cos();
                    if plane_yz {
                        [center[0], center[1] + radius * c, center[2] + radius * s]
                    } else {
                        [center[0] + radius * c, center[1] + radius * s, center[2]]
                    }
                })
                .collect()
        };
        let aircraft = format!("scene/{label}/aircraft");
        let results = [
            self.rec.log_static(
                format!("{aircraft}/body"),
                &Boxes3D::from_centers_and_half_sizes([[0.0, 0.0, 0.9]], [[1.5, 0.45, 0.6]])
                    .with_colors([color]),
            ),
            self.rec.log_static(
                format!("{aircraft}/rotor/disc"),
                &LineStrips3D::new([circle(r, [0.0; 3], false)]).with_colors([color]),
            ),
            self.rec.log_static(
                format!("{aircraft}/propeller"),
                &LineStrips3D::new([circle(0.86, [-1.7, 0.0, 1.1], true)]).with_colors([color]),
            ),
        ];
        for result in results {
            self.check(result);
        }
        for (entity, _) in SERIES {
            let name = format!("{} ({label})", entity.rsplit('/').next().unwrap_or(entity));
            let r = self.rec.log_static(
                format!("{entity}/{label}"),
                &SeriesLines::new().with_names([name]).with_colors([color]),
            );
            self.check(r);
        }
        self.flight = Some(FlightLog {
            label: label.to_string(),
            color,
            times: Vec::new(),
            values: Default::default(),
            path: Vec::new(),
            last_send: Instant::now(),
            next_scalar: 0.0,
            next_pose: 0.0,
            next_path: 0.0,
            next_field: 0.0,
        });
    }

    fn sample(&mut self, s: &Sample) {
        let Some(f) = self.flight.as_mut() else {
            return;
        };
        let t = s.t;
        if t >= f.next_scalar {
            f.next_scalar = t + SCALAR_INTERVAL_S - 1e-9;
            f.times.push(t);
            for (values, (_, value)) in f.values.iter_mut().zip(SERIES) {
                values.push(value(s));
            }
            f.path.push([s.state[0], s.height()]);
        }
        let due = |next: &mut f64, interval: f64| {
            let now = t >= *next;
            if now {
                *next = t + interval - 1e-9;
            }
            now
        };
        let pose = due(&mut f.next_pose, POSE_INTERVAL_S);
        let path = due(&mut f.next_path, PATH_INTERVAL_S);
        let field = due(&mut f.next_field, FIELD_INTERVAL_S);
        // The disc fields show the flight of interest: a simulation's, or the result's optimum.
        let field = field && matches!(f.label.as_str(), "simulation" | "optimized");
        if f.last_send.elapsed() >= SEND_INTERVAL {
            self.flush_series();
        }
        if path {
            self.log_path(s.t);
        }
        if pose {
            self.log_pose(s);
        }
        if field {
            self.log_disc_fields(s);
        }
    }

    fn flight_finished(&mut self, last: Option<&Sample>) {
        self.flush_series();
        if let Some(s) = last {
            self.log_path(s.t);
            self.log_pose(s);
        }
        self.flight = None;
    }

    /// Sends the buffered scalars of the current flight as columns on `sim_time`.
    fn flush_series(&mut self) {
        let Some(f) = self.flight.as_mut() else {
            return;
        };
        if f.times.is_empty() {
            return;
        }
        f.last_send = Instant::now();
        let times = std::mem::take(&mut f.times);
        let label = f.label.clone();
        let columns: Vec<Vec<f64>> = f.values.iter_mut().map(std::mem::take).collect();
        for ((entity, _), values) in SERIES.iter().zip(columns) {
            let result = Scalars::new(values)
                .columns_of_unit_batches()
                .map_err(Into::into)
                .and_then(|cols| {
                    self.rec.send_columns(
                        format!("{entity}/{label}"),
                        [TimeColumn::new_duration_secs(
                            "sim_time",
                            times.iter().copied(),
                        )],
                        cols,
                    )
                });
            self.check(result);
        }
    }

    /// The path so far, in 2-D and 3-D.
    fn log_path(&mut self, t: f64) {
        let Some(f) = self.flight.as_ref() else {
            return;
        };
        let flat: Vec<[f32; 2]> = f
            .path
            .iter()
            .map(|&[x, z]| [x as f32, -(z * HEIGHT_EXAGGERATION) as f32])
            .collect();
        let spatial: Vec<[f32; 3]> = f
            .path
            .iter()
            .map(|&[x, z]| [x as f32, 0.0, z as f32])
            .collect();
        let (label, color) = (f.label.clone(), f.color);
        self.rec.reset_time();
        self.rec.set_duration_secs("sim_time", t);
        let results = [
            self.rec.log(
                format!("trajectory/{label}"),
                &LineStrips2D::new([flat]).with_colors([color]),
            ),
            self.rec.log(
                format!("scene/{label}/path"),
                &LineStrips3D::new([spatial]).with_colors([color]),
            ),
        ];
        for r in results {
            self.check(r);
        }
    }

    /// The aircraft's pose, its rotor tilted back by φ_R.
    fn log_pose(&mut self, s: &Sample) {
        let Some(f) = self.flight.as_ref() else {
            return;
        };
        let aircraft = format!("scene/{}/aircraft", f.label);
        let tilt = RotationAxisAngle::new(
            [0.0, 1.0, 0.0],
            Angle::from_radians(-s.controls.phi_r as f32),
        );
        self.rec.reset_time();
        self.rec.set_duration_secs("sim_time", s.t);
        let results = [
            self.rec.log(
                aircraft.clone(),
                &Transform3D::from_translation([s.state[0] as f32, 0.0, s.height() as f32]),
            ),
            self.rec.log(
                format!("{aircraft}/rotor"),
                &Transform3D::from_translation_rotation([0.0, 0.0, self.hub_height as f32], tilt),
            ),
        ];
        for r in results {
            self.check(r);
        }
    }

    /// The rotor's blade-element loading and inflow over the disc, as colormapped images with their colour bars.
    fn log_disc_fields(&mut self, s: &Sample) {
        let cond = RotorCondition {
            omega: s.state[4],
            collective: s.controls.theta0,
            shaft_tilt: s.controls.phi_r,
            velocity: [s.state[2], s.state[3]],
            height: s.height().max(0.0) + self.hub_height,
        };
        let map = self.rotor.disc_map(&cond, &s.rotor, 36, 20);
        let raster = self
            .raster
            .take()
            .unwrap_or_else(|| DiscRaster::new(&map, FIELD_PIXELS));
        self.rec.reset_time();
        self.rec.set_duration_secs("sim_time", s.t);
        for (scale, field) in [(DISC_LOADING, &map.loading), (DISC_INFLOW, &map.inflow)] {
            let path = format!("fields/rotor/{}", scale.name);
            let image = raster.image(field, &scale);
            let r = self
                .rec
                .log(path, &Image::from_rgba32(image, [FIELD_PIXELS as u32; 2]));
            self.check(r);
        }
        self.raster = Some(raster);
    }

    /// The speed on the planes through the hub, one image each, the horizontal plane below the symmetry plane.
    fn flow_planes(&mut self, t: f64, planes: &[PlaneField]) {
        self.rec.reset_time();
        self.rec.set_duration_secs("sim_time", t);
        let mut top = 0.0;
        for p in planes {
            let path = format!("{FLOW_FIELDS}/{}", plane_name(p.plane));
            let rgba: Vec<u8> = p
                .speeds
                .iter()
                .flat_map(|&v| {
                    let [r, g, b] = FLOW_SPEED.color(v);
                    [r, g, b, 255]
                })
                .collect();
            let results = [
                self.rec.log(
                    path.clone(),
                    &Transform3D::from_translation([0.0, top, 0.0]),
                ),
                self.rec.log(
                    format!("{path}/speed"),
                    &Image::from_rgba32(rgba, [p.width as u32, p.height as u32]),
                ),
            ];
            for r in results {
                self.check(r);
            }
            top += p.height as f32 + 2.0;
        }
    }

    /// Colour bars with their labelled ends, under each disc-field image (static).
    fn log_colorbars(&mut self) {
        let n = FIELD_PIXELS as f32;
        for scale in [DISC_LOADING, DISC_INFLOW] {
            let path = format!("fields/rotor/{}", scale.name);
            let (lo, hi) = scale.range;
            let results = [
                self.rec.log_static(
                    format!("{path}/colorbar"),
                    &Transform3D::from_translation([0.0, n + 6.0, 0.0]),
                ),
                self.rec.log_static(
                    format!("{path}/colorbar/bar"),
                    &Image::from_rgba32(scale.colorbar(FIELD_PIXELS, 6), [FIELD_PIXELS as u32, 6]),
                ),
                self.rec.log_static(
                    format!("{path}/colorbar/labels"),
                    &Points2D::new([[0.0, 10.0], [n, 10.0]])
                        .with_labels([format!("{lo}"), format!("{hi} {}", scale.unit)])
                        .with_radii([0.5]),
                ),
            ];
            for r in results {
                self.check(r);
            }
        }
    }

    /// A stage of the optimization begins: its timelines go on from the last stage's, its best starts afresh
    /// (the objective is another model's).
    fn stage(&mut self, fidelity: Fidelity, index: usize, count: usize) {
        if count < 2 {
            return;
        }
        self.stage_start = self.timeline_end.map(|end| end + 1);
        self.best = f64::NEG_INFINITY;
        let from = if index == 0 {
            "from the start procedure".to_string()
        } else {
            "from the optimum of the stage before".to_string()
        };
        let line = format!("stage {} of {count}: {} {from}", index + 1, fidelity.name());
        self.rec.reset_time();
        self.rec.set_time_sequence("iteration", self.stage_start[0]);
        let r = self.rec.log("optimizer/log", &TextLog::new(line.clone()));
        self.check(r);
        self.summary.push(format!("| **{line}** | | | |"));
    }

    fn evaluation(&mut self, r: &optim::EvaluationRecord) {
        let at = self.stage_start[1] + r.index as i64;
        self.timeline_end[1] = at;
        self.rec.reset_time();
        self.rec.set_time_sequence("evaluation", at);
        if let Ok(v) = r.value {
            self.best = self.best.max(v);
            let results = [
                self.rec
                    .log("optimizer/evaluation/objective_m", &Scalars::single(v)),
                self.rec
                    .log("optimizer/best_m", &Scalars::single(self.best)),
            ];
            for result in results {
                self.check(result);
            }
        }
        for (name, x) in self.names.clone().iter().zip(&r.x) {
            let result = self.rec.log(
                format!("optimizer/evaluation/params/{name}"),
                &Scalars::single(*x),
            );
            self.check(result);
        }
    }

    fn iteration(&mut self, it: &optim::IterationRecord) {
        let at = self.stage_start[0] + it.iteration as i64;
        self.timeline_end[0] = at;
        self.rec.reset_time();
        self.rec.set_time_sequence("iteration", at);
        let params = self.describe(&it.x);
        let results = [
            self.rec
                .log("optimizer/objective_m", &Scalars::single(it.value)),
            self.rec.log(
                "optimizer/log",
                &TextLog::new(format!(
                    "iteration {}: H(X) = {:.4} m after {} simulations; {params}",
                    it.iteration, it.value, it.evaluations
                )),
            ),
        ];
        for r in results {
            self.check(r);
        }
        self.summary.push(format!(
            "| {} | {:.4} | {} | {params} |",
            it.iteration, it.value, it.evaluations
        ));
        self.log_summary(None);
    }

    /// The iterations as a markdown table, static so that it shows whichever timeline the viewer is on, with the
    /// stop line once there is one.
    fn log_summary(&mut self, stop: Option<&str>) {
        let mut text = String::from(
            "| iteration | H(X) [m] | simulations | parameters |\n|---|---|---|---|\n",
        );
        text.push_str(&self.summary.join("\n"));
        if let Some(stop) = stop {
            text.push_str(&format!("\n\n**{stop}**"));
        }
        let r = self
            .rec
            .log_static("optimizer/summary", &TextDocument::from_markdown(text));
        self.check(r);
    }

    fn optimization_finished(&mut self, o: &optim::Outcome) {
        let active: Vec<String> = o
            .active
            .iter()
            .map(|a| format!("{} ({:.4})", a.name, a.multiplier))
            .collect();
        self.rec.reset_time();
        self.rec
            .set_time_sequence("iteration", self.timeline_end[0]);
        let text = format!(
            "stopped: {} after {} simulations; optimum {}; active constraints: {}",
            o.stop.describe(),
            o.evaluations,
            self.describe(&o.x),
            if active.is_empty() {
                "none".into()
            } else {
                active.join(", ")
            }
        );
        let r = self.rec.log("optimizer/log", &TextLog::new(text.clone()));
        self.check(r);
        self.log_summary(Some(&text));
    }

    fn describe(&self, x: &[f64]) -> String {
        self.names
            .iter()
            .zip(x)
            .map(|(n, v)| format!("{n} {v:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn apply(&mut self, message: Message) {
        match message {
            Message::FlightStarted(label) => self.flight_started(&label),
            Message::Sample(sample) => self.sample(&sample),
            Message::FlightFinished(last) => self.flight_finished(last.as_ref()),
            Message::Evaluation(r) => self.evaluation(&r),
            Message::Iteration(it) => self.iteration(&it),
            Message::Stage(fidelity, index, count) => self.stage(fidelity, index, count),
            Message::OptimizationFinished(outcome) => self.optimization_finished(&outcome),
            Message::FlowPlanes(t, planes) => self.flow_planes(t, &planes),
        }
    }
}

/// A run event as the logging thread receives it (owned: the events borrow from the run).
enum Message {
    FlightStarted(String),
    Sample(Sample),
    FlightFinished(Option<Sample>),
    Evaluation(optim::EvaluationRecord),
    Iteration(optim::IterationRecord),
    Stage(Fidelity, usize, usize),
    OptimizationFinished(Box<optim::Outcome>),
    FlowPlanes(f64, Vec<PlaneField>),
}

/// A target once checked.
enum Destination {
    File(PathBuf),
    Viewer(SocketAddr),
}

/// Events the logging thread may fall behind by: the bound on the recorder's memory.
const QUEUE: usize = 4096;

/// The Rerun sink. Events are copied to a logging thread (the other core during a flight), so that recording
/// costs the run little more than the copies. If the thread falls behind by `QUEUE` events, a file recording
/// makes the run wait, while a live viewer's stream drops events (counted), so that a slow viewer never stalls a
/// run.
pub struct Recorder {
    messages: mpsc::SyncSender<Message>,
    worker: thread::JoinHandle<Result<(), String>>,
    live: bool,
    dropped: usize,
}

impl Recorder {
    /// Opens a recording of runs of `study`. A viewer that cannot be reached is an error the caller reports
    /// (the run then goes on without one).
    pub fn open(target: &Target, study: &Study) -> Result<Recorder, String> {
        // Whether the destination works is found out here, before the run; setting the recording up (blueprint,
        // static scene) is left to the thread, off the run's path.
        let destination = match target {
            Target::File(path) => {
                std::fs::File::create(path)
                    .map_err(|e| format!("cannot record to {}: {e}", path.display()))?;
                Destination::File(path.clone())
            }
            Target::Viewer => Destination::Viewer(reachable_viewer()?),
        };
        let study = study.clone();
        let (messages, inbox) = mpsc::sync_channel(QUEUE);
        let worker = thread::Builder::new()
            .name("rerun-recorder".into())
            .spawn(move || {
                let mut log = Log::open(&destination, &study)?;
                for message in inbox {
                    log.apply(message);
                }
                log.close()
            })
            .map_err(|e| format!("cannot start the recording thread: {e}"))?;
        Ok(Recorder {
            messages,
            worker,
            live: *target == Target::Viewer,
            dropped: 0,
        })
    }

    /// Logs what is queued, sends it and closes the recording, waiting at most two seconds for a viewer.
    /// Returns the first logging error, if there was one.
    pub fn close(self) -> Result<(), String> {
        drop(self.messages);
        let logged = self
            .worker
            .join()
            .unwrap_or_else(|_| Err("the recording thread panicked".into()));
        match (logged, self.dropped) {
            (Err(e), _) => Err(e),
            (Ok(()), 0) => Ok(()),
            (Ok(()), n) => Err(format!(
                "{n} events were dropped: the viewer did not keep up"
            )),
        }
    }
}

impl Sink for Recorder {
    fn event(&mut self, event: &RunEvent) {
        let message = match *event {
            RunEvent::FlightStarted { label } => Message::FlightStarted(label.to_string()),
            RunEvent::Sample { sample, .. } => Message::Sample(*sample),
            RunEvent::FlightFinished { evaluation, .. } => {
                Message::FlightFinished(evaluation.trajectory.samples.last().copied())
            }
            RunEvent::StageStarted {
                fidelity,
                index,
                count,
            } => Message::Stage(fidelity, index, count),
            RunEvent::Optimizer(Event::Evaluation(r)) => Message::Evaluation(r.clone()),
            RunEvent::Optimizer(Event::Iteration(it)) => Message::Iteration(it.clone()),
            RunEvent::OptimizationFinished { optimization } => {
                Message::OptimizationFinished(Box::new(optimization.outcome.clone()))
            }
            RunEvent::FlowPlanes { t, planes, .. } => Message::FlowPlanes(t, planes.to_vec()),
            // The planes of the flow are recorded; its whole field is for files (`--fields`).
            RunEvent::FlowSnapshot { .. } => return,
        };
        // The thread only stops when the recorder is closed; a disconnected queue means it panicked, which close
        // reports.
        if self.live {
            if let Err(mpsc::TrySendError::Full(_)) = self.messages.try_send(message) {
                self.dropped += 1;
            }
        } else {
            let _ = self.messages.send(message);
        }
    }
}

/// The address of a viewer that accepts connections: the one on Rerun's default port, else one spawned from
/// `rerun` on PATH. Checked before any data is sent, because the SDK's client would wait for ever on a viewer
/// that never comes up (one spawned without a display, say). A viewer that goes away later only ends the
/// stream.
fn reachable_viewer() -> Result<SocketAddr, String> {
    let opts = rerun::SpawnOptions {
        wait_for_bind: true,
        ..Default::default()
    };
    let first_line = |e: &dyn std::fmt::Display| {
        e.to_string()
            .lines()
            .next()
            .unwrap_or("")
            .trim_end_matches('.')
            .to_string()
    };
    let info = rerun::spawn(&opts).map_err(|e| {
        format!(
            "no Rerun viewer ({}); install the matching one with `pip install rerun-sdk==0.36.3`, or record with \
             --rrd FILE",
            first_line(&e)
        )
    })?;
    let addr = SocketAddr::from(([127, 0, 0, 1], info.port));
    TcpStream::connect_timeout(&addr, Duration::from_secs(1))
        .map(|_| addr)
        .map_err(|e| {
            format!(
                "the Rerun viewer did not start listening on {addr} ({}; is there a display?)",
                first_line(&e)
            )
        })
}

/// The viewer's layout: the 3-D scene and the trajectory; the controls, the rotor and forces, the objective; the
/// rotor-disc fields, the flow fields (for the flow solver) and the optimizer's log.
fn blueprint() -> Blueprint {
    Blueprint::new(Vertical::new([
        Horizontal::new([
            Spatial3DView::new("scene").with_origin("scene").into(),
            Spatial2DView::new(format!("trajectory z(x), height ×{HEIGHT_EXAGGERATION}"))
                .with_origin("trajectory")
                .into(),
        ])
        .into(),
        Horizontal::new([
            TimeSeriesView::new("controls [deg]")
                .with_origin("controls")
                .into(),
            TimeSeriesView::new("rotor, propeller, flight")
                .with_contents(["rotor/**", "propeller/**", "flight/**"])
                .into(),
            TimeSeriesView::new("objective H(X) [m] (iteration, evaluation timelines)")
                .with_contents([
                    "optimizer/objective_m",
                    "optimizer/best_m",
                    "optimizer/evaluation/objective_m",
                ])
                .into(),
        ])
        .into(),
        Horizontal::new([
            Spatial2DView::new("disc loading [N/m²]")
                .with_origin(format!("fields/rotor/{}", DISC_LOADING.name))
                .into(),
            Spatial2DView::new("inflow through the disc [m/s, down]")
                .with_origin(format!("fields/rotor/{}", DISC_INFLOW.name))
                .into(),
            Spatial2DView::new("velocity magnitude (flow solver; empty with BET)")
                .with_origin(FLOW_FIELDS)
                .into(),
            Tabs::new([
                TextDocumentView::new("optimizer summary")
                    .with_origin("optimizer/summary")
                    .into(),
                TextLogView::new("optimizer log (iteration timeline)")
                    .with_origin("optimizer/log")
                    .into(),
            ])
            .into(),
        ])
        .into(),
    ]))
}
