//! Studies: a preset (aircraft, scenario, design parameters, limits) turned into runnable simulations.

pub mod optimize;
pub mod preset;
pub mod trim;

use crate::control::{self, Limits, Procedure, Scenario, Schedule};
use crate::error::{Error, Result};
use crate::events::{RunEvent, Sink};
use crate::flow::coupled::CoupledFlow;
use crate::flow::rotor_flow::FlowSettings;
use crate::model::Aircraft;
use crate::model::airfoil::Airfoil;
use crate::model::airframe::{AirframeSpec, GearSpec, PrerotatorSpec};
use crate::model::atmosphere::Air;
use crate::model::propeller::{Propeller, PropellerSpec};
use crate::model::rotor::{BetRotor, RotorSpec};
use crate::optim::{LinearConstraint, Settings};
use crate::sim::{self, Simulator, Trajectory};
use optimize::OptimizerFile;
use preset::PresetText;
use serde::Deserialize;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// Flight time between the flow planes a coupled flight reports [s].
const FLOW_PLANE_INTERVAL_S: f64 = 0.5;

/// The aircraft preset file (`presets/aircraft/*.toml`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AircraftFile {
    name: String,
    mass_kg: f64,
    /// Collective of steady autorotating flight [deg] (for `trim`).
    flight_collective_deg: f64,
    #[serde(default)]
    air: Option<Air>,
    rotor: RotorSpec,
    propeller: PropellerSpec,
    airframe: AirframeSpec,
    gear: GearSpec,
    prerotator: PrerotatorSpec,
}

/// A design parameter's start value and box.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    pub start: f64,
    pub min: f64,
    pub max: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartFile {
    rotor_rpm: f64,
    prerotator_off_s: f64,
    brakes_off_s: f64,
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
    max_time_s: f64,
    after_target_s: f64,
}

/// The study preset file (`presets/*.toml`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    name: String,
    aircraft: String,
    scenario: Scenario,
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
}

/// The preset's optional `[fields]` table.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FieldsFile {
    /// Flight times at which a flight in the flow solver hands out its whole flow [s].
    #[serde(default)]
    times_s: Vec<f64>,
}

/// A design parameter: name, value and box.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: f64,
    pub min: f64,
    pub max: f64,
}

/// A loaded, validated study.
#[derive(Debug, Clone)]
pub struct Study {
    pub name: String,
    pub path: PathBuf,
    pub aircraft: Aircraft,
    pub scenario: Scenario,
    /// Start values and boxes, in the order of `Scenario::parameter_names`.
    pub parameters: Vec<Parameter>,
    pub limits: Limits,
    pub prop_pitch: Schedule,
    pub sim: sim::Scenario,
    pub optimizer: Settings,
    /// The optimizer's iteration cap with flights in the flow solver.
    pub cfd_max_iterations: usize,
    /// The flow solver's grid and settings (preset `[flow]`), for flights with the CFD fidelity.
    pub flow: FlowSettings,
    /// Flight times at which a flight in the flow solver hands out its whole flow (`RunEvent::FlowSnapshot`),
    /// increasing [s].
    pub field_times_s: Vec<f64>,
}

/// The aerodynamics a flight is flown with.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Fidelity {
    /// Blade element theory with momentum inflow (fast).
    #[default]
    Bet,
    /// Unsteady flow solver with a Virtual Blade Model.
    Cfd,
}

impl Fidelity {
    /// How the window names it.
    pub fn name(self) -> &'static str {
        match self {
            Fidelity::Bet => "BET",
            Fidelity::Cfd => "CFD",
        }
    }

    /// How the command line and the files name it.
    pub fn key(self) -> &'static str {
        match self {
            Fidelity::Bet => "bet",
            Fidelity::Cfd => "cfd",
        }
    }
}

/// The result of one simulated procedure.
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub params: Vec<f64>,
    pub trajectory: Trajectory,
    /// H at the target distance [m].
    pub objective_m: f64,
    /// The constraints and their slack a·x - b (≤ 0 holds).
    pub constraint_slack: Vec<(String, f64)>,
    pub feasible: bool,
}

impl Study {
    /// Loads a study preset and the aircraft it names.
    pub fn load(path: &Path) -> Result<Study> {
        Study::from_text(PresetText::read(path)?)
    }

