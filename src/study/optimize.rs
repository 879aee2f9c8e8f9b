//! The study as an optimization problem (maximize H(X) over the design parameters, within their boxes and the
//! paper's constraints), its optimizer settings from the preset, and parameter sweeps.

use super::preset::PresetText;
use super::{Evaluation, Study};
use crate::error::{Error, Result};
use crate::events::{RunEvent, Sink};
use crate::optim::{self, FdStep, OptimError, Outcome, Problem, Sense, Settings};
use rayon::prelude::*;
use serde::Deserialize;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// The preset's optional `[optimizer]` table; every key defaults to `Settings::default()`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OptimizerFile {
    max_iterations: Option<usize>,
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

impl OptimizerFile {
    pub(super) fn settings(&self, text: &PresetText) -> Result<Settings> {
        let d = Settings::default();
        let count = |key: &str, v: Option<usize>, default: usize, hi: usize| -> Result<usize> {
            let v = v.unwrap_or(default);
            text.check_range(&format!("optimizer.{key}"), v as f64, 1.0, hi as f64, "")?;
            Ok(v)
        };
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
        Ok(Settings {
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
        })
    }
}

/// A finished optimization: the optimizer's outcome and the full flights of the start and the optimum.
#[derive(Debug, Clone)]
pub struct Optimization {
    pub outcome: Outcome,
    pub initial: Evaluation,
    pub optimized: Evaluation,
    pub wall_time_s: f64,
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

    /// H(X) of the procedure for `params`, the flight stopping at the target distance.
    pub fn objective(&self, params: &[f64]) -> Result<f64> {
        let run = crate::sim::Scenario {
            after_target_s: None,
            ..self.sim.clone()
        };
        self.evaluate_with(params, &run).map(|e| e.objective_m)
    }

    /// Optimizes the procedure from the study's start values. `sink` hears of every evaluation and iteration,
    /// then of the initial and the optimized flights; `cancel` stops the run at the next batch, keeping the best
    /// procedure found.
    pub fn optimize(&self, sink: &mut dyn Sink, cancel: &AtomicBool) -> Result<Optimization> {
        let started = Instant::now();
        let start = self.parameter_values();
        let objective = |x: &[f64]| self.objective(x).map_err(|e| e.to_string());
        let outcome = optim::optimize(
            &objective,
            &self.problem(),
            &start,
            &self.optimizer,
            &mut |e| sink.event(&RunEvent::Optimizer(e)),
            cancel,
        )
        .map_err(|e| self.start_error(e))?;
        // The two flights of the result are flown whole, even after a stop.
        let fly_whole = AtomicBool::new(false);
        let initial = self.fly("initial", &start, sink, &fly_whole)?;
        let optimized = self.fly("optimized", &outcome.x, sink, &fly_whole)?;
        let optimization = Optimization {
            outcome,
            initial,
            optimized,
            wall_time_s: started.elapsed().as_secs_f64(),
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
                let objective = self.objective(&params).map_err(|e| e.to_string());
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
