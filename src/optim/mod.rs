//! Quasi-Newton optimization of an expensive, slightly noisy objective of a few bounded parameters, under linear
//! inequality constraints (the paper's box-constrained BFGS, generalized to its rate constraints) and under
//! constraints known only by evaluating (a flight's safety margins).
//!
//! - Parameters are scaled to the unit box, so seconds and degrees weigh alike.
//! - Each step solves the quasi-Newton model exactly over the feasible polytope (bounds and a·x ≤ b rows, see
//!   [`qp`]); every trial point of the line search then lies inside it. Nothing is clipped behind the objective's
//!   back: the objective only ever sees feasible iterates.
//! - Gradients are one-sided differences, N evaluations run in parallel, with the step chosen from the noise level
//!   measured at the start point ([`noise`]); the line search tries a fixed batch of step lengths at once.
//! - A constraint known only by evaluating comes with each value, as a margin (≥ 0 holds); its gradient comes from
//!   the same difference points as the objective's, so it costs no extra evaluation. Each step's subproblem holds
//!   it linearized, relaxed elastically where the linearization cannot be met, and the line search weighs the
//!   objective against the violation by an exact ℓ1 penalty ([`merit`]): sequential quadratic programming.
//! - Every decision depends on values only, and batches are evaluated into ordered slots, so the result is
//!   bit-for-bit the same whatever the number of threads.
//! - Where a cheap model of the objective is at hand, [`optimize_corrected`] spends one expensive evaluation per
//!   iteration on it: the cheap model, corrected to match, optimized in a trust region by the iteration above.

mod bfgs;
mod corrected;
mod correction;
mod merit;
pub mod noise;
mod qp;
mod space;
mod tally;

pub use bfgs::{optimize, optimize_batches};
pub use corrected::{Management, Models, optimize_corrected};

/// Evaluates a batch of points at once, each value in its point's slot.
pub type Batch<'a> = dyn Fn(&[Vec<f64>]) -> Vec<Result<Value, String>> + 'a;

use serde::Serialize;

/// A linear inequality a · x ≤ b on the parameter vector, with what it means.
#[derive(Debug, Clone, Serialize)]
pub struct LinearConstraint {
    pub name: String,
    pub coefficients: Vec<f64>,
    pub bound: f64,
}

impl LinearConstraint {
    /// a · x - b: negative or zero when the constraint holds.
    pub fn slack(&self, x: &[f64]) -> f64 {
        self.coefficients
            .iter()
            .zip(x)
            .map(|(a, x)| a * x)
            .sum::<f64>()
            - self.bound
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Sense {
    Minimize,
    Maximize,
}

/// A constraint that only an evaluation can tell: its margin(x) ≥ 0, in the caller's units.
#[derive(Debug, Clone, Serialize)]
pub struct StateConstraint {
    pub name: String,
    /// A margin of this size counts as one unit against the objective's change over a parameter's box: the
    /// smallest violation that matters (10 rpm, 0.1 m).
    pub scale: f64,
}

/// One evaluation: the objective and the margins of the problem's state constraints, in their order.
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    pub objective: f64,
    pub margins: Vec<f64>,
    /// Where the objective computes them alongside its value: the gradients of the objective and of each
    /// margin, in that order, per unit of each parameter. With [`Gradient::Analytic`] they stand in for finite
    /// differences.
    pub gradient: Option<Vec<Vec<f64>>>,
}

impl From<f64> for Value {
    fn from(objective: f64) -> Value {
        Value {
            objective,
            margins: Vec::new(),
            gradient: None,
        }
    }
}

/// Where the iteration's gradients come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Gradient {
    /// The gradient a value carries, where it carries one (a flight differentiated as it is flown, forward
    /// mode); finite differences where it does not.
    Analytic,
    /// Always finite differences (the paper's method).
    Differences,
}

/// What to optimize over: named parameters with bounds (infinite for none), linear constraints and state
/// constraints.
#[derive(Debug, Clone)]
pub struct Problem {
    pub names: Vec<String>,
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    pub constraints: Vec<LinearConstraint>,
    pub state: Vec<StateConstraint>,
    pub sense: Sense,
}

