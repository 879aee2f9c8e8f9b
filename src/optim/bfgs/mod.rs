//! The quasi-Newton iteration: noise-aware finite-difference gradients, a damped BFGS model of the Hessian (of
//! the Lagrangian, with state constraints), the model's exact minimizer over the feasible set as the search
//! direction, and a batched backtracking line search on the merit. This file holds the iteration itself; how
//! points are evaluated ([`evaluate`]), differenced ([`differences`]) and searched along ([`line_search`]) are
//! its parts, on the same state.

mod differences;
mod evaluate;
mod line_search;

use super::Batch;
use super::merit::{self, Linearized, Points};
use super::space::Space;
use super::tally::Tally;
use super::{
    ActiveConstraint, Event, FdStep, Gradient, OptimError, Outcome, Problem, Purpose, Settings,
    StateMargin, StopReason, Value,
};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::convert::Infallible;
use std::sync::atomic::AtomicBool;

/// The elastic slacks' price at the start (objective units per unit of scaled violation); it grows tenfold
/// whenever a step's subproblem leaves most of the violation at that price.
const FIRST_PRICE: f64 = 1.0;
/// Most tenfold raises of the price in one step.
const PRICE_RAISES: usize = 3;
/// The fraction of the violation a step may leave to its linearization, and the round-off below which any is
/// left (scaled units).
const UNMET_FRACTION: f64 = 0.1;
const UNMET_FLOOR: f64 = 1e-12;
/// Scaled margin within which a state constraint counts as active at the optimum (a hundredth of its scale).
const ACTIVE_STATE: f64 = 1e-2;
/// Scaled violation above which the limits count as broken: a carried gradient's failed search there is no
/// plateau (the same hundredth of a scale).
const BROKEN: f64 = ACTIVE_STATE;

/// The current iterate, with what is known about it.
#[derive(Clone)]
struct Iterate {
    z: Vec<f64>,
    /// The minimized value (the objective, or its negative when maximizing), then the state constraints'
    /// violations ([`merit`]).
    p: Vec<f64>,
    /// The gradient of each entry of `p`.
    grads: Option<Vec<Vec<f64>>>,
    /// Which side (±1) each gradient component was differenced on.
    sides: Vec<f64>,
    /// Whether `grads` are the ones its value carried (no differences, nothing to refine).
    carried: bool,
    noise: f64,
    /// The difference steps, NaN until the noise is measured (never, where every value carries its gradient).
    steps: Vec<f64>,
}

impl Iterate {
    fn f(&self) -> f64 {
        self.p[0]
    }

    /// Every state constraint holds, to the hundredth of its scale that counts as holding.
    fn holds(&self) -> bool {
        self.p[1..].iter().all(|&c| c <= BROKEN)
    }
}

/// Why a search phase stopped early.
type Phase<T> = Result<T, StopReason>;

struct Search<'a> {
    objective: &'a Batch<'a>,
    space: Space,
    points: Points,
    /// The elastic slacks' price in the step's subproblem, and the merit's weights ([`merit`]).
    price: f64,
    weights: Vec<f64>,
    /// The point at the whole step of the line search under way, for its second-order correction.
    full_step: Option<Vec<f64>>,
    settings: &'a Settings,
    /// Whether the gradients the values carry are taken (the settings ask for them, and no search along them
    /// has failed where the limits were broken).
    carried_gradients: bool,
    cancel: &'a AtomicBool,
    tally: Tally<'a>,
    /// The best iterate where every state constraint held: what a run that ends where one is broken hands back.
    best_holding: Option<Iterate>,
}

/// Optimizes `objective` from `x0` (which must be feasible), its batches of points evaluated in parallel on
/// rayon's pool; `observer` hears of every evaluation and iteration; setting `cancel` stops the run at the next
/// batch and returns what it found.
pub fn optimize<F, V>(
    objective: &F,
    problem: &Problem,
    x0: &[f64],
    settings: &Settings,
    observer: &mut dyn FnMut(Event),
    cancel: &AtomicBool,
) -> Result<Outcome, OptimError>
where
    F: Fn(&[f64]) -> Result<V, String> + Sync,
    V: Into<Value>,
{
    let batch = |xs: &[Vec<f64>]| -> Vec<Result<Value, String>> {
        xs.par_iter()
            .map(|x| objective(x).map(Into::into))
            .collect()
    };
    optimize_batches(&batch, problem, x0, settings, observer, cancel)
}

