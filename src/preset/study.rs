//! The study preset (`presets/*.toml`): the takeoff, its design parameters and limits, the flight's settings,
//! the optimizer's and the flow solver's, checked and turned into a [`Study`].

use super::aircraft::load_aircraft;
use super::optimizer::OptimizerFile;
use super::text::PresetText;
use crate::bounds::{Bound, Bounded};
use crate::control::{Form, Limits, Schedule, Takeoff, TrainerSpec};
use crate::error::Result;
use crate::files::{MAX_PRESET_BYTES, read_input};
use crate::flow::Flow;
use crate::model::runway::Runway;
use crate::model::wind::Wind;
use crate::sim::{Dynamics, FlightSetup, MAX_STEPS, SixDof};
use crate::study::robust::MAX_CASES;
use crate::study::{
    Case, Cluster, Conditions, DynamicsSettings, Measure, Model, Parameter, Robust, Safety, Study,
    check_times,
};
use crate::vbm::{CoupledFlow, FlowSettings};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// The study preset file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    name: String,
    aircraft: String,
    scenario: Takeoff,
    target_distance_m: f64,
    start: StartFile,
    parameters: BTreeMap<String, ParameterSpec>,
    limits: Limits,
    propeller_pitch: PitchFile,
    simulation: SimulationFile,
    #[serde(default)]
    optimizer: OptimizerFile,
    #[serde(default)]
    flow: FlowSettings,
    #[serde(default)]
    fields: FieldsFile,
    #[serde(default)]
    conditions: Conditions,
    #[serde(default)]
    safety: Safety,
    #[serde(default)]
    robust: Option<RobustFile>,
    #[serde(default)]
    cluster: Cluster,
    #[serde(default)]
    dynamics: DynamicsSettings,
    #[serde(default)]
    trainer: TrainerSpec,
}

/// The preset's `[robust]` table: the measure and the cases, each a name and keys of `[conditions]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobustFile {
    measure: Measure,
    cases: Vec<toml::Table>,
}

/// A design parameter's start value and box.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParameterSpec {
    start: f64,
    min: f64,
    max: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartFile {
    rotor_rpm: f64,
    prerotator_off_s: f64,
    brakes_off_s: f64,
}

