//! Studies: an aircraft, a takeoff and its design parameters with their limits, turned into flights
//! ([`evaluate`]), optimizations ([`optimize`]), sweeps ([`sweep`]), trims ([`trim`], and in 6 DOF [`level_flight`]) and their modes ([`modes`]), told as they run to the
//! sinks of [`events`]. A study is read from its preset by [`crate::preset`].

pub mod cluster;
pub mod conditions;
pub mod dynamics;
mod evaluate;
mod evaluation;
mod events;
mod executor;
mod fidelity;
mod flight;
mod free_form;
mod journal;
pub mod level_flight;
pub mod modes;
mod optimization;
mod optimize;
mod pareto;
pub mod robust;
pub mod safety;
mod sweep;
pub mod trainer;
pub mod trim;

pub use cluster::{Cluster, ExecutorKind};
pub use conditions::Conditions;
pub use dynamics::{DynamicsSettings, Model};
pub use evaluate::{Differentiation, MAX_DUAL_PARAMETERS};
pub use evaluation::Evaluation;
pub use events::{RunEvent, Sink};
pub use executor::{Ask, Executor, Flight, FlightValue, Local, Progress, TaskState, fly_here};
pub use fidelity::{Fidelity, FidelityPlan};
pub use flight::{FlightId, Role};
pub use journal::Journal;
pub use optimization::Optimization;
pub use pareto::{MAX_PARETO_POINTS, Pareto, ParetoPoint, Sweep};
pub use robust::{Case, Measure, Robust, RobustReport};
pub use safety::{Limit, Margin, Safety, SafetyLimits};
pub use sweep::{Axis, Grid, SweepPoint, coarse_to_fine};

use crate::bounds::check_option;
use crate::control::{self, Form, Limits, Procedure, Schedule, Takeoff, TrainerSpec};
use crate::error::{Error, Result};
use crate::model::Aircraft;
use crate::optim::{LinearConstraint, Management, OptimError, Problem, Sense, Settings};
use crate::real::Real;
use crate::sim::{Dynamics, FlightSetup, SixDof};
use crate::vbm::FlowSettings;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// How a run is asked to end early.
#[derive(Debug, Clone, Copy)]
pub struct Cancel<'a> {
    /// Ends an optimization at its next batch of flights, keeping the best procedure found (whose flights are
    /// then flown whole), and a flight at its next step: the window's Stop.
    pub stop: &'a AtomicBool,
    /// Ends every flight at its next step, those of a stopped optimization's result too, so the run fails: a
    /// signal.
    pub abort: &'a AtomicBool,
}

/// A flag nobody raises.
static NEVER: AtomicBool = AtomicBool::new(false);

impl<'a> Cancel<'a> {
    /// A run that only the window's Stop ends.
    pub fn stop_only(stop: &'a AtomicBool) -> Cancel<'a> {
        Cancel {
            stop,
            abort: &NEVER,
        }
    }

    pub fn is_stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed) || self.is_aborted()
    }

    pub fn is_aborted(&self) -> bool {
        self.abort.load(Ordering::Relaxed)
    }
}

/// A design parameter: name, value and box.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: f64,
    pub min: f64,
    pub max: f64,
    /// Its line in the preset, for messages about its start value.
    pub line: Option<usize>,
}

/// A loaded, validated study.
#[derive(Debug, Clone)]
pub struct Study {
    pub name: String,
    /// The preset it was read from (messages about its start values name it).
    pub path: PathBuf,
    pub aircraft: Aircraft,
    pub takeoff: Takeoff,
    /// How its design parameters draw the procedure's curves: the paper's form of the takeoff, or free-form
    /// ([`Study::free_form`]).
    pub form: Form,
    /// Start values and boxes, in the form's order.
    pub parameters: Vec<Parameter>,
    pub limits: Limits,
    pub prop_pitch: Schedule,
    pub setup: FlightSetup,
    /// The equations of motion it flies (preset `[dynamics]`, option `--dynamics`); `setup` flies them.
    pub dynamics: DynamicsSettings,
    /// How a flight from the cockpit is flown (preset `[trainer]`).
    pub trainer: TrainerSpec,
    /// The 3-DOF flight's step (preset `simulation.time_step_s`) [s].
    pub simulation_time_step_s: f64,
    pub optimizer: Settings,
    /// The optimizer's iteration cap with flights in the flow solver.
    pub cfd_max_iterations: usize,
    /// How the multi-fidelity plan's corrected-BET stage spends its flights in the flow.
    pub multi: Management,
    /// The flow solver's grid and settings (preset `[flow]`), for flights with the CFD fidelity.
    pub flow: FlowSettings,
    /// The step of a flight in the flow solver [s] (preset `simulation.flow_time_step_s`, else the BET's).
    pub flow_time_step_s: f64,
    /// Flight times at which a flight in the flow solver hands out its whole flow (`RunEvent::FlowSnapshot`),
    /// increasing [s].
    pub field_times_s: Vec<f64>,
    /// The day it flies in; the aircraft's air and the setup's wind and runway are made from it
    /// (`apply_conditions`).
    pub conditions: Conditions,
    /// How the safety limits are watched and whether the optimizer must respect them.
    pub safety: Safety,
    /// The condition set a robust procedure is optimized over (preset `[robust]`); none: the study's own
    /// conditions alone.
    pub robust: Option<Robust>,
    /// The `--condition` overrides applied over the preset's conditions, in order: with `path`, how another
    /// process (a cluster's task) makes this study again.
    pub condition_overrides: Vec<(String, String)>,
    /// Where its batches of flights are flown (preset `[cluster]`).
    pub cluster: Cluster,
}