impl Problem {
    /// Every bound and constraint as a row a · x ≤ b, bounds first (named like `D1 >= 1`).
    pub fn rows(&self) -> Vec<LinearConstraint> {
        let n = self.names.len();
        let unit = |i: usize, s: f64| {
            let mut a = vec![0.0; n];
            a[i] = s;
            a
        };
        let mut rows = Vec::new();
        for (i, name) in self.names.iter().enumerate() {
            let (lo, hi) = (self.lower[i], self.upper[i]);
            if lo.is_finite() {
                rows.push(LinearConstraint {
                    name: format!("{name} >= {lo}"),
                    coefficients: unit(i, -1.0),
                    bound: -lo,
                });
            }
            if hi.is_finite() {
                rows.push(LinearConstraint {
                    name: format!("{name} <= {hi}"),
                    coefficients: unit(i, 1.0),
                    bound: hi,
                });
            }
        }
        rows.extend(self.constraints.iter().cloned());
        rows
    }

    /// The bounds and constraints that x violates (by more than [`FEASIBLE_SLACK`]), with the amount.
    pub fn violations(&self, x: &[f64]) -> Vec<(String, f64)> {
        self.rows()
            .into_iter()
            .map(|r| {
                let by = r.slack(x);
                (r.name, by)
            })
            .filter(|(_, by)| by.is_nan() || *by > FEASIBLE_SLACK)
            .collect()
    }

    pub fn is_feasible(&self, x: &[f64]) -> bool {
        self.violations(x).is_empty()
    }
}

/// How far past a bound or a linear constraint a point may lie and still satisfy it (round-off).
pub const FEASIBLE_SLACK: f64 = 1e-12;

/// The forward-difference step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FdStep {
    /// Chosen per parameter from the noise and curvature measured at the start point (Moré & Wild).
    Auto,
    /// The same step for every parameter, in the parameters' own units.
    Fixed(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub max_iterations: usize,
    pub max_evaluations: usize,
    /// Stop when the projected gradient's largest component is below this, in objective units per unit-box
    /// width of a parameter (the parameter's own unit where it is unbounded).
    pub gradient_tolerance: f64,
    /// Stop when an iteration improves the objective by less than this, relative to max(|f|, 1), or by less
    /// than the measured noise level.
    pub objective_tolerance: f64,
    /// Most evaluations one line search may spend.
    pub line_search_budget: usize,
    /// Step lengths tried at once (in parallel) by the line search.
    pub line_search_batch: usize,
    pub fd_step: FdStep,
    pub gradient: Gradient,
    /// Along carried gradients (no noise to judge a gain by), an iteration that gains less than this fraction
    /// of the run's gain so far ends it, and so does a curvature model that predicts less for the next step:
    /// right where the model has learnt the curvature (a few parameters), early where it has not (a free
    /// form's many).
    pub plateau: f64,
}

impl Default for Settings {
    /// The tolerances of scipy's L-BFGS-B (pgtol 1e-5, factr 1e7 · machine epsilon) and the paper's line-search
    /// budget of about eight simulations.
    fn default() -> Self {
        Settings {
            max_iterations: 100,
            max_evaluations: 2000,
            gradient_tolerance: 1e-5,
            objective_tolerance: 1e7 * f64::EPSILON,
            line_search_budget: 8,
            line_search_batch: 2,
            fd_step: FdStep::Auto,
            gradient: Gradient::Analytic,
            plateau: 1e-6,
        }
    }
}

/// Why the optimizer stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The projected gradient is below the tolerance: a stationary point of the feasible set.
    ProjectedGradient,
    /// The last iteration improved the objective by less than the tolerance or the noise (or, along carried
    /// gradients, the curvature model predicts less than that for the next step).
    ObjectiveChange,
    /// No step along the quasi-Newton direction improved the objective within the line-search budget, even after
    /// restarting the curvature model and measuring the noise again: progress is limited by noise or a kink.
    LineSearch,
    /// A finite-difference point failed on both sides of the iterate.
    GradientFailed,
    /// The corrected model's next step, or its trust region, is shorter than a quarter of its difference step:
    /// a change it cannot tell from noise ([`optimize_corrected`]).
    TrustRegion,
    /// The optimization of the corrected cheap model fails from the centre, where the expensive model flew, or
    /// leaves the feasible set ([`optimize_corrected`]).
    ModelFailed,
    MaxIterations,
    MaxEvaluations,
    Cancelled,
}

