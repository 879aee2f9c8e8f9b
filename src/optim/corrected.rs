//! Trust-region model management (Alexandrov, Dennis, Lewis & Torczon, Struct. Optim. 15, 1998): an expensive
//! objective optimized through a cheap one, corrected to match it, so that an iteration costs one expensive
//! evaluation.
//!
//! - The model of the expensive (fine) values is the cheap (coarse) values plus a quadratic correction in the
//!   scaled parameters, for the objective and each state constraint's margin. The correction interpolates the
//!   discrepancy fine - coarse at every fine point so far and is, among the quadratics that do, the least
//!   curved (the minimum Frobenius norm model of Conn, Scheinberg & Vicente, Introduction to Derivative-Free
//!   Optimization, 2009, §5.3, as in Powell's NEWUOA and Wild's POUNDERS). The coarse model brings the
//!   curvature; the fine points correct it where they show it wrong.
//! - The first fine points are the start and one step along each parameter: there the correction is the
//!   discrepancy's one-sided differences (first-order consistency, on which the method's convergence rests).
//!   The discrepancy is differenced, not the fine objective, so the coarse model's share of the curvature does
//!   not bias the slopes.
//! - An iteration optimizes the model over the feasible set within a box of radius Δ about the centre (the full
//!   quasi-Newton optimizer, on coarse evaluations that cost nothing next to a fine one) and evaluates the
//!   model's optimum in the fine objective. The step is taken when the fine ℓ1 merit improves and no state
//!   constraint is broken more than at the centre. Δ grows after a step taken that the model predicted well
//!   and shrinks when it did not (ρ = actual / predicted change); a rejected step still teaches the
//!   correction.
//! - A step whose merit bore the model out but which broke a limit is pulled back along itself to where the
//!   broken margins' chords from the centre reach their limits, and that point is tried next. The margins are
//!   minima over the flight, which an extrapolating model overrates near their limits and which lie above
//!   their chords; the flow's noise alone would otherwise put every model step on the limit's wrong side half
//!   the time.

use super::bfgs::optimize_batches;
use super::correction::{Correction, Point, Seen, difference};
use super::merit::{self, Points, WEIGHT_OVER_MULTIPLIER};
use super::space::{Space, shifted};
use super::tally::Tally;
use super::{
    Batch, Event, Gradient, OptimError, Outcome, Problem, Purpose, Settings, StateMargin,
    StopReason, Value,
};
use std::sync::atomic::{AtomicBool, Ordering};

/// The two models of one objective: the expensive one to optimize, and the cheap one that stands in for it.
#[derive(Clone, Copy)]
pub struct Models<'a> {
    pub fine: &'a Batch<'a>,
    pub coarse: &'a Batch<'a>,
}

/// How a corrected-model run spends its fine evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Management {
    /// Most fine evaluations, the start and its differences included.
    pub max_evaluations: usize,
    /// The step of the discrepancy's differences, in unit-box widths.
    pub difference_step: f64,
    /// The trust region's first radius, in unit-box widths.
    pub initial_radius: f64,
}

impl Default for Management {
    /// A fiftieth of each box for the differences, where noise and curvature balance (Moré & Wild's
    /// h = 8^¼ √(ε/|μ|)) for a flow solver's noise ε of a centimetre on a height whose discrepancy curves by
    /// μ ≈ 100 m per box² (the classic takeoff's D1 on the coarse grid); either perturbs a slope by some 0.7 m
    /// per box. The first trust region, a tenth of each box, is five such steps.
    fn default() -> Self {
        Management {
            max_evaluations: 12,
            difference_step: 0.02,
            initial_radius: 0.1,
        }
    }
}

/// The ratio of actual to predicted change below which the trust region shrinks, and above which it may grow.
const POOR_FIT: f64 = 0.25;
const GOOD_FIT: f64 = 0.75;
/// The merit's weight on each state constraint's scaled violation before any multiplier is known: the inner
/// optimizer's first price.
const FIRST_WEIGHT: f64 = 1.0;

