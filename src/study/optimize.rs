//! The study as an optimization problem (maximize H(X) over the design parameters, within their boxes and the
//! paper's constraints), its optimizer settings from the preset, and parameter sweeps.

use super::preset::PresetText;
use super::{Evaluation, Fidelity, Study};
use crate::error::{Error, Result};
use crate::events::{RunEvent, Sink};
use crate::optim::{self, FdStep, OptimError, Outcome, Problem, Sense, Settings};
use rayon::prelude::*;
use serde::Deserialize;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// The preset's optional `[optimizer]` table; every key defaults to `Settings::default()`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OptimizerFile {
    max_iterations: Option<usize>,
    /// The iteration cap when the flights are flown in the flow solver (each one costs seconds, not
    /// milliseconds).
    cfd_max_iterations: Option<usize>,
    max_evaluations: Option<usize>,
    gradient_tolerance: Option<f64>,
    objective_tolerance: Option<f64>,
    line_search_budget: Option<usize>,
    line_search_batch: Option<usize>,
    /// `"auto"` (from the measured noise) or a step in the parameters' units.
    fd_step: Option<FdStepFile>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum FdStepFile {
    Name(String),
    Value(f64),
}

/// Iterations of an optimization with the flow solver when the preset does not say.
const CFD_MAX_ITERATIONS: usize = 4;

impl OptimizerFile {
    /// The settings, and the iteration cap with the flow solver.
    pub(super) fn settings(&self, text: &PresetText) -> Result<(Settings, usize)> {
        let d = Settings::default();
        let count = |key: &str, v: Option<usize>, default: usize, hi: usize| -> Result<usize> {
            let v = v.unwrap_or(default);
            text.check_range(&format!("optimizer.{key}"), v as f64, 1.0, hi as f64, "")?;
            Ok(v)
        };
        let cfd_max_iterations = count(
            "cfd_max_iterations",
            self.cfd_max_iterations,
            CFD_MAX_ITERATIONS,
            10_000,
        )?;
        let tolerance = |key: &str, v: Option<f64>, default: f64| -> Result<f64> {
            let v = v.unwrap_or(default);
            text.check_range(&format!("optimizer.{key}"), v, 0.0, 1.0, "")?;
            Ok(v)
        };
        let fd_step = match &self.fd_step {
            None => d.fd_step,
            Some(FdStepFile::Name(s)) if s == "auto" => FdStep::Auto,
            Some(FdStepFile::Name(s)) => {
                return Err(text.error(
                    "optimizer.fd_step",
                    format!("`{s}`: expected \"auto\" or a step size"),
                ));
            }
            Some(FdStepFile::Value(h)) => {
                text.check_range("optimizer.fd_step", *h, 1e-12, 1.0, "")?;
                FdStep::Fixed(*h)
            }
        };
        let settings = Settings {
            max_iterations: count(
                "max_iterations",
                self.max_iterations,
                d.max_iterations,
                10_000,
            )?,
            max_evaluations: count(
                "max_evaluations",
                self.max_evaluations,
                d.max_evaluations,
                1_000_000,
            )?,
            gradient_tolerance: tolerance(
                "gradient_tolerance",
                self.gradient_tolerance,
                d.gradient_tolerance,
            )?,
            objective_tolerance: tolerance(
                "objective_tolerance",
                self.objective_tolerance,
                d.objective_tolerance,
            )?,
            line_search_budget: count(
                "line_search_budget",
                self.line_search_budget,
                d.line_search_budget,
                100,
            )?,
            line_search_batch: count(
                "line_search_batch",
                self.line_search_batch,
                d.line_search_batch,
                64,
            )?,
            fd_step,
        };
        Ok((settings, cfd_max_iterations))
    }
}

/// The fidelities an optimization runs with, in turn, each from the optimum of the one before.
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
pub enum FidelityPlan {
    /// The BET model only.
    #[default]
    Bet,
    /// The flow solver only, from the preset's start procedure.
    Cfd,
    /// Multi-fidelity: the BET model to its optimum, then the flow solver from there.
    Multi,
}