/// `optimize` with the caller evaluating each batch of points: where they are flown (this process's threads,
/// the tasks of a cluster job) is its business, as long as each value lands in its point's slot.
pub fn optimize_batches(
    objective: &Batch,
    problem: &Problem,
    x0: &[f64],
    settings: &Settings,
    observer: &mut dyn FnMut(Event),
    cancel: &AtomicBool,
) -> Result<Outcome, OptimError> {
    let space = Space::new(problem)?;
    if x0.len() != space.dim() || x0.iter().any(|v| !v.is_finite()) {
        return Err(OptimError::Invalid(format!(
            "the start point needs {} finite values, got {x0:?}",
            space.dim()
        )));
    }
    if let Some(c) = problem
        .state
        .iter()
        .find(|c| !(c.scale > 0.0 && c.scale.is_finite()))
    {
        return Err(OptimError::Invalid(format!(
            "state constraint {}: its scale must be positive, got {}",
            c.name, c.scale
        )));
    }
    // A start the iterations would take as feasible is one: an optimizer's own result, as a next run's start,
    // can lie past a bound by the scaled space's tolerance.
    let violations = problem.violations(x0);
    if !violations.is_empty() && !space.is_feasible(&space.to_z(x0)) {
        return Err(OptimError::InfeasibleStart(violations));
    }
    let z0 = space.to_z(x0);
    let mut search = Search {
        objective,
        space,
        points: Points::new(problem),
        price: FIRST_PRICE,
        weights: vec![0.0; problem.state.len()],
        full_step: None,
        settings,
        carried_gradients: settings.gradient == Gradient::Analytic,
        cancel,
        tally: Tally::new(observer),
        best_holding: None,
    };
    let p0 = search
        .evaluate_now(std::slice::from_ref(&z0), Purpose::Start)
        .remove(0)
        .map_err(OptimError::StartFailed)?;
    let n = search.space.dim();
    let mut it = Iterate {
        z: z0,
        p: p0,
        grads: None,
        sides: vec![1.0; n],
        carried: false,
        noise: 0.0,
        steps: vec![f64::NAN; n],
    };
    let stop = match search.iterate(&mut it) {
        Ok(never) => match never {},
        Err(stop) => stop,
    };
    if search.tally.history.is_empty() {
        search.record_iteration(&it);
    }
    // A merit search may end a little outside a limit it follows (a corner its linearization does not see past):
    // the safe procedure it passed is the answer then.
    if !it.holds()
        && let Some(best) = search.best_holding.take()
    {
        it = best;
    }
    if !matches!(
        stop,
        StopReason::Cancelled | StopReason::MaxEvaluations | StopReason::GradientFailed
    ) && !it.carried
    {
        search.refine_gradient(&mut it);
    }
    let names = problem.state.iter().map(|c| c.name.clone()).collect();
    Ok(search.outcome(it, stop, names))
}