struct Managed<'a> {
    fine: &'a Batch<'a>,
    coarse: &'a Batch<'a>,
    problem: &'a Problem,
    space: Space,
    points: Points,
    inner: &'a Settings,
    cancel: &'a AtomicBool,
    tally: Tally<'a>,
    /// The merit's weight per state constraint.
    weights: Vec<f64>,
}

/// The best fine point so far, with its fine values.
struct Centre {
    z: Vec<f64>,
    fine: Point,
}

/// The point along centre → trial where the first broken margin's chord reaches its limit (the centre's
/// violation where the centre broke it already); `None` where that is the centre itself.
fn pull_back(centre: &Centre, trial: &[f64], fine: &[f64]) -> Option<Vec<f64>> {
    let t = centre.fine[1..]
        .iter()
        .zip(&fine[1..])
        .filter(|(c, f)| **f > c.max(0.0))
        .map(|(c, f)| (c.max(0.0) - c) / (f - c))
        .fold(1.0, f64::min);
    (t > 0.0 && t < 1.0).then(|| {
        centre
            .z
            .iter()
            .zip(trial)
            .map(|(c, z)| c + t * (z - c))
            .collect()
    })
}

/// Optimizes the `fine` objective from `x0` (feasible) through the `coarse` one corrected to match it, spending
/// at most `management.max_evaluations` fine evaluations; `inner` are the settings of each model optimization.
/// `observer` hears of every fine evaluation and iteration, not of the coarse ones; setting `cancel` stops the
/// run at the next batch and returns the best point found.
pub fn optimize_corrected(
    models: Models,
    problem: &Problem,
    x0: &[f64],
    inner: &Settings,
    management: &Management,
    observer: &mut dyn FnMut(Event),
    cancel: &AtomicBool,
) -> Result<Outcome, OptimError> {
    let space = Space::new(problem)?;
    let n = space.dim();
    if x0.len() != n || x0.iter().any(|v| !v.is_finite()) {
        return Err(OptimError::Invalid(format!(
            "the start point needs {n} finite values, got {x0:?}"
        )));
    }
    if management.max_evaluations < n + 2 {
        return Err(OptimError::Invalid(format!(
            "{} fine evaluations cannot correct a model of {n} parameters and try a step: at least {}",
            management.max_evaluations,
            n + 2
        )));
    }
    // A start the iterations would take as feasible is one: an optimizer's own result, as a next run's start,
    // can lie past a bound by the scaled space's tolerance.
    let violations = problem.violations(x0);
    if !violations.is_empty() && !space.is_feasible(&space.to_z(x0)) {
        return Err(OptimError::InfeasibleStart(violations));
    }
    let run = Managed {
        fine: models.fine,
        coarse: models.coarse,
        problem,
        points: Points::new(problem),
        inner,
        cancel,
        tally: Tally::new(observer),
        weights: vec![FIRST_WEIGHT; problem.state.len()],
        space,
    };
    let z0 = run.space.to_z(x0);
    run.iterate(&z0, management)
}