    /// Builds a study from a preset's text, as if it were the file at `text.path` (the aircraft is found
    /// relative to it): the check of a preset before it is written.
    pub fn from_text(text: PresetText) -> Result<Study> {
        let path = text.path;
        let file: StudyFile = text.parse()?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let aircraft = load_aircraft(&dir.join(&file.aircraft)).map_err(|e| match e {
            Error::Input { file: None, .. } => text.error("aircraft", e),
            other => other,
        })?;
        text.check_range(
            "target_distance_m",
            file.target_distance_m,
            1.0,
            10_000.0,
            "m",
        )?;
        let st = &file.start;
        text.check_range("start.rotor_rpm", st.rotor_rpm, 50.0, 1000.0, "rpm")?;
        text.check_range(
            "start.prerotator_off_s",
            st.prerotator_off_s,
            0.0,
            600.0,
            "s",
        )?;
        text.check_range("start.brakes_off_s", st.brakes_off_s, 0.0, 600.0, "s")?;
        let l = &file.limits;
        text.check_range(
            "limits.phi_r_rate_deg_s",
            l.phi_r_rate_deg_s,
            1e-3,
            1000.0,
            "deg/s",
        )?;
        text.check_range(
            "limits.theta0_rate_deg_s",
            l.theta0_rate_deg_s,
            1e-3,
            1000.0,
            "deg/s",
        )?;
        text.check_range("limits.phi_r_max_deg", l.phi_r_max_deg, -30.0, 45.0, "deg")?;
        text.check_range(
            "limits.theta0_max_deg",
            l.theta0_max_deg,
            -10.0,
            30.0,
            "deg",
        )?;
        let s = &file.simulation;
        text.check_range("simulation.time_step_s", s.time_step_s, 1e-4, 10.0, "s")?;
        text.check_range("simulation.max_time_s", s.max_time_s, 1.0, 3600.0, "s")?;
        text.check_range(
            "simulation.after_target_s",
            s.after_target_s,
            0.0,
            3600.0,
            "s",
        )?;
        for (i, p) in file.propeller_pitch.points.iter().enumerate() {
            let key = "propeller_pitch.points";
            if !p.iter().all(|v| v.is_finite()) {
                return Err(text.error(key, format!("point {} is not finite", i + 1)));
            }
            text.check_range(key, p[1], -10.0, 60.0, "deg")?;
        }
        let prop_pitch = Schedule::new(
            file.propeller_pitch
                .points
                .iter()
                .map(|p| (p[0], p[1]))
                .collect(),
        )
        .ok_or_else(|| {
            text.error(
                "propeller_pitch.points",
                "needs at least one point, with strictly increasing times",
            )
        })?;

        let names = file.scenario.parameter_names();
        for name in file.parameters.keys() {
            if !names.contains(&name.as_str()) {
                return Err(text.error(
                    &format!("parameters.{name}"),
                    format!(
                        "unknown parameter for the {:?} takeoff (it has {})",
                        file.scenario,
                        names.join(", ")
                    ),
                ));
            }
        }
        let mut parameters = Vec::new();
        for &name in names {
            let key = format!("parameters.{name}");
            let p = file
                .parameters
                .get(name)
                .ok_or_else(|| text.error("parameters", format!("missing parameter {name}")))?;
            let span = if Scenario::unit(name) == "s" {
                (0.0, 600.0)
            } else {
                (-45.0, 45.0)
            };
            let unit = Scenario::unit(name);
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
            });
        }
        if file.scenario == Scenario::Classic && parameters[0].min < 1.0 {
            return Err(text.error(
                "parameters.D1.min",
                "the classic ramp needs D1 >= 1 s (paper, constraint 2)",
            ));
        }
        let sim = sim::Scenario {
            initial_rotor_rpm: st.rotor_rpm,
            prerotator_off_s: st.prerotator_off_s,
            brakes_off_s: st.brakes_off_s,
            target_distance_m: file.target_distance_m,
            time_step_s: s.time_step_s,
            max_time_s: s.max_time_s,
            after_target_s: Some(s.after_target_s),
            aerodynamics: true,
        };
        let (optimizer, cfd_max_iterations) = file.optimizer.settings(&text)?;
        let f = &file.flow;
        text.check_range(
            "flow.cells_per_radius",
            f.cells_per_radius as f64,
            2.0,
            32.0,
            "cells",
        )?;
        for (key, v) in [
            ("flow.ahead_radii", f.ahead_radii),
            ("flow.behind_radii", f.behind_radii),
            ("flow.side_radii", f.side_radii),
            ("flow.above_radii", f.above_radii),
            ("flow.below_radii", f.below_radii),
        ] {
            text.check_range(key, v, 1.0, 50.0, "rotor radii")?;
        }
        text.check_range("flow.smagorinsky", f.smagorinsky, 0.0, 0.5, "")?;
        text.check_range("flow.courant", f.courant, 0.05, 1.5, "")?;
        text.check_range("flow.climb_m", f.climb_m, 0.0, 500.0, "m")?;
        text.check_range("flow.spin_up_s", f.spin_up_s, 0.0, 60.0, "s")?;
        let field_times_s = check_times(&file.fields.times_s, s.max_time_s)
            .map_err(|e| text.error("fields.times_s", e))?;
        Ok(Study {
            name: file.name,
            path: path.to_path_buf(),
            aircraft,
            scenario: file.scenario,
            parameters,
            limits: file.limits,
            prop_pitch,
            sim,
            optimizer,
            cfd_max_iterations,
            flow: file.flow,
            field_times_s,
        })
    }

    pub fn parameter_values(&self) -> Vec<f64> {
        self.parameters.iter().map(|p| p.value).collect()
    }

    /// Applies `NAME=VALUE` overrides to the start values (the `--set` option).
    pub fn set_parameters(&mut self, overrides: &[(String, f64)]) -> Result<()> {
        for (name, value) in overrides {
            let p = self
                .parameters
                .iter_mut()
                .find(|p| &p.name == name)
                .ok_or_else(|| {
                    let names: Vec<&str> = self.scenario.parameter_names().to_vec();
                    Error::input(format!(
                        "--set {name}: no such parameter in {} (it has {})",
                        self.path.display(),
                        names.join(", ")
                    ))
                })?;
            if !value.is_finite() {
                return Err(Error::input(format!(
                    "--set {name}={value}: not a finite number"
                )));
            }
            p.value = *value;
        }
        Ok(())
    }

    pub fn procedure(&self, params: &[f64]) -> Procedure {
        Procedure {
            scenario: self.scenario,
            values: params.to_vec(),
            prop_pitch: self.prop_pitch.clone(),
        }
    }

    pub fn constraints(&self) -> Vec<LinearConstraint> {
        control::constraints(self.scenario, &self.limits)
    }

    /// Simulates the procedure for `params` with the study's settings and the BET model.
    pub fn evaluate(&self, params: &[f64]) -> Result<Evaluation> {
        self.evaluate_observed(params, &self.sim, None, None, |_| {})
    }

    /// H(X) of the procedure for `params` at `fidelity`, the flight stopping at the target distance; raising
    /// `stop` ends the flight with an error.
    pub fn objective(
        &self,
        params: &[f64],
        fidelity: Fidelity,
        stop: Option<&AtomicBool>,
    ) -> Result<f64> {
        let run = sim::Scenario {
            after_target_s: None,
            ..self.sim.clone()
        };
        let flow = self.flow_for(params, fidelity)?;
        self.evaluate_observed(params, &run, stop, flow.as_ref(), |_| {})
            .map(|e| e.objective_m)
    }

    /// Flies the procedure for `params` at `fidelity` with the study's settings, telling `sink` about the flight
    /// as it goes; raising `stop` ends the flight with an error.
    pub fn fly(
        &self,
        label: &str,
        params: &[f64],
        fidelity: Fidelity,
        sink: &mut dyn Sink,
        stop: &AtomicBool,
    ) -> Result<Evaluation> {
        let flow = self.flow_for(params, fidelity)?;
        let flow = flow.as_ref();
        sink.event(&RunEvent::FlightStarted { label });
        let mut next_planes = 0.0;
        let mut snapshots = self.field_times_s.iter().peekable();
        let evaluation = self.evaluate_observed(params, &self.sim, Some(stop), flow, |sample| {
            sink.event(&RunEvent::Sample { label, sample });
            let Some(flow) = flow else { return };
            let flow = flow.borrow();
            if sample.t >= next_planes {
                let planes = flow.planes();
                sink.event(&RunEvent::FlowPlanes {
                    label,
                    t: sample.t,
                    planes: &planes,
                });
                next_planes += FLOW_PLANE_INTERVAL_S;
            }
            // The first step at or after a requested time (within a rounding of it).
            if snapshots.next_if(|&&t| sample.t >= t - 1e-9).is_some() {
                while snapshots.next_if(|&&t| sample.t >= t - 1e-9).is_some() {}
                sink.event(&RunEvent::FlowSnapshot {
                    label,
                    t: sample.t,
                    flow: &flow.flow,
                    hub: flow.hub(),
                });
            }
        })?;
        sink.event(&RunEvent::FlightFinished {
            label,
            evaluation: &evaluation,
        });
        Ok(evaluation)
    }

    /// The flow a flight at `fidelity` flies in: none for the BET model; for the flow solver a box of air that
    /// travels with the aircraft, spun up for `spin_up_s` with the aircraft at rest before the start.
    fn flow_for(
        &self,
        params: &[f64],
        fidelity: Fidelity,
    ) -> Result<Option<RefCell<CoupledFlow<'_>>>> {
        if fidelity == Fidelity::Bet {
            return Ok(None);
        }
        let procedure = self.procedure(params);
        let at_rest = Simulator {
            aircraft: &self.aircraft,
            scenario: &self.sim,
            procedure: &procedure,
            stop: None,
            flow: None,
        };
        let start = at_rest.initial_state();
        let hub = self.aircraft.rotor.spec.hub_height_m + start[1].max(0.0);
        let settings = &self.flow;
        let mut flow = CoupledFlow::new(&self.aircraft, hub, settings.climb_m, settings)
            .map_err(Error::input)?;
        let controls = procedure.controls(0.0);
        let propeller = self.aircraft.propeller.loads(controls.theta_p, 0.0);
        flow.spin_up(
            settings.spin_up_s,
            &at_rest.condition(&start, 0.0),
            &propeller,
        )
        .map_err(|e| Error::run(format!("the flow solver: {e}")))?;
        Ok(Some(RefCell::new(flow)))
    }

    fn evaluate_observed(
        &self,
        params: &[f64],
        run: &sim::Scenario,
        stop: Option<&AtomicBool>,
        flow: Option<&RefCell<CoupledFlow>>,
        observe: impl FnMut(&sim::Sample),
    ) -> Result<Evaluation> {
        let procedure = self.procedure(params);
        let simulator = Simulator {
            aircraft: &self.aircraft,
            scenario: run,
            procedure: &procedure,
            stop,
            flow,
        };
        let trajectory = simulator.run_from(simulator.initial_state(), observe)?;
        let objective_m = trajectory
            .height_at_target()
            .expect("run() returns only flights that reach the target");
        let problem = self.problem();
        let constraint_slack = problem
            .rows()
            .iter()
            .map(|c| (c.name.clone(), c.slack(params)))
            .collect();
        let feasible = problem.is_feasible(params);
        Ok(Evaluation {
            params: params.to_vec(),
            trajectory,
            objective_m,
            constraint_slack,
            feasible,
        })
    }
}

