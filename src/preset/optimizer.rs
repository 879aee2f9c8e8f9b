//! A study preset's optional `[optimizer]` table.

use super::text::PresetText;
use crate::error::Result;
use crate::optim::{FdStep, Gradient, Management, Settings};
use serde::Deserialize;

/// The preset's optional `[optimizer]` table; every key defaults to `Settings::default()`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OptimizerFile {
    max_iterations: Option<usize>,
    /// The iteration cap when the flights are flown in the flow solver (each one costs seconds, not
    /// milliseconds).
    cfd_max_iterations: Option<usize>,
    /// Most procedures flown in the flow by a multi-fidelity optimization's corrected-BET stage.
    multi_max_evaluations: Option<usize>,
    max_evaluations: Option<usize>,
    gradient_tolerance: Option<f64>,
    objective_tolerance: Option<f64>,
    line_search_budget: Option<usize>,
    line_search_batch: Option<usize>,
    /// `"auto"` (from the measured noise) or a step in the parameters' units.
    fd_step: Option<FdStepFile>,
    /// `"analytic"` (a BET flight differentiated as it is flown, where the study allows it) or
    /// `"differences"`.
    gradient: Option<String>,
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
    /// The settings, the iteration cap with the flow solver, and the multi-fidelity stage's budget in the flow.
    pub(super) fn settings(&self, text: &PresetText) -> Result<(Settings, usize, Management)> {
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
        let multi = Management {
            max_evaluations: count(
                "multi_max_evaluations",
                self.multi_max_evaluations,
                Management::default().max_evaluations,
                10_000,
            )?,
            ..Management::default()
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
            plateau: d.plateau,
            gradient: match self.gradient.as_deref() {
                None => d.gradient,
                Some("analytic") => Gradient::Analytic,
                Some("differences") => Gradient::Differences,
                Some(other) => {
                    return Err(text.error(
                        "optimizer.gradient",
                        format!("`{other}`: expected \"analytic\" or \"differences\""),
                    ));
                }
            },
        };
        Ok((settings, cfd_max_iterations, multi))
    }
}