impl Search<'_> {
    /// The state constraints' linearization at `p` with gradients `grads`, at the current penalty.
    fn linearized<'p>(&self, p: &'p [f64], grads: &'p [Vec<f64>]) -> Linearized<'p> {
        Linearized::at(p, grads, self.price)
    }

    /// The search direction: the model's minimizer over the polytope and the linearized state constraints,
    /// the slacks' price raised while the subproblem leaves most of their violation; the merit's weights follow
    /// its multipliers.
    fn direction(
        &mut self,
        model: &DMatrix<f64>,
        it: &Iterate,
        grads: &[Vec<f64>],
    ) -> (DVector<f64>, Vec<f64>) {
        let rows = self.space.rows();
        let mut raises = 0;
        loop {
            let solution =
                self.space
                    .model_step(model, &grads[0], &it.z, &self.linearized(&it.p, grads));
            let unmet: f64 = self
                .linearized(&it.p, grads)
                .after(&solution.step)
                .iter()
                .sum();
            // The step must remove most of the violation the linearization sees (a steering rule: Byrd,
            // Nocedal & Waltz 2008), or the penalty is too cheap for it to try.
            if unmet <= UNMET_FRACTION * merit::violation(&it.p) + UNMET_FLOOR
                || raises == PRICE_RAISES
            {
                let multipliers = solution.multipliers[rows..].to_vec();
                merit::follow(&mut self.weights, &multipliers);
                return (solution.step, multipliers);
            }
            self.price *= 10.0;
            raises += 1;
        }
    }

    /// The gradients at the iterate: those its value carried where the settings take them, else
    /// finite differences (the noise measured first, the first time they are needed).
    fn gradients_at(&mut self, it: &mut Iterate) -> Phase<Vec<Vec<f64>>> {
        if self.carried_gradients
            && let Some(g) = self.tally.gradient_at(&it.z)
        {
            it.carried = true;
            it.sides = vec![1.0; it.z.len()];
            return Ok(g);
        }
        if it.steps.iter().any(|h| h.is_nan()) {
            let (noise, steps) = self.difference_steps(&it.z, it.f())?;
            it.noise = it.noise.max(noise);
            it.steps = steps;
        }
        it.carried = false;
        let g;
        (g, it.sides) = self.gradient(&it.z, &it.p, &it.steps)?;
        Ok(g)
    }

    /// The iteration proper; it only ever ends with a stop reason, `it` holding the best iterate.
    fn iterate(&mut self, it: &mut Iterate) -> Phase<Infallible> {
        let start = it.p.clone();
        let mut g = self.gradients_at(it)?;
        it.grads = Some(g.clone());
        let mut pg = self.record_iteration(it);
        let mut hessian: Option<DMatrix<f64>> = None;
        let mut remeasured_at = None;
        loop {
            if pg <= self.settings.gradient_tolerance {
                return Err(StopReason::ProjectedGradient);
            }
            if self.tally.iteration >= self.settings.max_iterations {
                return Err(StopReason::MaxIterations);
            }
            self.tally.iteration += 1;
            let model = hessian
                .clone()
                .unwrap_or_else(|| first_model(&g[0], self.space.width(), self.space.is_boxed()));
            let (d, multipliers) = self.direction(&model, it, &g);
            let slope = merit::predicted_change(&it.p, &g, &d, &self.weights);
            // Along carried gradients, once there is a curvature model, the model's own gain for the whole step
            // is what is left to find: at the plateau there is nothing to search for (a line search there spends
            // its whole budget failing).
            if it.carried
                && let Some(h) = &hessian
            {
                let gain = -(slope + 0.5 * d.dot(&(h * &d)));
                let gained =
                    merit::merit(&start, &self.weights) - merit::merit(&it.p, &self.weights);
                if gain <= self.settings.plateau * gained {
                    return Err(StopReason::ObjectiveChange);
                }
            }
            let accepted = if slope < 0.0 {
                self.line_search(it, &d, slope, &model, &g)?
            } else {
                None
            };
            let Some((z1, p1)) = accepted else {
                // Before giving up: the curvature model may have gone stale (retry from steepest descent), then
                // the noise may be larger here than where it was measured (measure it again, with new steps).
                // A gradient the value carried is neither stale nor noisy: where the limits hold, the search
                // failing along it is the plateau, where what is left to gain is below what its small error can
                // point to. Where they are broken it is no optimum but a corner the exact derivative does not
                // see past (a margin whose worst point is a touchdown): the run goes on with differences, whose
                // step, sized by the noise, spans it.
                self.tally.iteration -= 1;
                if it.carried {
                    if merit::violation(&it.p) <= BROKEN {
                        return Err(StopReason::LineSearch);
                    }
                    self.carried_gradients = false;
                    hessian = None;
                    g = self.gradients_at(it)?;
                    it.grads = Some(g.clone());
                    pg = self.stationarity(&it.p, &g, &it.z);
                    continue;
                }
                if hessian.take().is_some() {
                    continue;
                }
                if self.settings.fd_step == FdStep::Auto
                    && remeasured_at != Some(self.tally.iteration)
                {
                    remeasured_at = Some(self.tally.iteration);
                    let (noise, steps) = self.difference_steps(&it.z, it.f())?;
                    it.noise = it.noise.max(noise);
                    it.steps = steps;
                    (g, it.sides) = self.gradient(&it.z, &it.p, &it.steps)?;
                    it.grads = Some(g.clone());
                    pg = self.stationarity(&it.p, &g, &it.z);
                    continue;
                }
                return Err(StopReason::LineSearch);
            };
            let (before, after) = (
                merit::merit(&it.p, &self.weights),
                merit::merit(&p1, &self.weights),
            );
            let decrease = before - after;
            let s: Vec<f64> = z1.iter().zip(&it.z).map(|(a, b)| a - b).collect();
            it.z = z1;
            it.p = p1;
            it.grads = None;
            let g1 = self.gradients_at(it)?;
            let y: Vec<f64> = merit::lagrangian_gradient(&g1, &multipliers)
                .iter()
                .zip(merit::lagrangian_gradient(&g, &multipliers))
                .map(|(a, b)| a - b)
                .collect();
            hessian = Some(damped_bfgs(hessian, &s, &y));
            g = g1;
            it.grads = Some(g.clone());
            pg = self.record_iteration(it);
            let scale = after.abs().max(before.abs()).max(1.0);
            // With carried gradients there is no measured noise to judge a gain by: the plateau is an iteration
            // that gains less than a millionth of what the run has gained.
            let gained = merit::merit(&start, &self.weights) - after;
            if decrease <= self.settings.objective_tolerance * scale
                || decrease <= it.noise
                || (it.carried && decrease <= self.settings.plateau * gained)
            {
                return Err(StopReason::ObjectiveChange);
            }
        }
    }

    /// The largest component of the projected-gradient step at z: zero at a first-order point.
    fn stationarity(&self, p: &[f64], grads: &[Vec<f64>], z: &[f64]) -> f64 {
        self.space
            .projected_gradient(&grads[0], z, &self.linearized(p, grads))
            .step
            .amax()
    }

    /// Records the iterate as the end of the current iteration; returns its projected-gradient norm.
    fn record_iteration(&mut self, it: &Iterate) -> f64 {
        if it.holds() && self.best_holding.as_ref().is_none_or(|b| it.f() < b.f()) {
            self.best_holding = Some(it.clone());
        }
        let pg = it
            .grads
            .as_ref()
            .map_or(f64::NAN, |g| self.stationarity(&it.p, g, &it.z));
        self.tally.iterated(
            self.space.to_x(&it.z),
            self.points.sign * it.f(),
            self.points.margins(&it.p),
            pg,
        );
        pg
    }

    fn outcome(self, it: Iterate, stop: StopReason, names: Vec<String>) -> Outcome {
        let width = self.space.width();
        let margins = self.points.margins(&it.p);
        let (gradient, active, multipliers) = match &it.grads {
            Some(g) => {
                // The multipliers of the constraints that hold with equality: a state constraint that is
                // inactive here is left out of the projection.
                let mut p = it.p.clone();
                for c in &mut p[1..] {
                    if *c < -ACTIVE_STATE {
                        *c = f64::NEG_INFINITY;
                    }
                }
                let projection =
                    self.space
                        .projected_gradient(&g[0], &it.z, &self.linearized(&p, g));
                let active = self
                    .space
                    .active(&it.z, &projection)
                    .into_iter()
                    .map(|(name, multiplier)| ActiveConstraint { name, multiplier })
                    .collect();
                let gradient = g[0]
                    .iter()
                    .zip(width)
                    .map(|(g, w)| self.points.sign * g / w)
                    .collect();
                // Per unit of scaled violation to per unit of margin.
                let multipliers = projection.multipliers[self.space.rows()..]
                    .iter()
                    .zip(&self.points.scales)
                    .map(|(l, s)| l / s)
                    .collect();
                (Some(gradient), active, multipliers)
            }
            None => (None, Vec::new(), vec![0.0; margins.len()]),
        };
        let state = names
            .into_iter()
            .zip(margins)
            .zip(multipliers)
            .map(|((name, margin), multiplier)| StateMargin {
                name,
                margin,
                multiplier,
            })
            .collect();
        Outcome {
            x: self.space.to_x(&it.z),
            value: self.points.sign * it.f(),
            gradient,
            active,
            state,
            iterations: self.tally.history,
            evaluations: self.tally.evaluations,
            stop,
            noise: it.noise,
            fd_steps: if it.steps.iter().any(|h| h.is_nan()) {
                Vec::new()
            } else {
                it.steps.iter().zip(width).map(|(h, w)| h * w).collect()
            },
            gradient_source: if it.carried {
                Gradient::Analytic
            } else {
                Gradient::Differences
            },
        }
    }
}