impl FidelityPlan {
    pub fn stages(self) -> &'static [Fidelity] {
        match self {
            FidelityPlan::Bet => &[Fidelity::Bet],
            FidelityPlan::Cfd => &[Fidelity::Cfd],
            FidelityPlan::Multi => &[Fidelity::Bet, Fidelity::Cfd],
        }
    }

    /// The fidelity of the result (and of a single flight flown with this plan).
    pub fn last(self) -> Fidelity {
        *self.stages().last().expect("a plan has a stage")
    }

    /// How the window names it.
    pub fn name(self) -> &'static str {
        match self {
            FidelityPlan::Bet => "BET",
            FidelityPlan::Cfd => "CFD",
            FidelityPlan::Multi => "BET then CFD",
        }
    }

    /// How the command line and the files name it.
    pub fn key(self) -> &'static str {
        match self {
            FidelityPlan::Bet => "bet",
            FidelityPlan::Cfd => "cfd",
            FidelityPlan::Multi => "multi",
        }
    }
}

/// A finished optimization at one fidelity: the optimizer's outcome and the full flights, at that fidelity, of
/// the study's start procedure and of the optimum.
#[derive(Debug, Clone)]
pub struct Optimization {
    pub fidelity: Fidelity,
    pub outcome: Outcome,
    pub initial: Evaluation,
    pub optimized: Evaluation,
    pub wall_time_s: f64,
    /// In a multi-fidelity study, the optimization this one continued from (its optimum was this one's start).
    pub previous: Option<Box<Optimization>>,
}

impl Optimization {
    /// The stages in the order they ran, this one last.
    pub fn stages(&self) -> Vec<&Optimization> {
        let mut stages = self.previous.as_ref().map_or(Vec::new(), |p| p.stages());
        stages.push(self);
        stages
    }

    /// Simulations over all the stages.
    pub fn evaluations_total(&self) -> usize {
        self.stages().iter().map(|s| s.outcome.evaluations).sum()
    }
}

/// The name of a stage's flight `name` ("initial", "optimized"): an earlier stage's carries its fidelity
/// ("optimized_bet"), so that its flights and files stand apart from the result's.
pub fn stage_flight_name(name: &str, fidelity: Fidelity, earlier: bool) -> String {
    if earlier {
        format!("{name}_{}", fidelity.key())
    } else {
        name.to_string()
    }
}

/// One swept parameter and its values.
#[derive(Debug, Clone)]
pub struct Axis {
    pub name: String,
    pub values: Vec<f64>,
}

/// One point of a sweep.
#[derive(Debug, Clone)]
pub struct SweepPoint {
    pub params: Vec<f64>,
    /// H at the target distance, or why the flight failed.
    pub objective: std::result::Result<f64, String>,
    pub feasible: bool,
}

impl Study {
    /// Maximize H(X) over the design parameters, in their boxes, under the paper's constraints.
    pub fn problem(&self) -> Problem {
        Problem {
            names: self.parameters.iter().map(|p| p.name.clone()).collect(),
            lower: self.parameters.iter().map(|p| p.min).collect(),
            upper: self.parameters.iter().map(|p| p.max).collect(),
            constraints: self.constraints(),
            sense: Sense::Maximize,
        }
    }

