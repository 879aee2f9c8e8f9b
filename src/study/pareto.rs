//! The trade of H(X) against one safety margin: the Pareto front, by the ε-constraint method. Its ends are the
//! study's optimum (the margin it happens to keep) and the safest procedure the optimizer finds that still
//! climbs through X at a tenth of the optimum's height (the largest margin with H(X) held there: a procedure
//! that never takes off keeps every rotor-speed margin and teaches nothing, and one that just leaves the ground
//! at X sits on the kink of H(X) at liftoff, where the optimizer's linear models fail); between them each point maximizes H(X) with the margin held at a level
//! evenly spaced between the ends. The points are solved from the safe end down, each from the point before
//! it, which already holds the looser level: every optimization starts feasible.

use super::events::Sink;
use super::fidelity::Fidelity;
use super::optimization::Optimization;
use super::optimize::StageOf;
use super::safety::{HOLD_TOLERANCE, Limit};
use super::{Cancel, Evaluation, Study};
use crate::error::{Error, Result};
use crate::optim::Value;

/// Most passes that solve the beaten points of a front again from the points that beat them.
const REPAIR_PASSES: usize = 3;

/// Most points a front is drawn with.
pub const MAX_PARETO_POINTS: usize = 200;

/// What an optimization asks of one limit's margin besides holding it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Trade {
    /// Hold the margin of the limit at least at this level (in the limit's unit).
    AtLeast(Limit, f64),
    /// Maximize the margin of the limit in place of H(X), holding H(X) at least at this height [m] in the
    /// margin's place (the margin cannot fall from a start that holds it: it is what is maximized).
    Maximize(Limit, f64),
}

/// The safest end of a front climbs through X at least at this share of the optimum's height.
pub const SAFEST_HEIGHT_SHARE: f64 = 0.1;

impl Trade {
    /// The value the optimizer sees in place of a flight's whose margins are those of `in_force`, in order.
    pub fn apply(self, in_force: &[Limit], mut value: Value) -> Value {
        let (Trade::AtLeast(limit, _) | Trade::Maximize(limit, _)) = self;
        let Some(i) = in_force.iter().position(|&l| l == limit) else {
            return value;
        };
        match self {
            Trade::AtLeast(_, level) => value.margins[i] -= level,
            // H(X) in the margin's units, so that the optimizer weighs a millimetre under the ground as it would
            // the limit's own smallest violation.
            Trade::Maximize(limit, floor) => {
                // A height at X weighs as the touchdown's margin, a wheel height, does.
                let in_units = limit.scale() / Limit::Touchdown.scale();
                let height = value.objective;
                value.objective = value.margins[i];
                value.margins[i] = (height - floor) * in_units;
                if let Some(g) = value.gradient.as_mut() {
                    g.swap(0, 1 + i);
                    g[1 + i].iter_mut().for_each(|d| *d *= in_units);
                }
            }
        }
        value
    }
}

/// One point of a front: the procedure, flown in the study's own limits, and how its optimization ended.
#[derive(Debug, Clone)]
pub struct ParetoPoint {
    /// The margin the point was held to (none: the study's optimum, or the safest end, which maximized it).
    pub required_margin: Option<f64>,
    pub evaluation: Evaluation,
    /// The traded limit's margin in that flight.
    pub margin: f64,
    /// The traded quantity's worst value in that flight (the lowest rotor speed, the ground run...).
    pub worst: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub stop: &'static str,
    /// Which sweep's solution it is (none at the ends).
    pub sweep: Option<Sweep>,
    /// Another point keeps as much margin or more and flies higher at X (the optimizer's local optimum was not
    /// the front's).
    pub dominated: bool,
}

/// The sweep a point between a front's ends was solved in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// Down from the safe end.
    FromSafeEnd,
    /// Up from the optimum.
    FromOptimum,
    /// Again from a point that beat it.
    FromBetterPoint,
}

impl Sweep {
    pub fn key(self) -> &'static str {
        match self {
            Sweep::FromSafeEnd => "safe_end",
            Sweep::FromOptimum => "optimum",
            Sweep::FromBetterPoint => "better_point",
        }
    }
}

/// A front: its points from the study's optimum to the safest procedure, the margin rising.
#[derive(Debug, Clone)]
pub struct Pareto {
    pub limit: Limit,
    /// The runway available the ground run was traded against, where the study had none (the optimum's own
    /// ground run, so that the front's margins are the metres saved).
    pub ground_run_reference_m: Option<f64>,
    pub points: Vec<ParetoPoint>,
    /// The flights it took, over all its optimizations (each point's own are its `evaluations`).
    pub flights: usize,
}

impl Study {
    /// The limits a front can trade H(X) against in this study: those in force, and the ground run.
    pub fn tradable_limits(&self) -> Vec<Limit> {
        let mut limits = self.safety_limits().in_force();
        if !limits.contains(&Limit::GroundRun) {
            limits.push(Limit::GroundRun);
        }
        limits
    }