impl StopReason {
    pub fn describe(self) -> &'static str {
        match self {
            StopReason::ProjectedGradient => "projected gradient below tolerance",
            StopReason::ObjectiveChange => "objective change below tolerance or noise level",
            StopReason::LineSearch => {
                "no improvement along the search direction within the line-search budget"
            }
            StopReason::GradientFailed => {
                "a finite-difference evaluation failed on both sides of the iterate"
            }
            StopReason::TrustRegion => {
                "the corrected model has no step longer than its differences resolve"
            }
            StopReason::ModelFailed => {
                "the corrected cheap model could not be optimized from the best point"
            }
            StopReason::MaxIterations => "iteration limit reached",
            StopReason::MaxEvaluations => "evaluation limit reached",
            StopReason::Cancelled => "cancelled",
        }
    }
}

/// What an evaluation was for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Purpose {
    Start,
    Noise,
    Gradient,
    LineSearch,
    /// A trust region's trial step ([`optimize_corrected`]).
    Trial,
}

/// One objective evaluation, in the caller's sense and units.
#[derive(Debug, Clone)]
pub struct EvaluationRecord {
    /// 0-based, in evaluation order.
    pub index: usize,
    /// The iteration it belongs to (0: the start point).
    pub iteration: usize,
    pub purpose: Purpose,
    pub x: Vec<f64>,
    /// Whether x satisfies the bounds and constraints (iterates and line-search points always do; a difference
    /// point may step past a bound only where neither side of the iterate is feasible).
    pub feasible: bool,
    /// The objective, or why the point was rejected (an error or a non-finite value).
    pub value: Result<f64, String>,
    /// The state constraints' margins (empty where the point was rejected).
    pub margins: Vec<f64>,
}

/// The iterate after an iteration (iteration 0: the start point).
#[derive(Debug, Clone, Serialize)]
pub struct IterationRecord {
    pub iteration: usize,
    pub x: Vec<f64>,
    pub value: f64,
    /// Evaluations spent so far.
    pub evaluations: usize,
    /// Largest component of the projected gradient (scaled units); with state constraints, of the step towards
    /// a first-order point of the linearized problem.
    pub projected_gradient: f64,
    /// The state constraints' margins there.
    pub margins: Vec<f64>,
}

/// What an observer sees, as it happens.
#[derive(Debug, Clone, Copy)]
pub enum Event<'a> {
    Evaluation(&'a EvaluationRecord),
    Iteration(&'a IterationRecord),
}

/// A constraint that holds with equality at the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct ActiveConstraint {
    pub name: String,
    /// Improvement of the objective per unit relaxation of the bound b (the Lagrange multiplier).
    pub multiplier: f64,
}

/// A state constraint at the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct StateMargin {
    pub name: String,
    /// Its margin (≥ 0 holds), in the caller's units.
    pub margin: f64,
    /// Improvement of the objective per unit of margin given up (the Lagrange multiplier; zero where the
    /// constraint is not active).
    pub multiplier: f64,
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub x: Vec<f64>,
    pub value: f64,
    /// The finite-difference gradient at `x` (central where both sides are feasible), per unit of each parameter
    /// (`None` if the run stopped before it could be measured there).
    pub gradient: Option<Vec<f64>>,
    pub active: Vec<ActiveConstraint>,
    /// Every state constraint at `x`, in the problem's order.
    pub state: Vec<StateMargin>,
    pub iterations: Vec<IterationRecord>,
    pub evaluations: usize,
    pub stop: StopReason,
    /// Noise level of the objective: the largest measured, at the start and wherever the line search stalled
    /// (zero when the step was fixed).
    pub noise: f64,
    /// Forward-difference step per parameter, in the parameters' units (none where no difference was taken).
    pub fd_steps: Vec<f64>,
    /// Where the final gradient came from.
    pub gradient_source: Gradient,
}

/// A problem that cannot be started.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimError {
    #[error("{0}")]
    Invalid(String),
    #[error("the start point violates {}", describe_violations(.0))]
    InfeasibleStart(Vec<(String, f64)>),
    #[error("the objective fails at the start point: {0}")]
    StartFailed(String),
}

fn describe_violations(v: &[(String, f64)]) -> String {
    v.iter()
        .map(|(name, by)| format!("{name} (by {by:.4})"))
        .collect::<Vec<_>>()
        .join(", ")
}
