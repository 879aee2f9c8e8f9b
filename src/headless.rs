//! The headless commands of the command-line contract (DESIGN.md): simulate, optimize, sweep, rotor, trim.

use crate::error::{Error, Result};
use crate::events::{RunEvent, Sink};
use crate::flow::fields::{Plane, speed_planes};
use crate::flow::rotor_flow::{FlowSettings, RotorFlow};
use crate::model::Aircraft;
use crate::model::rotor::RotorCondition;
use crate::optim::Event;
use crate::output::{self, prepare_dir, write_atomic, write_json};
use crate::study::optimize::{Axis, FidelityPlan, Optimization, stage_flight_name};
use crate::study::{self, Evaluation, Fidelity, Study, trim};
use crate::viz::colormap::{FLOW_SPEED, FieldScale, field_png};
use crate::viz::recorder::{Recorder, Target};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{Map, Value, json};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// Parses `NAME=VALUE` (the `--set` option).
pub fn parse_assignment(s: &str) -> std::result::Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, got `{s}`"))?;
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{value}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{value}` is not a finite number"));
    }
    Ok((name.trim().to_string(), v))
}

/// Parses `NAME=LO:HI:N` (the `--param` option of `sweep`): N evenly spaced values from LO to HI.
pub fn parse_axis(s: &str) -> std::result::Result<Axis, String> {
    let (name, range) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=LO:HI:N, got `{s}`"))?;
    let parts: Vec<&str> = range.split(':').map(str::trim).collect();
    let bad = || format!("`{s}`: expected NAME=LO:HI:N with numbers LO <= HI and a count N >= 1");
    let [lo, hi, n] = parts[..] else {
        return Err(bad());
    };
    let (lo, hi, n): (f64, f64, usize) = match (lo.parse(), hi.parse(), n.parse()) {
        (Ok(lo), Ok(hi), Ok(n)) => (lo, hi, n),
        _ => return Err(bad()),
    };
    if !(lo.is_finite() && hi.is_finite() && lo <= hi && n >= 1) || (n == 1 && lo != hi) {
        return Err(bad());
    }
    let values = (0..n)
        .map(|i| {
            if n == 1 {
                lo
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect();
    Ok(Axis {
        name: name.trim().to_string(),
        values,
    })
}

/// Parses `LO:HI:STEP` (the `--speeds` option).
pub fn parse_range(s: &str) -> std::result::Result<(f64, f64, f64), String> {
    let parts: Vec<&str> = s.split(':').collect();
    let nums: Vec<f64> = parts.iter().filter_map(|p| p.trim().parse().ok()).collect();
    if parts.len() != 3 || nums.len() != 3 || nums.iter().any(|v| !v.is_finite()) {
        return Err(format!("expected LO:HI:STEP with three numbers, got `{s}`"));
    }
    let (lo, hi, step) = (nums[0], nums[1], nums[2]);
    if !(step > 0.0 && hi >= lo && lo > 0.0) {
        return Err(format!("`{s}`: needs 0 < LO <= HI and STEP > 0"));
    }
    Ok((lo, hi, step))
}

/// The summary.json object of a simulated procedure.
pub fn summary_json(study: &Study, eval: &Evaluation, fidelity: Fidelity) -> Value {
    let traj = &eval.trajectory;
    let constraints: Vec<Value> = eval
        .constraint_slack
        .iter()
        .map(|(name, slack)| json!({"constraint": name, "slack": slack, "holds": *slack <= 1e-12}))
        .collect();
    json!({
        "study": study.name,
        "scenario": study.scenario,
        "aircraft": study.aircraft.name,
        "objective_m": eval.objective_m,
        "target_distance_m": study.sim.target_distance_m,
        "target_time_s": traj.target.map(|c| c.t),
        "liftoff_time_s": traj.liftoff.map(|c| c.t),
        "liftoff_distance_m": traj.liftoff.map(|c| c.x),
        "max_rotor_rpm": traj.max_rotor_rpm(),
        "min_rotor_rpm": traj.min_rotor_rpm(),
        "touchdown_time_s": traj.touchdown_time(),
        "final_time_s": traj.final_time(),
        "fidelity": fidelity.key(),
        "params": params_json(study, &eval.params),
        "feasible": eval.feasible,
        "constraints": constraints,
    })
}

/// A Rerun recording of one headless run (`--rrd FILE` or `--viewer`). A file is written under a temporary name
/// and renamed when the run succeeds, so a failed run leaves no half recording; a viewer that cannot be reached
/// is said in one line and the run goes on without it.
pub struct Recording {
    recorder: Recorder,
    /// (temporary, final) names of the file.
    file: Option<(PathBuf, PathBuf)>,
}

impl Recording {
    /// `warn` hears why a viewer could not be reached (the run then goes on without it).
    pub fn open(
        target: Option<&Target>,
        study: &Study,
        warn: &dyn Fn(String),
    ) -> Result<Option<Recording>> {
        match target {
            None => Ok(None),
            Some(Target::File(path)) => {
                let tmp = output::temp_path(path);
                let recorder = Recorder::open(&Target::File(tmp.clone()), study)
                    .map_err(|e| Error::in_file(path, None, format!("--rrd: {e}")))?;
                Ok(Some(Recording {
                    recorder,
                    file: Some((tmp, path.clone())),
                }))
            }
            Some(Target::Viewer) => match Recorder::open(&Target::Viewer, study) {
                Ok(recorder) => Ok(Some(Recording {
                    recorder,
                    file: None,
                })),
                Err(e) => {
                    warn(format!("{e}; the run goes on without it"));
                    Ok(None)
                }
            },
        }
    }

    /// Closes the recording after `run`: renames the file into place if the run succeeded, removes it if not.
    pub fn close<T>(
        recording: Option<Recording>,
        run: Result<T>,
        warn: &dyn Fn(String),
    ) -> Result<T> {
        let Some(r) = recording else {
            return run;
        };
        let closed = r.recorder.close();
        match (&r.file, run) {
            (Some((tmp, _)), Err(e)) => {
                let _ = std::fs::remove_file(tmp);
                Err(e)
            }
            (_, Err(e)) => Err(e),
            (None, Ok(value)) => {
                // A viewer that went away mid-run costs the run nothing but the rest of the stream.
                if let Err(e) = closed {
                    warn(format!(
                        "the Rerun viewer stopped receiving ({e}); the results are complete"
                    ));
                }
                Ok(value)
            }
            (Some((tmp, path)), Ok(value)) => {
                closed.map_err(|e| Error::run(format!("the Rerun recording failed: {e}")))?;
                std::fs::rename(tmp, path)
                    .map_err(|e| Error::in_file(path, None, format!("cannot write: {e}")))?;
                Ok(value)
            }
        }
    }

    pub fn sink(recording: &mut Option<Recording>) -> impl FnMut(&RunEvent) + '_ {
        move |e| {
            if let Some(r) = recording.as_mut() {
                r.recorder.event(e)
            }
        }
    }
}

/// The study of a preset with the `--set` overrides applied to its start values.
fn load_study(preset: &Path, overrides: &[(String, f64)]) -> Result<Study> {
    let mut study = Study::load(preset)?;
    study.set_parameters(overrides)?;
    Ok(study)
}

/// `simulate`: one flight of the preset's procedure; writes summary.json and trajectory.csv (and the recording,
/// and with `fields` the flow at the field times).
pub fn simulate(
    preset: &Path,
    out: &Path,
    overrides: &[(String, f64)],
    fidelity: Fidelity,
    record: Option<&Target>,
    fields: Option<&FieldsOut>,
) -> Result<Evaluation> {
    let mut study = load_study(preset, overrides)?;
    let mut writer = FieldWriter::prepare(fields, &mut study, fidelity)?;
    prepare_dir(out)?;
    let mut recording = Recording::open(record, &study, &warn)?;
    let (params, go) = (study.parameter_values(), AtomicBool::new(false));
    let run = {
        let mut record_event = Recording::sink(&mut recording);
        let mut sink = |e: &RunEvent| {
            writer.event(e);
            record_event(e);
        };
        study.fly("simulation", &params, fidelity, &mut sink, &go)
    };
    let eval = Recording::close(recording, run, &warn)?;
    writer.finish()?;
    write_simulation(out, &study, &eval, fidelity)?;
    Ok(eval)
}

/// Where and when `--fields` writes the flow around the flights: `dir`, at `times_s` (else the preset's
/// `[fields]` times).
#[derive(Debug, Clone)]
pub struct FieldsOut {
    pub dir: PathBuf,
    pub times_s: Option<Vec<f64>>,
}

/// Writes each flow snapshot of a run into DIR/FLIGHT: flow_tT.vti and the speed on the two planes through the
/// hub (on the fixed 0-40 m/s scale, so that flights and times compare). The first failure is kept and the
/// later snapshots skipped.
struct FieldWriter {
    dir: Option<PathBuf>,
    failed: Option<Error>,
}

impl FieldWriter {
    /// Sets the study's field times from `fields`; asking for fields of flights without a flow, or at no
    /// times, is an input error.
    fn prepare(
        fields: Option<&FieldsOut>,
        study: &mut Study,
        last: Fidelity,
    ) -> Result<FieldWriter> {
        let Some(fields) = fields else {
            return Ok(FieldWriter {
                dir: None,
                failed: None,
            });
        };
        if last != Fidelity::Cfd {
            return Err(Error::input(
                "--fields needs --fidelity cfd (or multi): the BET model has no flow field",
            ));
        }
        if let Some(times) = &fields.times_s {
            study.field_times_s = study::check_times(times, study.sim.max_time_s)
                .map_err(|e| Error::input(format!("--field-times: {e}")))?;
        }
        if study.field_times_s.is_empty() {
            return Err(Error::in_file(
                &study.path,
                None,
                "--fields needs flight times: --field-times, or times_s in the preset's [fields] table",
            ));
        }
        prepare_dir(&fields.dir)?;
        Ok(FieldWriter {
            dir: Some(fields.dir.clone()),
            failed: None,
        })
    }

    fn event(&mut self, e: &RunEvent) {
        if let (
            Some(dir),
            None,
            RunEvent::FlowSnapshot {
                label,
                t,
                flow,
                hub,
            },
        ) = (&self.dir, &self.failed, e)
        {
            let stem = format!("_t{t:06.2}");
            if let Err(e) = write_flow_files(&dir.join(label), &stem, flow, *hub, &FLOW_SPEED) {
                self.failed = Some(e);
            }
        }
    }

    fn finish(self) -> Result<()> {
        self.failed.map_or(Ok(()), Err)
    }
}

/// A warning on the terminal.
fn warn(message: String) {
    eprintln!("gyrolab: {message}");
}

/// The files of a simulation: trajectory.csv, then summary.json.
pub fn write_simulation(
    out: &Path,
    study: &Study,
    eval: &Evaluation,
    fidelity: Fidelity,
) -> Result<()> {
    write_atomic(
        &out.join("trajectory.csv"),
        output::trajectory_csv(&eval.trajectory).as_bytes(),
    )?;
    write_json(
        &out.join("summary.json"),
        &summary_json(study, eval, fidelity),
    )
}

/// The files of an optimization: the two trajectories of its result, those of the stages before it (a
/// multi-fidelity study's BET stage: `trajectory_initial_bet.csv`, ...), then result.json.
pub fn write_optimization(out: &Path, study: &Study, result: &Optimization) -> Result<()> {
    let stages = result.stages();
    for (k, stage) in stages.iter().enumerate() {
        for (name, eval) in [("initial", &stage.initial), ("optimized", &stage.optimized)] {
            let name = stage_flight_name(name, stage.fidelity, k + 1 < stages.len());
            write_atomic(
                &out.join(format!("trajectory_{name}.csv")),
                output::trajectory_csv(&eval.trajectory).as_bytes(),
            )?;
        }
    }
    write_json(&out.join("result.json"), &result_json(study, result))
}

/// A parameter vector as a JSON object name → value.
fn params_json(study: &Study, values: &[f64]) -> Value {
    study
        .parameters
        .iter()
        .zip(values)
        .map(|(p, v)| (p.name.clone(), json!(v)))
        .collect::<Map<String, Value>>()
        .into()
}

/// The result.json object of an optimization (DESIGN.md contract, plus the gradient, the active constraints and
/// the finite-difference settings that a user needs to judge the optimum): its last stage's result, with every
/// stage's in `stages` and the totals over them.
pub fn result_json(study: &Study, r: &Optimization) -> Value {
    let stages: Vec<&Optimization> = r.stages();
    let mut json = stage_json(study, r);
    let fields = json.as_object_mut().expect("stage_json is an object");
    let plan = if stages.len() > 1 {
        FidelityPlan::Multi.key()
    } else {
        r.fidelity.key()
    };
    fields.insert("plan".into(), json!(plan));
    fields.insert("evaluations_total".into(), json!(r.evaluations_total()));
    fields.insert(
        "wall_time_s".into(),
        json!(stages.iter().map(|s| s.wall_time_s).sum::<f64>()),
    );
    fields.insert("threads".into(), json!(rayon::current_num_threads()));
    fields.insert(
        "stages".into(),
        stages.iter().map(|s| stage_json(study, s)).collect(),
    );
    json
}

/// One stage of an optimization: its fidelity, the study's start and its optimum flown at that fidelity, and
/// its iterations from the point it started at.
fn stage_json(study: &Study, r: &Optimization) -> Value {
    let o = &r.outcome;
    let end = |e: &Evaluation| {
        json!({
            "params": params_json(study, &e.params),
            "objective_m": e.objective_m,
            "feasible": e.feasible,
            "liftoff_time_s": e.trajectory.liftoff.map(|c| c.t),
            "liftoff_distance_m": e.trajectory.liftoff.map(|c| c.x),
            "max_rotor_rpm": e.trajectory.max_rotor_rpm(),
            "min_rotor_rpm": e.trajectory.min_rotor_rpm(),
            "touchdown_time_s": e.trajectory.touchdown_time(),
        })
    };
    let iterations: Vec<Value> = o
        .iterations
        .iter()
        .map(|it| {
            json!({
                "iteration": it.iteration,
                "objective_m": it.value,
                "params": params_json(study, &it.x),
                "evaluations": it.evaluations,
                "projected_gradient": it.projected_gradient,
            })
        })
        .collect();
    json!({
        "study": study.name,
        "scenario": study.scenario,
        "target_distance_m": study.sim.target_distance_m,
        "fidelity": r.fidelity.key(),
        "initial": end(&r.initial),
        "optimized": end(&r.optimized),
        "improvement_m": r.optimized.objective_m - r.initial.objective_m,
        "iterations": iterations,
        "evaluations_total": o.evaluations,
        "stop_reason": o.stop,
        "stop_description": o.stop.describe(),
        "wall_time_s": r.wall_time_s,
        "gradient_m_per_unit": o.gradient.as_ref().map(|g| params_json(study, g)),
        "active_constraints": o.active,
        "noise_m": o.noise,
        "fd_steps": params_json(study, &o.fd_steps),
    })
}

/// A progress bar on stderr (drawn only on a terminal).
fn progress_bar(len: u64, template: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template(template)
            .expect("the progress templates are valid")
            .progress_chars("=> "),
    );
    bar
}

/// `optimize`: maximizes H(X) from the preset's start procedure; writes the two trajectories, then result.json
/// (and the recording).
pub fn optimize(
    preset: &Path,
    out: &Path,
    overrides: &[(String, f64)],
    plan: FidelityPlan,
    record: Option<&Target>,
    fields: Option<&FieldsOut>,
) -> Result<Optimization> {
    let mut study = load_study(preset, overrides)?;
    let mut writer = FieldWriter::prepare(fields, &mut study, plan.last())?;
    study.check_start()?;
    prepare_dir(out)?;
    let mut recording = Recording::open(record, &study, &warn)?;
    let bar = progress_bar(
        0,
        "{spinner} {prefix}iteration {pos}/{len} [{bar:20}] {msg} ({elapsed})",
    );
    let run = {
        let (mut best, mut evaluations) = (f64::NAN, 0);
        let mut record_event = Recording::sink(&mut recording);
        let mut sink = |e: &RunEvent| {
            match e {
                RunEvent::StageStarted {
                    fidelity,
                    index,
                    count,
                } => {
                    bar.set_length(study.optimizer_settings(*fidelity).max_iterations as u64);
                    bar.set_position(0);
                    if *count > 1 {
                        bar.set_prefix(format!(
                            "{} stage {}/{count}: ",
                            fidelity.name(),
                            index + 1
                        ));
                    }
                }
                RunEvent::Optimizer(Event::Evaluation(_)) => evaluations += 1,
                RunEvent::Optimizer(Event::Iteration(it)) => {
                    best = it.value;
                    bar.set_position(it.iteration as u64);
                }
                _ => {}
            }
            bar.set_message(format!("H(X) {best:.3} m, {evaluations} simulations"));
            writer.event(e);
            record_event(e);
        };
        study.optimize(plan, &mut sink, &AtomicBool::new(false))
    };
    bar.finish_and_clear();
    let result = Recording::close(recording, run, &warn)?;
    writer.finish()?;
    write_optimization(out, &study, &result)?;
    Ok(result)
}

/// `sweep`: H(X) over a grid of one or two parameters; writes sweep.csv.
pub fn sweep(
    preset: &Path,
    out: &Path,
    axes: &[Axis],
    overrides: &[(String, f64)],
) -> Result<Vec<study::optimize::SweepPoint>> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(Error::input("sweep takes one or two --param NAME=LO:HI:N"));
    }
    if axes.len() == 2 && axes[0].name == axes[1].name {
        return Err(Error::input(format!(
            "--param {} is given twice",
            axes[0].name
        )));
    }
    let total: usize = axes.iter().map(|a| a.values.len()).product();
    if total > 100_000 {
        return Err(Error::input(format!(
            "the sweep has {total} points: at most 100000"
        )));
    }
    let study = load_study(preset, overrides)?;
    prepare_dir(out)?;
    let bar = progress_bar(
        total as u64,
        "{spinner} [{bar:30}] {pos}/{len} flights ({eta} left)",
    );
    let points = study.sweep(axes, &|| bar.inc(1));
    bar.finish_and_clear();
    let points = points?;
    let index: Vec<usize> = axes
        .iter()
        .map(|a| {
            study
                .parameters
                .iter()
                .position(|p| p.name == a.name)
                .expect("checked by sweep")
        })
        .collect();
    let mut csv = String::new();
    for a in axes {
        write!(csv, "{},", a.name).expect("writing to a String cannot fail");
    }
    csv.push_str("objective_m,feasible,error\n");
    for p in &points {
        for &i in &index {
            write!(csv, "{},", p.params[i]).expect("writing to a String cannot fail");
        }
        match &p.objective {
            Ok(h) => writeln!(csv, "{h},{},", p.feasible),
            Err(e) => writeln!(csv, "NaN,{},\"{}\"", p.feasible, e.replace('"', "'")),
        }
        .expect("writing to a String cannot fail");
    }
    write_atomic(&out.join("sweep.csv"), csv.as_bytes())?;
    Ok(points)
}

/// The aircraft of a preset: an aircraft preset itself, or the one a study preset names.
pub fn load_any_aircraft(preset: &Path) -> Result<Aircraft> {
    let text = std::fs::read_to_string(preset)
        .map_err(|e| Error::in_file(preset, None, format!("cannot read preset: {e}")))?;
    let is_study = text
        .parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("scenario"));
    if is_study {
        Ok(Study::load(preset)?.aircraft)
    } else {
        study::load_aircraft(preset)
    }
}

/// The rotor held at one condition (`rotor` command).
pub struct RotorQuery {
    pub rpm: f64,
    pub collective_deg: f64,
    pub shaft_deg: f64,
    pub airspeed_mps: f64,
    pub height_m: f64,
}

pub fn rotor(
    preset: &Path,
    q: &RotorQuery,
    fidelity: Fidelity,
    fields: Option<&Path>,
) -> Result<Value> {
    if fields.is_some() && fidelity != Fidelity::Cfd {
        return Err(Error::input(
            "--fields needs --fidelity cfd: the BET model has no flow field",
        ));
    }
    let checks = [
        ("--rpm", q.rpm, 1.0, 2000.0),
        ("--collective", q.collective_deg, -20.0, 30.0),
        ("--shaft", q.shaft_deg, -45.0, 90.0),
        ("--airspeed", q.airspeed_mps, 0.0, 150.0),
        ("--height", q.height_m, 0.0, 1e5),
    ];
    for (flag, v, lo, hi) in checks {
        if !(v >= lo && v <= hi) {
            return Err(Error::input(format!("{flag} {v}: outside [{lo}, {hi}]")));
        }
    }
    let ac = load_any_aircraft(preset)?;
    let cond = RotorCondition {
        omega: q.rpm * PI / 30.0,
        collective: q.collective_deg.to_radians(),
        shaft_tilt: q.shaft_deg.to_radians(),
        velocity: [q.airspeed_mps, 0.0],
        height: q.height_m,
    };
    let (bet, induced) = ac.rotor.steady(&cond);
    let (l, flow) = match fidelity {
        Fidelity::Bet => (bet, Value::Null),
        Fidelity::Cfd => {
            let settings = FlowSettings::default();
            let mut case =
                RotorFlow::new(&ac.rotor, &ac.air, &cond, &settings).map_err(Error::input)?;
            let crossing = case.crossing_time(induced);
            let (settle, average) = (1.3 * crossing, 0.7 * crossing);
            let loads = case
                .averaged(cond.omega, cond.collective, settle, average)
                .map_err(Error::run)?;
            let speed_scale = fields
                .map(|dir| write_rotor_fields(dir, &case.flow))
                .transpose()?;
            let g = case.flow.grid;
            let flow = json!({
                "picture_speed_range_mps": speed_scale.map(|top| [0.0, top]),
                "cells": g.n,
                "cell_size_m": g.h,
                "settle_time_s": settle,
                "averaged_over_s": average,
                "turbulence": format!("Smagorinsky LES, C_s = {}", settings.smagorinsky),
            });
            (loads, flow)
        }
    };
    Ok(json!({
        "thrust_n": l.thrust,
        "h_force_n": l.h_force,
        "side_force_n": l.side_force,
        "torque_nm": l.torque,
        "induced_velocity_mps": l.induced_velocity,
        "flap_a1_deg": l.flap_a1.to_degrees(),
        "flap_b1_deg": l.flap_b1.to_degrees(),
        "disc_area_m2": ac.rotor.disc_area(),
        "air_density_kgm3": ac.air.density,
        "fidelity": fidelity,
        "flow": flow,
    }))
}

/// flow{stem}.vti and the speed on the two planes through `hub` as speed_symmetry_plane{stem}.png and
/// speed_horizontal_plane{stem}.png, in `dir`, on `scale`.
fn write_flow_files(
    dir: &Path,
    stem: &str,
    flow: &crate::flow::Flow,
    hub: [f64; 3],
    scale: &FieldScale,
) -> Result<()> {
    prepare_dir(dir)?;
    output::write_vti(flow, &dir.join(format!("flow{stem}.vti")))?;
    for p in &speed_planes(flow, hub) {
        let name = match p.plane {
            Plane::Symmetry => "symmetry",
            Plane::Horizontal => "horizontal",
        };
        write_atomic(
            &dir.join(format!("speed_{name}_plane{stem}.png")),
            &field_png(p.width, p.height, &p.speeds, scale, 8),
        )?;
    }
    Ok(())
}

/// The flow of a rotor's box (hub at the origin) in `dir`, both pictures on one colour scale from 0 to the
/// highest speed rounded up to 5 m/s; returns that top.
fn write_rotor_fields(dir: &Path, flow: &crate::flow::Flow) -> Result<f64> {
    let fastest = speed_planes(flow, [0.0; 3])
        .iter()
        .flat_map(|p| p.speeds.iter())
        .fold(0.0f64, |m, &v| m.max(v));
    let top = (fastest / 5.0).ceil().max(1.0) * 5.0;
    let scale = FieldScale {
        name: "speed",
        unit: "m/s",
        range: (0.0, top),
    };
    write_flow_files(dir, "", flow, [0.0; 3], &scale)?;
    Ok(top)
}

/// `trim`: steady level autorotation over a speed range; writes trim.csv.
pub fn trim(
    preset: &Path,
    out: &Path,
    (lo, hi, step): (f64, f64, f64),
) -> Result<Vec<trim::TrimPoint>> {
    let ac = load_any_aircraft(preset)?;
    let n = ((hi - lo) / step + 1e-9).floor() as usize + 1;
    if n > 10_000 {
        return Err(Error::input(format!(
            "--speeds: {n} points is too many (at most 10000)"
        )));
    }
    prepare_dir(out)?;
    let speeds: Vec<f64> = (0..n).map(|i| lo + i as f64 * step).collect();
    let points = trim::trim_sweep(&ac, &speeds)?;
    let mut csv =
        String::from("airspeed_mps,rotor_rpm,disc_aoa_deg,collective_deg,prop_thrust_n,power_kw\n");
    for p in &points {
        csv.push_str(&format!(
            "{:.3},{:.3},{:.4},{:.3},{:.2},{:.4}\n",
            p.airspeed_mps,
            p.rotor_rpm,
            p.disc_aoa_deg,
            p.collective_deg,
            p.prop_thrust_n,
            p.power_kw
        ));
    }
    write_atomic(&out.join("trim.csv"), csv.as_bytes())?;
    Ok(points)
}