/// The curvature model before any step, as L-BFGS-B starts (Byrd, Lu, Nocedal & Zhu 1995, and its code): the
/// identity in the caller's units, so the first step is the projected -g when every parameter is bounded, and a
/// step of unit length along -g otherwise. (In scaled coordinates z = x / w the identity is diag(w²).)
fn first_model(g: &[f64], width: &[f64], boxed: bool) -> DMatrix<f64> {
    let unit_length = if boxed {
        1.0
    } else {
        g.iter()
            .zip(width)
            .map(|(g, w)| (g / w).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    DMatrix::from_diagonal(&DVector::from_iterator(
        width.len(),
        width.iter().map(|w| unit_length * w * w),
    ))
}

/// BFGS update of the Hessian model with Powell's damping, so that it stays positive definite whatever the
/// line search returns. The first update starts from the Shanno-Phua scaled identity (yᵀy / sᵀy) I.
fn damped_bfgs(model: Option<DMatrix<f64>>, s: &[f64], y: &[f64]) -> DMatrix<f64> {
    let n = s.len();
    let s = DVector::from_column_slice(s);
    let y = DVector::from_column_slice(y);
    let sy = s.dot(&y);
    let b = model.unwrap_or_else(|| {
        let scale = if sy > 0.0 { y.dot(&y) / sy } else { 1.0 };
        DMatrix::identity(n, n) * scale
    });
    let bs = &b * &s;
    let sbs = s.dot(&bs);
    if sbs.is_nan() || sbs <= 0.0 {
        return b;
    }
    let theta = if sy >= 0.2 * sbs {
        1.0
    } else {
        0.8 * sbs / (sbs - sy)
    };
    let r = theta * &y + (1.0 - theta) * &bs;
    let sr = s.dot(&r);
    &b - (&bs * bs.transpose()) / sbs + (&r * r.transpose()) / sr
}