impl Managed<'_> {
    fn iterate(mut self, z0: &[f64], management: &Management) -> Result<Outcome, OptimError> {
        let h = management.difference_step;
        let (mut seen, mut centre, steps) = self.first_points(z0, h)?;
        let mut correction = Correction::interpolating(&seen, &centre.z);
        let mut radius = management.initial_radius;
        let mut recorded = false;
        // A step refused for its violation alone, pulled back towards the centre.
        let mut pulled_back: Option<Vec<f64>> = None;
        let stop = loop {
            let (trial, predicted_point) = match pulled_back.take() {
                Some(z) => match self.model_at(&z, &correction) {
                    Some(point) => (z, point),
                    None => continue,
                },
                None => {
                    let model = match self.model_optimum(&centre.z, radius, &correction) {
                        Ok(model) => model,
                        Err(stop) => break stop,
                    };
                    if !recorded {
                        self.record(&centre, model.centre_stationarity);
                        recorded = true;
                    }
                    (model.z, model.point)
                }
            };
            let predicted = self.merit(&centre.fine) - self.merit(&predicted_point);
            let scale = self.merit(&centre.fine).abs().max(1.0);
            if predicted <= self.inner.objective_tolerance * scale {
                break StopReason::ObjectiveChange;
            }
            let step = difference(&trial, &centre.z).amax();
            // A shorter step's change is within what the differences resolve: noise, to the fine model. (The
            // trust region shrinks below it after steps that the fine values did not bear out.)
            if step < h / 4.0 {
                break StopReason::TrustRegion;
            }
            if self.tally.evaluations >= management.max_evaluations {
                break StopReason::MaxEvaluations;
            }
            self.tally.iteration += 1;
            let Some(found) = self.fine_values(std::slice::from_ref(&trial), Purpose::Trial) else {
                break StopReason::Cancelled;
            };
            let Some(Ok(fine)) = found.into_iter().next() else {
                // A failed evaluation: the model reached too far.
                radius = POOR_FIT * step;
                continue;
            };
            let actual = self.merit(&centre.fine) - self.merit(&fine);
            // A step is taken for a better merit, never for more violation of the state constraints: a
            // safety limit the fine model says is broken stays broken at any price of the merit's weights.
            let taken = actual > 0.0 && merit::violation(&fine) <= merit::violation(&centre.fine);
            let fit = actual / predicted;
            if fit < POOR_FIT {
                radius = POOR_FIT * step;
            } else if taken && fit > GOOD_FIT && step >= 0.99 * radius {
                // Only a step taken widens the region: one refused for its violation was not borne out.
                radius = (2.0 * radius).min(1.0);
            } else if !taken {
                // The merit bore the model out but a limit broke: back along the step to where the chords of
                // the broken margins from the centre reach their limits. A margin is a minimum over the
                // flight (of rotor speed, height, ...), so concave where its minimum moves in time: the chord
                // lies below it and the point holds, where the model, extrapolating, held the limit too far.
                // (Not when that step is too short to resolve: the model tries again.)
                pulled_back = pull_back(&centre, &trial, &fine)
                    .filter(|z| difference(z, &centre.z).amax() >= h / 4.0);
            }
            if let Some(seen_here) = self.seen(vec![trial.clone()], vec![Ok(fine.clone())]).pop() {
                seen.push(seen_here);
            }
            if taken {
                // First-order consistent at the new centre too where the budget leaves a step after its
                // differences.
                if self.tally.evaluations + z0.len() < management.max_evaluations {
                    let points = self.difference_points(&trial, h);
                    let Some(fine) = self.fine_values(&points, Purpose::Gradient) else {
                        break StopReason::Cancelled;
                    };
                    seen.extend(self.seen(points, fine));
                }
                centre = Centre { z: trial, fine };
                recorded = false;
            }
            correction = Correction::interpolating(&seen, &centre.z);
        };
        self.finish(&centre, &correction, recorded, stop, &steps)
    }

    /// The fine values at the start and its difference points, flown as one batch; returns the discrepancies
    /// seen (the start's first), the start and the difference steps in the parameters' units.
    fn first_points(
        &mut self,
        z0: &[f64],
        h: f64,
    ) -> Result<(Vec<Seen>, Centre, Vec<f64>), OptimError> {
        let mut points = vec![z0.to_vec()];
        points.extend(self.difference_points(z0, h));
        let Some(mut fine) = self.fine_values(&points, Purpose::Start) else {
            return Err(OptimError::StartFailed(
                "stopped before the start was evaluated".into(),
            ));
        };
        let around = self.seen(points.split_off(1), fine.split_off(1));
        let (fine, coarse) = match (fine.remove(0), self.coarse_values(&points).remove(0)) {
            (Ok(fine), Ok(coarse)) => (fine, coarse),
            (Err(e), _) => return Err(OptimError::StartFailed(e)),
            (_, Err(e)) => {
                return Err(OptimError::StartFailed(format!(
                    "the coarse objective fails at the start point: {e}"
                )));
            }
        };
        let mut seen = vec![Seen {
            z: z0.to_vec(),
            discrepancy: fine.iter().zip(&coarse).map(|(f, c)| f - c).collect(),
        }];
        seen.extend(around);
        let steps = self.space.width().iter().map(|w| h * w).collect();
        Ok((
            seen,
            Centre {
                z: z0.to_vec(),
                fine,
            },
            steps,
        ))
    }

    /// One step h along each parameter from z, forward unless that leaves the feasible set.
    fn difference_points(&self, z: &[f64], h: f64) -> Vec<Vec<f64>> {
        (0..z.len())
            .map(|i| {
                let forward = shifted(z, i, h);
                if self.space.is_feasible(&forward) {
                    forward
                } else {
                    shifted(z, i, -h)
                }
            })
            .collect()
    }

    /// The discrepancies at points with their fine values; a point that failed in either model is left out.
    fn seen(&self, points: Vec<Vec<f64>>, fine: Vec<Result<Point, String>>) -> Vec<Seen> {
        let coarse = self.coarse_values(&points);
        points
            .into_iter()
            .zip(fine)
            .zip(coarse)
            .filter_map(|((z, f), c)| {
                let (f, c) = (f.ok()?, c.ok()?);
                let discrepancy = f.iter().zip(&c).map(|(f, c)| f - c).collect();
                Some(Seen { z, discrepancy })
            })
            .collect()
    }

    /// Fine values of scaled points, each told to the observer; `None` where a stop came before or during the
    /// batch (its values may be cut short), a failed point's reason in its slot.
    fn fine_values(
        &mut self,
        points: &[Vec<f64>],
        purpose: Purpose,
    ) -> Option<Vec<Result<Point, String>>> {
        if self.cancel.load(Ordering::Relaxed) {
            return None;
        }
        let out = self
            .tally
            .evaluate(self.fine, &self.space, &self.points, points, purpose);
        if self.cancel.load(Ordering::Relaxed) {
            return None;
        }
        Some(out)
    }

    /// Coarse values of scaled points, in the minimized sense.
    fn coarse_values(&self, points: &[Vec<f64>]) -> Vec<Result<Point, String>> {
        let xs: Vec<Vec<f64>> = points.iter().map(|z| self.space.to_x(z)).collect();
        let mut values = (self.coarse)(&xs);
        values.resize_with(xs.len(), || Err("the batch returned no value".into()));
        values
            .into_iter()
            .map(|v| self.points.checked(v).map(|v| self.points.of(&v)))
            .collect()
    }

    /// The corrected model's values at a scaled point; `None` where the coarse model fails there.
    fn model_at(&self, z: &[f64], correction: &Correction) -> Option<Point> {
        let coarse = self.coarse_values(&[z.to_vec()]).pop()?.ok()?;
        Some(
            coarse
                .iter()
                .zip(correction.at(z))
                .map(|(a, b)| a + b)
                .collect(),
        )
    }

    /// The ℓ1 merit of a point under the run's weights.
    fn merit(&self, p: &[f64]) -> f64 {
        merit::merit(p, &self.weights)
    }

    /// The model's optimum within `radius` of `centre`; the merit's weights follow the
    /// model's multipliers there (twice each, never lowered, as Powell's rule has it).
    fn model_optimum(
        &mut self,
        centre: &[f64],
        radius: f64,
        correction: &Correction,
    ) -> Result<ModelOptimum, StopReason> {
        let x = self.space.to_x(centre);
        let widths = self.space.width();
        let mut region = self.problem.clone();
        for i in 0..x.len() {
            region.lower[i] = region.lower[i].max(x[i] - radius * widths[i]);
            region.upper[i] = region.upper[i].min(x[i] + radius * widths[i]);
        }
        let outcome = self.model_run(&region, &x, self.inner, correction, self.cancel)?;
        if !self.problem.is_feasible(&outcome.x) {
            return Err(StopReason::ModelFailed);
        }
        // Per unit of margin to per unit of scaled violation.
        for ((w, s), scale) in self
            .weights
            .iter_mut()
            .zip(&outcome.state)
            .zip(&self.points.scales)
        {
            *w = w.max(WEIGHT_OVER_MULTIPLIER * s.multiplier.abs() * scale);
        }
        let point = self.points.of(&Value {
            objective: outcome.value,
            margins: outcome.state.iter().map(|s| s.margin).collect(),
            gradient: None,
        });
        Ok(ModelOptimum {
            z: self.space.to_z(&outcome.x),
            point,
            centre_stationarity: outcome
                .iterations
                .first()
                .map_or(f64::NAN, |r| r.projected_gradient),
        })
    }

    /// The inner optimizer on the corrected model over `problem` from x.
    fn model_run(
        &self,
        problem: &Problem,
        x: &[f64],
        settings: &Settings,
        correction: &Correction,
        cancel: &AtomicBool,
    ) -> Result<Outcome, StopReason> {
        let model = |xs: &[Vec<f64>]| -> Vec<Result<Value, String>> {
            let zs: Vec<Vec<f64>> = xs.iter().map(|x| self.space.to_z(x)).collect();
            self.coarse_values(&zs)
                .into_iter()
                .zip(&zs)
                .map(|(p, z)| {
                    p.map(|p| {
                        let c = correction.at(z);
                        self.points
                            .value(&p.iter().zip(c).map(|(a, b)| a + b).collect::<Vec<_>>())
                    })
                })
                .collect()
        };
        match optimize_batches(&model, problem, x, settings, &mut |_| {}, cancel) {
            Ok(o) if o.stop == StopReason::Cancelled => Err(StopReason::Cancelled),
            Ok(o) => Ok(o),
            // The centre flew in the fine model; the cheap one fails there.
            Err(_) => Err(StopReason::ModelFailed),
        }
    }

    fn record(&mut self, centre: &Centre, stationarity: f64) {
        let value = self.points.value(&centre.fine);
        self.tally.iterated(
            self.space.to_x(&centre.z),
            value.objective,
            value.margins,
            stationarity,
        );
    }

    /// The outcome at the centre: its fine values, and the corrected model's gradient, active constraints and
    /// multipliers there (the model matches the fine values and slopes there, to its differences).
    fn finish(
        mut self,
        centre: &Centre,
        correction: &Correction,
        recorded: bool,
        stop: StopReason,
        steps: &[f64],
    ) -> Result<Outcome, OptimError> {
        let x = self.space.to_x(&centre.z);
        let report = Settings {
            max_iterations: 0,
            ..*self.inner
        };
        // Coarse evaluations only: a stop does not cut them short.
        let model = self
            .model_run(
                self.problem,
                &x,
                &report,
                correction,
                &AtomicBool::new(false),
            )
            .ok();
        let stationarity = model
            .as_ref()
            .and_then(|m| m.iterations.first())
            .map_or(f64::NAN, |r| r.projected_gradient);
        if !recorded {
            self.record(centre, stationarity);
        }
        let value = self.points.value(&centre.fine);
        let (gradient, active, state) = match model {
            Some(m) => (
                m.gradient,
                m.active,
                m.state
                    .into_iter()
                    .zip(&value.margins)
                    .map(|(s, &margin)| StateMargin { margin, ..s })
                    .collect(),
            ),
            None => (None, Vec::new(), Vec::new()),
        };
        Ok(Outcome {
            x,
            value: value.objective,
            gradient,
            active,
            state,
            iterations: self.tally.history,
            evaluations: self.tally.evaluations,
            stop,
            noise: 0.0,
            fd_steps: steps.to_vec(),
            gradient_source: Gradient::Differences,
        })
    }
}

/// The model's optimum in the trust region.
struct ModelOptimum {
    z: Vec<f64>,
    point: Point,
    /// The projected gradient's largest component at the centre.
    centre_stationarity: f64,
}