/// How far along the runway a turbulence field reaches: the longest flight at 80 m/s, at most 50 km [m].
fn turbulence_length(setup: &FlightSetup) -> f64 {
    (setup.max_time_s * 80.0).clamp(setup.target_distance_m + 200.0, 50_000.0)
}

impl Study {
    /// Makes the aircraft's air and the flight's wind and runway those of `self.conditions` (after they were
    /// set). At ISA sea level the aircraft flies in its own preset's air.
    pub fn apply_conditions(&mut self) {
        let c = &self.conditions;
        let air = if c.is_sea_level_standard() {
            self.aircraft.preset_air
        } else {
            c.air()
        };
        if air != self.aircraft.air {
            self.aircraft = self.aircraft.with_air(air);
        }
        self.setup.wind = Arc::new(c.wind(turbulence_length(&self.setup)));
        self.setup.runway = c.runway();
    }

    /// Makes the study fly `model` (the `--dynamics` option).
    pub fn set_dynamics(&mut self, model: Model) -> Result<()> {
        self.dynamics.model = model;
        self.apply_dynamics()
    }

    /// Makes `setup` fly the study's dynamics: its equations and its step. The 6-DOF model needs the aircraft's
    /// `[body]`, `[head]`, `[tail]` and `[gear.wheels]` tables.
    pub fn apply_dynamics(&mut self) -> Result<()> {
        match self.dynamics.model {
            Model::ThreeDof => {
                self.setup.dynamics = Dynamics::ThreeDof;
                self.setup.time_step_s = self.simulation_time_step_s;
            }
            Model::SixDof => {
                let model = SixDof::new(&self.aircraft, self.dynamics.pilot).map_err(|e| {
                    Error::in_file(
                        &self.path,
                        None,
                        format!("the 6-DOF model of `{}`: {e}", self.aircraft.name),
                    )
                })?;
                self.setup.dynamics = Dynamics::SixDof(Arc::new(model));
                self.setup.time_step_s = self.dynamics.time_step_s;
            }
        }
        Ok(())
    }

    /// Applies `KEY=VALUE` overrides to the conditions (the `--condition` option).
    pub fn set_conditions(&mut self, overrides: &[(String, String)]) -> Result<()> {
        for (key, value) in overrides {
            self.conditions
                .set(key, value)
                .map_err(|e| Error::input(format!("--condition {key}={value}: {e}")))?;
        }
        check_option("--condition", &self.conditions).map_err(Error::input)?;
        self.condition_overrides.extend_from_slice(overrides);
        self.apply_conditions();
        Ok(())
    }

    /// What makes a flight of this study what it is (the aircraft, the takeoff, the setup, the flow, the day,
    /// the safety limits; not the start values, the optimizer or the robust set), as a checksum: a flight flown
    /// elsewhere is known to be of this study when it tells the same.
    pub fn flight_checksum(&self) -> String {
        let flight = (
            &self.aircraft,
            &self.takeoff,
            &self.form,
            &self.prop_pitch,
            &self.setup,
            &self.flow,
            &self.conditions,
            &self.safety,
        );
        crate::checksum::fnv1a64_hex(format!("{flight:?}").as_bytes())
    }