impl Bounded for StartFile {
    fn bounds(&self) -> Vec<Bound> {
        vec![
            Bound::new("rotor_rpm", self.rotor_rpm, 50.0, 1000.0, "rpm"),
            Bound::new("prerotator_off_s", self.prerotator_off_s, 0.0, 600.0, "s"),
            Bound::new("brakes_off_s", self.brakes_off_s, 0.0, 600.0, "s"),
        ]
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PitchFile {
    /// (time s, pitch deg) points.
    points: Vec<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SimulationFile {
    time_step_s: f64,
    /// The step of a flight in the flow solver, where it is not `time_step_s`: the blade forces are held over
    /// a step while the flow runs under them, so its size belongs to the flow's coupling, not to the BET's
    /// integration.
    #[serde(default)]
    flow_time_step_s: Option<f64>,
    max_time_s: f64,
    after_target_s: f64,
}

impl SimulationFile {
    fn flow_time_step_s(&self) -> f64 {
        self.flow_time_step_s.unwrap_or(self.time_step_s)
    }
}

impl Bounded for SimulationFile {
    fn bounds(&self) -> Vec<Bound> {
        let mut bounds = vec![
            Bound::new("time_step_s", self.time_step_s, 1e-4, 10.0, "s"),
            Bound::new("max_time_s", self.max_time_s, 1.0, 3600.0, "s"),
            Bound::new("after_target_s", self.after_target_s, 0.0, 3600.0, "s"),
        ];
        if let Some(step) = self.flow_time_step_s {
            bounds.push(Bound::new("flow_time_step_s", step, 1e-4, 10.0, "s"));
        }
        bounds
    }
}

/// The preset's optional `[fields]` table.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FieldsFile {
    /// Flight times at which a flight in the flow solver hands out its whole flow [s].
    #[serde(default)]
    times_s: Vec<f64>,
}

/// Loads a study preset and the aircraft it names.
pub fn load_study(path: &Path) -> Result<Study> {
    study_from_text(PresetText::read(path)?)
}

/// Loads a study preset flown with `model` where it is given, over the preset's `[dynamics] model` (the command
/// line's `--dynamics`): an aircraft without the 6-DOF tables loads in 3 DOF whatever the default.
pub fn load_study_as(path: &Path, model: Option<Model>) -> Result<Study> {
    build(PresetText::read(path)?, model)
}

/// Builds a study from a preset's text, as if it were the file at `text.path` (the aircraft is found relative
/// to it): the check of a preset before it is written.
pub fn study_from_text(text: PresetText) -> Result<Study> {
    build(text, None)
}

fn build(text: PresetText, model: Option<Model>) -> Result<Study> {
    let path = text.path;
    let mut file: StudyFile = text.parse()?;
    if let Some(model) = model {
        file.dynamics.model = model;
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    // The aircraft preset is named here: if it cannot be read, this line is the one to fix; an error inside
    // it is its own file's.
    let aircraft_path = dir.join(&file.aircraft);
    read_input(&aircraft_path, "aircraft preset", MAX_PRESET_BYTES)
        .map_err(|e| text.error("aircraft", e))?;
    let aircraft = load_aircraft(&aircraft_path)?;
    text.check_range(
        "target_distance_m",
        file.target_distance_m,
        1.0,
        10_000.0,
        "m",
    )?;
    text.check("start", &file.start)?;
    text.check("limits", &file.limits)?;
    text.check("simulation", &file.simulation)?;
    check_steps(&text, &file.simulation, &file.dynamics)?;
    let prop_pitch = pitch_schedule(&text, &file.propeller_pitch)?;
    let parameters = parameters(&text, file.scenario, &file.parameters)?;
    let (st, s) = (&file.start, &file.simulation);
    let setup = FlightSetup {
        initial_rotor_rpm: st.rotor_rpm,
        prerotator_off_s: st.prerotator_off_s,
        brakes_off_s: st.brakes_off_s,
        target_distance_m: file.target_distance_m,
        time_step_s: s.time_step_s,
        max_time_s: s.max_time_s,
        // The flights shown are watched to the safety horizon at least.
        after_target_s: Some(s.after_target_s.max(file.safety.horizon_s)),
        aerodynamics: true,
        wind: Arc::new(Wind::calm()),
        runway: Runway::default(),
        dynamics: Dynamics::ThreeDof,
    };
    text.check("dynamics", &file.dynamics)?;
    text.check("trainer", &file.trainer)?;
    text.check("conditions", &file.conditions)?;
    text.check("safety", &file.safety)?;
    text.check("cluster", &file.cluster)?;
    let (optimizer, cfd_max_iterations, multi) = file.optimizer.settings(&text)?;
    text.check("flow", &file.flow)?;
    let box_grid = CoupledFlow::grid(&aircraft, &file.flow)
        .map_err(|e| text.error("flow", format!("the flow's box: {e}")))?;
    Flow::check_size(&box_grid).map_err(|e| {
        text.error(
            "flow.cells_per_radius",
            format!("{e}: lower it, or the box's radii"),
        )
    })?;
    if file.fields.times_s.len() > MAX_LIST {
        return Err(text.error("fields.times_s", format!("at most {MAX_LIST} times")));
    }
    let field_times_s = check_times(&file.fields.times_s, s.max_time_s)
        .map_err(|e| text.error("fields.times_s", e))?;
    let mut study = Study {
        name: file.name,
        path: path.to_path_buf(),
        aircraft,
        takeoff: file.scenario,
        form: Form::Paper(file.scenario),
        parameters,
        limits: file.limits,
        prop_pitch,
        setup,
        dynamics: file.dynamics,
        trainer: file.trainer,
        simulation_time_step_s: s.time_step_s,
        optimizer,
        cfd_max_iterations,
        multi,
        flow: file.flow,
        flow_time_step_s: s.flow_time_step_s(),
        field_times_s,
        conditions: file.conditions,
        safety: file.safety,
        robust: None,
        condition_overrides: Vec::new(),
        cluster: file.cluster,
    };
    study.robust = file.robust.map(|r| robust(&text, &study, r)).transpose()?;
    let least = study.multi_least_evaluations();
    if multi.max_evaluations < least {
        return Err(text.error(
            "optimizer.multi_max_evaluations",
            format!(
                "{}: the flow's values and slopes at the BET optimum take {} procedures and a step one more: at \
                 least {least}",
                multi.max_evaluations,
                least - 1
            ),
        ));
    }
    study.apply_conditions();
    if study.dynamics.model == Model::SixDof {
        // Said here, where the line of `[dynamics]` is known.
        SixDof::new(&study.aircraft, study.dynamics.pilot).map_err(|e| {
            text.error(
                "dynamics.model",
                format!("the 6-DOF model of `{}`: {e}", study.aircraft.name),
            )
        })?;
    }
    study.apply_dynamics()?;
    Ok(study)
}

/// The condition set: at least one case and at most `MAX_CASES`, each case's keys those of `[conditions]` with
/// values in their ranges.
fn robust(text: &PresetText, study: &Study, file: RobustFile) -> Result<Robust> {
    let key = "robust.cases";
    if file.cases.is_empty() || file.cases.len() > MAX_CASES {
        return Err(text.error(
            key,
            format!("needs 1 to {MAX_CASES} cases, not {}", file.cases.len()),
        ));
    }
    let mut cases = Vec::new();
    for (i, table) in file.cases.into_iter().enumerate() {
        let mut name = format!("case {}", i + 1);
        let mut overrides = Vec::new();
        for (k, v) in table {
            if k == "name" {
                name = v
                    .as_str()
                    .ok_or_else(|| text.error(key, format!("case {}: `name` is text", i + 1)))?
                    .to_string();
                continue;
            }
            flatten(&k, &v, &mut overrides);
        }
        let mut probe = study.clone();
        probe
            .set_conditions(&overrides)
            .map_err(|e| text.error(key, format!("case {} ({name}): {e}", i + 1)))?;
        cases.push(Case { name, overrides });
    }
    Ok(Robust {
        measure: file.measure,
        cases,
    })
}

/// A case's keys as `--condition` pairs: sub-tables dotted (`gust.onset_m`), values as written.
fn flatten(key: &str, value: &toml::Value, out: &mut Vec<(String, String)>) {
    match value {
        toml::Value::Table(t) => {
            for (k, v) in t {
                flatten(&format!("{key}.{k}"), v, out);
            }
        }
        toml::Value::String(s) => out.push((key.to_string(), s.clone())),
        toml::Value::Float(f) => out.push((key.to_string(), f.to_string())),
        toml::Value::Integer(n) => out.push((key.to_string(), n.to_string())),
        toml::Value::Boolean(b) => out.push((key.to_string(), b.to_string())),
        // An array or a date is no condition's value: `set` refuses it by name.
        _ => out.push((key.to_string(), "(not a number)".into())),
    }
}

/// Most points of the propeller-pitch schedule.
const MAX_LIST: usize = 1000;

/// A flight of at most `MAX_STEPS` steps, in the BET and in the flow, in either dynamics model (the command line
/// and the window may switch it): the time limit over each step.
fn check_steps(text: &PresetText, s: &SimulationFile, d: &DynamicsSettings) -> Result<()> {
    for (key, step) in [
        ("simulation.time_step_s", s.time_step_s),
        ("simulation.flow_time_step_s", s.flow_time_step_s()),
        ("dynamics.time_step_s", d.time_step_s),
    ] {
        let steps = (s.max_time_s / step).ceil();
        if steps > MAX_STEPS as f64 {
            return Err(text.error(
                key,
                format!(
                    "{} s in steps of {step} s is {steps:.0} steps, more than the {MAX_STEPS} a flight may \
                     take (about {:.0} s of BET flight): lengthen the step or shorten \
                     `simulation.max_time_s`",
                    s.max_time_s,
                    steps * 2e-5
                ),
            ));
        }
    }
    Ok(())
}

/// The propeller-pitch schedule: finite points, pitch in range, times increasing.
fn pitch_schedule(text: &PresetText, pitch: &PitchFile) -> Result<Schedule> {
    let key = "propeller_pitch.points";
    if pitch.points.len() > MAX_LIST {
        return Err(text.error(key, format!("at most {MAX_LIST} points")));
    }
    for (i, p) in pitch.points.iter().enumerate() {
        if !p.iter().all(|v| v.is_finite()) {
            return Err(text.error(key, format!("point {} is not finite", i + 1)));
        }
        text.check_range(key, p[1], -10.0, 60.0, "deg")?;
    }
    Schedule::new(pitch.points.iter().map(|p| (p[0], p[1])).collect()).ok_or_else(|| {
        text.error(
            key,
            "needs at least one point, with strictly increasing times",
        )
    })
}

/// The takeoff's design parameters in its order, each with a box inside the physical span of its unit and a
/// start inside its box.
fn parameters(
    text: &PresetText,
    takeoff: Takeoff,
    specs: &BTreeMap<String, ParameterSpec>,
) -> Result<Vec<Parameter>> {
    let names = takeoff.parameter_names();
    for name in specs.keys() {
        if !names.contains(&name.as_str()) {
            return Err(text.error(
                &format!("parameters.{name}"),
                format!(
                    "unknown parameter for the {takeoff:?} takeoff (it has {})",
                    names.join(", ")
                ),
            ));
        }
    }
    let mut parameters = Vec::new();
    for &name in names {
        let key = format!("parameters.{name}");
        let p = specs
            .get(name)
            .ok_or_else(|| text.error("parameters", format!("missing parameter {name}")))?;
        let unit = Takeoff::unit(name);
        let span = takeoff.span(name);
        text.check_range(&format!("{key}.min"), p.min, span.0, span.1, unit)?;
        text.check_range(&format!("{key}.max"), p.max, span.0, span.1, unit)?;
        if p.min >= p.max {
            return Err(text.error(
                &key,
                format!("empty or reversed box: min {} >= max {}", p.min, p.max),
            ));
        }
        text.check_range(&format!("{key}.start"), p.start, p.min, p.max, unit)?;
        parameters.push(Parameter {
            name: name.to_string(),
            value: p.start,
            min: p.min,
            max: p.max,
            line: super::text::line_of_key(&text.text, &key),
        });
    }
    if takeoff == Takeoff::Classic && parameters[0].min < 1.0 {
        return Err(text.error(
            "parameters.D1.min",
            "the classic ramp needs D1 >= 1 s (paper, constraint 2)",
        ));
    }
    Ok(parameters)
}