    /// The start values must satisfy the bounds and constraints before an optimization.
    pub fn check_start(&self) -> Result<()> {
        let violations = self.problem().violations(&self.parameter_values());
        if violations.is_empty() {
            Ok(())
        } else {
            Err(self.start_error(OptimError::InfeasibleStart(violations)))
        }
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

    /// Optimizes the procedure with each fidelity of `plan` in turn: the first from the study's start values,
    /// each next one from the optimum before it. `sink` hears when each stage starts, of every evaluation and
    /// iteration, then of each stage's initial and optimized flights and its end; `cancel` stops the run at the
    /// next batch of flights (a flight in the flow solver at its next step), keeping the best procedure found,
    /// and skips the stages still to come.
    pub fn optimize(
        &self,
        plan: FidelityPlan,
        sink: &mut dyn Sink,
        cancel: &AtomicBool,
    ) -> Result<Optimization> {
        let stages = plan.stages();
        let mut done: Option<Optimization> = None;
        for (index, &fidelity) in stages.iter().enumerate() {
            if done.is_some() && cancel.load(Ordering::Relaxed) {
                break;
            }
            sink.event(&RunEvent::StageStarted {
                fidelity,
                index,
                count: stages.len(),
            });
            let start = done
                .as_ref()
                .map_or_else(|| self.parameter_values(), |d| d.outcome.x.clone());
            let earlier = index + 1 < stages.len();
            let mut stage = match self.optimize_from(&start, fidelity, earlier, sink, cancel) {
                Ok(stage) => stage,
                // Stopped before this stage's start was flown: the result is the stage before.
                Err(_) if done.is_some() && cancel.load(Ordering::Relaxed) => break,
                Err(e) => return Err(e),
            };
            stage.previous = done.map(Box::new);
            done = Some(stage);
        }
        Ok(done.expect("a plan has a stage"))
    }

    /// One stage: optimizes from `start` with flights at `fidelity`; its two flights are named by
    /// `stage_flight_name`, `earlier` when a stage comes after it.
    fn optimize_from(
        &self,
        start: &[f64],
        fidelity: Fidelity,
        earlier: bool,
        sink: &mut dyn Sink,
        cancel: &AtomicBool,
    ) -> Result<Optimization> {
        let started = Instant::now();
        // Flights in the flow solver take seconds: a stop ends them at their next step, and the optimizer
        // drops the batch they were in.
        let stop = (fidelity == Fidelity::Cfd).then_some(cancel);
        let objective = |x: &[f64]| self.objective(x, fidelity, stop).map_err(|e| e.to_string());
        let outcome = optim::optimize(
            &objective,
            &self.problem(),
            start,
            &self.optimizer_settings(fidelity),
            &mut |e| sink.event(&RunEvent::Optimizer(e)),
            cancel,
        )
        .map_err(|e| match e {
            OptimError::StartFailed(_) if cancel.load(Ordering::Relaxed) => {
                Error::run("the optimization was stopped before its start point was flown")
            }
            e => self.start_error(e),
        })?;
        // The two flights of the result are flown whole, even after a stop.
        let fly_whole = AtomicBool::new(false);
        let initial = self.fly(
            &stage_flight_name("initial", fidelity, earlier),
            &self.parameter_values(),
            fidelity,
            sink,
            &fly_whole,
        )?;
        let optimized = self.fly(
            &stage_flight_name("optimized", fidelity, earlier),
            &outcome.x,
            fidelity,
            sink,
            &fly_whole,
        )?;
        let optimization = Optimization {
            fidelity,
            outcome,
            initial,
            optimized,
            wall_time_s: started.elapsed().as_secs_f64(),
            previous: None,
        };
        sink.event(&RunEvent::OptimizationFinished {
            optimization: &optimization,
        });
        Ok(optimization)
    }

    /// H(X) over the grid of `axes` (the first axis varies slowest), the other parameters at their start values;
    /// flights run in parallel, `on_point` is called as each one finishes.
    pub fn sweep(&self, axes: &[Axis], on_point: &(dyn Fn() + Sync)) -> Result<Vec<SweepPoint>> {
        let index: Vec<usize> = axes
            .iter()
            .map(|a| {
                self.parameters
                    .iter()
                    .position(|p| p.name == a.name)
                    .ok_or_else(|| {
                        Error::input(format!(
                            "--param {}: no such parameter in {} (it has {})",
                            a.name,
                            self.path.display(),
                            self.scenario.parameter_names().join(", ")
                        ))
                    })
            })
            .collect::<Result<_>>()?;
        let total: usize = axes.iter().map(|a| a.values.len()).product();
        let base = self.parameter_values();
        let problem = self.problem();
        let points = (0..total)
            .into_par_iter()
            .map(|k| {
                let mut params = base.clone();
                let mut rest = k;
                for (a, &i) in axes.iter().zip(&index).rev() {
                    params[i] = a.values[rest % a.values.len()];
                    rest /= a.values.len();
                }
                let objective = self
                    .objective(&params, Fidelity::Bet, None)
                    .map_err(|e| e.to_string());
                on_point();
                SweepPoint {
                    feasible: problem.is_feasible(&params),
                    params,
                    objective,
                }
            })
            .collect();
        Ok(points)
    }
}