    /// Applies `KEY=VALUE` overrides to the `[cluster]` table (the `--cluster` option).
    pub fn set_cluster(&mut self, overrides: &[(String, String)]) -> Result<()> {
        for (key, value) in overrides {
            self.cluster
                .set(key, value)
                .map_err(|e| Error::input(format!("--cluster {key}={value}: {e}")))?;
        }
        check_option("--cluster", &self.cluster).map_err(Error::input)?;
        Ok(())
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
                    let names: Vec<&str> = self.takeoff.parameter_names().to_vec();
                    Error::input(format!(
                        "--set {name}: no such parameter in {} (it has {})",
                        self.path.display(),
                        names.join(", ")
                    ))
                })?;
            let (lo, hi) = self.takeoff.span(name);
            if !(*value >= lo && *value <= hi) {
                return Err(Error::input(format!(
                    "--set {name}={value}: outside the range [{lo}, {hi}] {} a {name} can take",
                    Takeoff::unit(name)
                )));
            }
            p.value = *value;
        }
        Ok(())
    }

    pub fn procedure(&self, params: &[f64]) -> Procedure {
        self.procedure_of(params.to_vec())
    }

    /// The procedure for parameter values of any number type (dual numbers, for its derivatives).
    pub fn procedure_of<T: Real>(&self, values: Vec<T>) -> Procedure<T> {
        Procedure {
            form: self.form.clone(),
            values,
            prop_pitch: self.prop_pitch.clone(),
        }
    }

    /// The limits its flights are held to: the aircraft's envelope in the day's air and the study's settings.
    pub fn safety_limits(&self) -> SafetyLimits {
        SafetyLimits {
            envelope: self.aircraft.envelope(),
            safety: self.safety,
            six_dof: self.dynamics.model == Model::SixDof,
        }
    }

    pub fn constraints(&self) -> Vec<LinearConstraint> {
        match &self.form {
            Form::Paper(takeoff) => control::constraints(*takeoff, &self.limits),
            Form::Free(knots) => knots.rate_constraints(&self.limits),
            Form::Cockpit(_) => Vec::new(),
        }
    }

    /// Maximize H(X) over the design parameters, in their boxes, under the paper's constraints.
    pub fn problem(&self) -> Problem {
        Problem {
            names: self.parameters.iter().map(|p| p.name.clone()).collect(),
            lower: self.parameters.iter().map(|p| p.min).collect(),
            upper: self.parameters.iter().map(|p| p.max).collect(),
            constraints: self.constraints(),
            state: self.safety_limits().state_constraints(),
            sense: Sense::Maximize,
        }
    }

    /// The fewest flights in the flow the multi-fidelity plan's corrected stage can work with: the BET optimum and
    /// a difference along each parameter (the worst case's height, over a condition set, among them), then one
    /// step.
    pub fn multi_least_evaluations(&self) -> usize {
        let worst = self
            .robust
            .as_ref()
            .is_some_and(|r| r.measure == robust::Measure::Worst);
        self.parameters.len() + usize::from(worst) + 2
    }

    /// The start values must satisfy the bounds and constraints before an optimization; the error names the
    /// line of the first parameter a violated constraint concerns.
    pub fn check_start(&self) -> Result<()> {
        let violations = self.problem().violations(&self.parameter_values());
        let Some((first, _)) = violations.first() else {
            return Ok(());
        };
        let concerned = self
            .parameters
            .iter()
            .find(|p| first.contains(p.name.as_str()));
        let key = concerned.map_or("parameters".into(), |p| {
            format!("parameters.{}.start", p.name)
        });
        Err(Error::in_file(
            &self.path,
            concerned.and_then(|p| p.line),
            format!(
                "`{key}`: {}; change the start values in the preset or with --set",
                OptimError::InfeasibleStart(violations)
            ),
        ))
    }

    fn start_error(&self, e: OptimError) -> Error {
        match e {
            OptimError::StartFailed(m) => {
                Error::run(format!("the start procedure does not fly: {m}"))
            }
            other => Error::in_file(
                &self.path,
                None,
                format!("{other}; change the start values in the preset or with --set"),
            ),
        }
    }

    /// Stage `index` of `plan`'s budgets: its most iterations and its most flights (procedures flown).
    pub fn stage_budget(&self, plan: FidelityPlan, index: usize) -> (usize, usize) {
        match plan.surrogate(index) {
            // An iteration costs at least one of its flights.
            Some(_) => (self.multi.max_evaluations, self.multi.max_evaluations),
            None => {
                let fidelity = plan.stages().get(index).copied().unwrap_or_default();
                let s = self.optimizer_settings(fidelity);
                (s.max_iterations, s.max_evaluations)
            }
        }
    }

    /// The optimizer's settings for flights at `fidelity`.
    pub fn optimizer_settings(&self, fidelity: Fidelity) -> Settings {
        match fidelity {
            Fidelity::Bet => self.optimizer,
            Fidelity::Cfd => Settings {
                max_iterations: self.cfd_max_iterations,
                ..self.optimizer
            },
        }
    }
}

/// Most flight times at which the whole flow is written (each is a file of some megabytes).
pub const MAX_FIELD_TIMES: usize = 1000;

/// Flight times as a study takes them: at most `MAX_FIELD_TIMES`, finite, from 0 to `max_time`, increasing.
pub fn check_times(times: &[f64], max_time: f64) -> std::result::Result<Vec<f64>, String> {
    if times.len() > MAX_FIELD_TIMES {
        return Err(format!("{} times: at most {MAX_FIELD_TIMES}", times.len()));
    }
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