/// Flight times as a study takes them: finite, from 0 to `max_time`, increasing.
pub fn check_times(times: &[f64], max_time: f64) -> std::result::Result<Vec<f64>, String> {
    for (k, &t) in times.iter().enumerate() {
        if !(0.0..=max_time).contains(&t) {
            return Err(format!("{t} s is outside the flight, 0 to {max_time} s"));
        }
        if k > 0 && t <= times[k - 1] {
            return Err(format!(
                "the times must increase ({} then {t})",
                times[k - 1]
            ));
        }
    }
    Ok(times.to_vec())
}

/// Loads an aircraft preset, its airfoil polars and builds the models.
pub fn load_aircraft(path: &Path) -> Result<Aircraft> {
    let text = PresetText::read(path)?;
    let f: AircraftFile = text.parse()?;
    let dir = path.parent().unwrap_or(Path::new("."));
    text.check_range("mass_kg", f.mass_kg, 50.0, 5000.0, "kg")?;
    text.check_range(
        "flight_collective_deg",
        f.flight_collective_deg,
        -5.0,
        15.0,
        "deg",
    )?;
    let air = f.air.unwrap_or_default();
    text.check_range("air.density", air.density, 0.3, 1.5, "kg/m^3")?;
    text.check_range("air.viscosity", air.viscosity, 1e-6, 1e-4, "Pa s")?;
    text.check_range(
        "air.speed_of_sound",
        air.speed_of_sound,
        200.0,
        400.0,
        "m/s",
    )?;
    let r = &f.rotor;
    if r.blades != 2 {
        return Err(text.error(
            "rotor.blades",
            "the rotor model is a two-bladed teetering rotor: blades = 2",
        ));
    }
    text.check_range("rotor.radius_m", r.radius_m, 1.0, 10.0, "m")?;
    text.check_range("rotor.chord_m", r.chord_m, 0.02, 1.0, "m")?;
    text.check_range(
        "rotor.root_cutout_m",
        r.root_cutout_m,
        0.0,
        0.5 * r.radius_m,
        "m",
    )?;
    text.check_range("rotor.tip_loss_factor", r.tip_loss_factor, 0.9, 1.0, "")?;
    text.check_range("rotor.inertia_kgm2", r.inertia_kgm2, 1.0, 5000.0, "kg m^2")?;
    text.check_range("rotor.hub_height_m", r.hub_height_m, 0.5, 5.0, "m")?;
    let p = &f.propeller;
    text.check_range("propeller.blades", p.blades as f64, 2.0, 8.0, "")?;
    text.check_range("propeller.diameter_m", p.diameter_m, 0.5, 4.0, "m")?;
    text.check_range("propeller.chord_m", p.chord_m, 0.01, 0.5, "m")?;
    text.check_range("propeller.rpm", p.rpm, 300.0, 6000.0, "rpm")?;
    text.check_range(
        "propeller.static_thrust_n",
        p.static_thrust_n,
        10.0,
        20_000.0,
        "N",
    )?;
    text.check_range(
        "propeller.full_pitch_deg",
        p.full_pitch_deg,
        1.0,
        45.0,
        "deg",
    )?;
    text.check_range(
        "propeller.engine_power_kw",
        p.engine_power_kw,
        1.0,
        1000.0,
        "kW",
    )?;
    text.check_range(
        "propeller.induced_power_factor",
        p.induced_power_factor,
        1.0,
        2.0,
        "",
    )?;
    text.check_range(
        "airframe.drag_area_m2",
        f.airframe.drag_area_m2,
        0.0,
        20.0,
        "m^2",
    )?;
    let body = &f.airframe.fuselage;
    for (key, v) in [
        ("length_m", body.length_m),
        ("width_m", body.width_m),
        ("height_m", body.height_m),
    ] {
        text.check_range(&format!("airframe.fuselage.{key}"), v, 0.1, 20.0, "m")?;
    }
    for (key, at) in [
        (
            "airframe.fuselage.centre_from_hub_m",
            body.centre_from_hub_m,
        ),
        ("propeller.centre_from_hub_m", p.centre_from_hub_m),
    ] {
        for v in at {
            text.check_range(key, v, -20.0, 20.0, "m")?;
        }
    }
    let g = &f.gear;
    text.check_range(
        "gear.stiffness_n_per_m",
        g.stiffness_n_per_m,
        1e3,
        1e7,
        "N/m",
    )?;
    text.check_range(
        "gear.damping_ns_per_m",
        g.damping_ns_per_m,
        0.0,
        1e6,
        "N s/m",
    )?;
    text.check_range("gear.rolling_friction", g.rolling_friction, 0.0, 1.0, "")?;
    text.check_range("gear.brake_friction", g.brake_friction, 0.0, 2.0, "")?;
    text.check_range(
        "prerotator.max_torque_nm",
        f.prerotator.max_torque_nm,
        0.0,
        1e5,
        "N m",
    )?;

    let polars = |key: &str, files: &[String]| -> Result<Vec<PathBuf>> {
        if files.is_empty() {
            return Err(text.error(key, "needs at least one polar file"));
        }
        files
            .iter()
            .map(|name| {
                let file = dir.join(name);
                if file.is_file() {
                    Ok(file)
                } else {
                    Err(text.error(key, format!("polar file {} not found", file.display())))
                }
            })
            .collect()
    };
    let rotor_files = polars("rotor.polars", &r.polars)?;
    let rotor_airfoil = Airfoil::load(
        &r.airfoil,
        &rotor_files,
        (r.radius_m - r.root_cutout_m) / r.chord_m,
    )?;
    let prop_files = polars("propeller.polars", &p.polars)?;
    let prop_airfoil = Airfoil::load(&p.airfoil, &prop_files, 0.5 * p.diameter_m / p.chord_m)?;
    let propeller =
        Propeller::new(f.propeller, prop_airfoil, air).map_err(|e| text.error("propeller", e))?;
    Ok(Aircraft {
        name: f.name,
        mass_kg: f.mass_kg,
        air,
        rotor: BetRotor::new(f.rotor, rotor_airfoil, air),
        propeller,
        airframe: f.airframe,
        gear: f.gear,
        prerotator: f.prerotator,
        flight_collective_deg: f.flight_collective_deg,
    })
}