    /// A front of `count` points against `limit` can be drawn in this study: the limits enforced, the limit
    /// one of [`Study::tradable_limits`].
    pub fn check_trade(&self, limit: Limit, count: usize) -> Result<()> {
        if !(2..=MAX_PARETO_POINTS).contains(&count) {
            return Err(Error::input(format!(
                "--points {count}: a front takes 2 to {MAX_PARETO_POINTS} points"
            )));
        }
        if !self.safety.enforce {
            return Err(Error::in_file(
                &self.path,
                None,
                "`safety.enforce` is false: a front holds a margin, so the limits must be enforced",
            ));
        }
        let tradable = self.tradable_limits();
        if !tradable.contains(&limit) {
            let keys: Vec<&str> = tradable.iter().map(|l| l.key()).collect();
            return Err(Error::input(format!(
                "--pareto {}: not a limit of this study (in {} DOF: {})",
                limit.key(),
                if self.safety_limits().six_dof { 6 } else { 3 },
                keys.join(", ")
            )));
        }
        Ok(())
    }

    /// The Pareto front of H(X) against `limit`'s margin on `count` points, from the study's `optimum` (the
    /// parameters its own optimization reached), with the BET model on this machine's cores; `progress` hears
    /// how many of the front's optimizations are done, of how many.
    pub fn pareto(
        &self,
        limit: Limit,
        count: usize,
        optimum: &[f64],
        sink: &mut dyn Sink,
        cancel: Cancel,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<Pareto> {
        self.check_trade(limit, count)?;
        let mut study = self.clone();
        let mut reference = None;
        if limit == Limit::GroundRun && study.safety.max_ground_run_m.is_none() {
            let run = self
                .evaluate(optimum)?
                .trajectory
                .liftoff
                .map(|c| c.x)
                .ok_or_else(|| {
                    Error::run("the optimum does not lift off: no ground run to trade")
                })?;
            study.safety.max_ground_run_m = Some(run);
            reference = Some(run);
        }
        let point = |required: Option<f64>, e: &Evaluation, o: Option<&Optimization>| {
            let m =
                e.margins.iter().find(|m| m.limit == limit).ok_or_else(|| {
                    Error::run(format!("no {} margin in the flight", limit.key()))
                })?;
            Ok::<_, Error>(ParetoPoint {
                required_margin: required,
                evaluation: e.clone(),
                margin: m.margin,
                worst: m.worst,
                iterations: o.map_or(0, |o| o.outcome.iterations.len().saturating_sub(1)),
                evaluations: o.map_or(0, |o| o.outcome.evaluations),
                stop: o.map_or("the study's optimum", |o| o.outcome.stop.describe()),
                sweep: None,
                dominated: false,
            })
        };
        // Every flight of every optimization the front ran, the flights of their results too.
        let flights = std::cell::Cell::new(0);
        let solve = |trade: Trade, from: &[f64], sink: &mut dyn Sink| {
            let how = StageOf {
                fidelity: Fidelity::Bet,
                surrogate: None,
                earlier: false,
                trade: Some(trade),
            };
            let o = study.optimize_from(from, how, sink, cancel, None, &super::Local)?;
            flights.set(flights.get() + o.outcome.evaluations + 2);
            Ok::<_, Error>(o)
        };
        // The safest end, then each level between the ends from both sides.
        let solves = 1 + 2 * (count - 2);
        let first = point(None, &study.evaluate(optimum)?, None)?;
        let broken: Vec<&str> = first
            .evaluation
            .margins
            .iter()
            .filter(|m| !m.holds())
            .map(|m| m.limit.key())
            .collect();
        if !broken.is_empty() {
            return Err(Error::run(format!(
                "the optimum breaks {}: a front starts from a procedure that holds every limit",
                broken.join(", ")
            )));
        }
        let floor = SAFEST_HEIGHT_SHARE * first.evaluation.objective_m;
        let safest = solve(Trade::Maximize(limit, floor), optimum, sink)?;
        let last = point(None, &safest.optimized, Some(&safest))?;
        progress(1, solves);
        let (low, high) = (first.margin, last.margin);
        if high - low <= HOLD_TOLERANCE * limit.scale() {
            return Err(Error::run(format!(
                "no trade: the optimum keeps a {} margin of {low:.4} {} and the safest procedure found {high:.4}",
                limit.key(),
                limit.unit()
            )));
        }
        let levels: Vec<f64> = (1..count - 1)
            .map(|k| low + (high - low) * k as f64 / (count - 1) as f64)
            .collect();
        let mut solved = 1;
        let mut sweep = |side: Sweep, start: &[f64], levels: &mut dyn Iterator<Item = f64>| {
            let mut from = start.to_vec();
            let mut found = Vec::new();
            for level in levels {
                let o = solve(Trade::AtLeast(limit, level), &from, sink)?;
                from = o.optimized.params.clone();
                let mut p = point(Some(level), &o.optimized, Some(&o))?;
                p.sweep = Some(side);
                found.push(p);
                solved += 1;
                progress(solved, solves);
            }
            Ok::<_, Error>(found)
        };
        let mut down = sweep(
            Sweep::FromSafeEnd,
            &safest.optimized.params,
            &mut levels.iter().rev().copied(),
        )?;
        down.reverse();
        let up = sweep(Sweep::FromOptimum, optimum, &mut levels.iter().copied())?;
        let tolerance = HOLD_TOLERANCE * limit.scale();
        let rank = |p: &ParetoPoint| {
            let holds =
                p.evaluation.safe() && p.margin >= p.required_margin.unwrap_or(0.0) - tolerance;
            (holds, p.evaluation.objective_m)
        };
        let better = |a: &ParetoPoint, b: &ParetoPoint| {
            let (ra, rb) = (rank(a), rank(b));
            (ra.0 && !rb.0) || (ra.0 == rb.0 && ra.1 > rb.1)
        };
        let mut points = vec![first];
        points.extend(
            down.into_iter()
                .zip(up)
                .map(|(d, u)| if better(&u, &d) { u } else { d }),
        );
        points.push(last);
        // Each pass may lift a point that then beats its neighbours.
        for _ in 0..REPAIR_PASSES {
            let mut improved = false;
            for i in 1..count - 1 {
                let Some(j) = beater(&points, i, limit) else {
                    continue;
                };
                let level = levels[i - 1];
                let o = solve(
                    Trade::AtLeast(limit, level),
                    &points[j].evaluation.params,
                    sink,
                )?;
                let mut again = point(Some(level), &o.optimized, Some(&o))?;
                again.sweep = Some(Sweep::FromBetterPoint);
                let mut start = points[j].clone();
                start.required_margin = Some(level);
                start.sweep = Some(Sweep::FromBetterPoint);
                start.stop = "kept the point that beat it: the optimizer from there ended lower";
                (start.iterations, start.evaluations) = (again.iterations, again.evaluations);
                let found = if better(&start, &again) { start } else { again };
                if better(&found, &points[i]) {
                    points[i] = found;
                    improved = true;
                }
            }
            if !improved {
                break;
            }
        }
        mark_dominated(&mut points, limit);
        Ok(Pareto {
            limit,
            ground_run_reference_m: reference,
            points,
            flights: flights.get(),
        })
    }
}

/// The safe point that beats point `i` by most: as much margin or more (to the limit's tolerance) and more than
/// a millimetre higher at X, the highest of those.
fn beater(points: &[ParetoPoint], i: usize, limit: Limit) -> Option<usize> {
    let tolerance = HOLD_TOLERANCE * limit.scale();
    let (m, h) = (points[i].margin, points[i].evaluation.objective_m);
    (0..points.len())
        .filter(|&j| {
            let q = &points[j];
            q.evaluation.safe() && q.margin >= m - tolerance && q.evaluation.objective_m > h + 1e-3
        })
        .max_by(|&a, &b| {
            let height = |k: usize| points[k].evaluation.objective_m;
            height(a).total_cmp(&height(b))
        })
}

/// Marks each point that another safe point beats.
fn mark_dominated(points: &mut [ParetoPoint], limit: Limit) {
    for i in 0..points.len() {
        points[i].dominated = beater(points, i, limit).is_some();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value() -> Value {
        Value {
            objective: 5.0,
            margins: vec![20.0, 0.3],
            gradient: Some(vec![vec![1.0, 2.0], vec![3.0, 4.0], vec![5.0, 6.0]]),
        }
    }

    #[test]
    fn a_required_level_shifts_its_margin_only_and_a_maximized_margin_becomes_the_objective() {
        let in_force = [Limit::RotorFloor, Limit::Touchdown];
        let held = Trade::AtLeast(Limit::Touchdown, 0.5).apply(&in_force, value());
        assert_eq!(held.objective, 5.0);
        assert_eq!(held.margins, vec![20.0, 0.3 - 0.5]);
        assert_eq!(held.gradient, value().gradient);
        // The rotor floor's scale is 10 rpm, the height's 0.1 m: a metre is 100 rpm.
        let safest = Trade::Maximize(Limit::RotorFloor, 1.0).apply(&in_force, value());
        assert_eq!(safest.objective, 20.0);
        assert_eq!(safest.margins, vec![400.0, 0.3]);
        let g = safest.gradient.unwrap();
        assert_eq!(g, vec![vec![3.0, 4.0], vec![100.0, 200.0], vec![5.0, 6.0]]);
        // A limit not in force leaves the value alone.
        assert_eq!(
            Trade::Maximize(Limit::Bank, 0.0).apply(&in_force, value()),
            value()
        );
    }
}
