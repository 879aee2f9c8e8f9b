//! The study as an optimization problem: maximize H(X) over the design parameters, within their boxes and the
//! paper's constraints, with each fidelity of a plan in turn.

use super::events::{RunEvent, Sink};
use super::executor::{Ask, Executor, Flight, FlightValue, Local, Progress};
use super::fidelity::{Fidelity, FidelityPlan};
use super::flight::{FlightId, Role};
use super::journal::Journal;
use super::optimization::Optimization;
use super::pareto::Trade;
use super::robust::RobustProblem;
use super::{Cancel, Study};
use crate::error::{Error, Result};
use crate::optim::{self, Gradient, OptimError};
use std::cell::RefCell;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

impl Study {
    /// Optimizes the procedure with each fidelity of `plan` in turn: the first from the study's start values,
    /// each next one from the optimum before it. `sink` hears when each stage starts, of every evaluation and
    /// iteration, then of each stage's initial and optimized flights and its end. `cancel.stop` ends the run at
    /// the next batch of flights (a flight in the flow solver at its next step), keeping the best procedure
    /// found, and skips the stages still to come; `cancel.abort` also ends the flights of the result.
    pub fn optimize(
        &self,
        plan: FidelityPlan,
        sink: &mut dyn Sink,
        cancel: Cancel,
    ) -> Result<Optimization> {
        self.optimize_on(plan, sink, cancel, None, &Local)
    }

    /// `optimize` with its batches of flights flown by `executor`, recalling from `journal` the flights an
    /// earlier run of the same study finished and keeping there the flights this one finishes.
    pub fn optimize_on(
        &self,
        plan: FidelityPlan,
        sink: &mut dyn Sink,
        cancel: Cancel,
        journal: Option<&dyn Journal>,
        executor: &dyn Executor,
    ) -> Result<Optimization> {
        let stages = plan.stages();
        let mut done: Option<Optimization> = None;
        for (index, &fidelity) in stages.iter().enumerate() {
            if done.is_some() && cancel.is_stopped() {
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
            let journal = journal.map(|j| (j, index));
            let how = StageOf {
                fidelity,
                surrogate: plan.surrogate(index),
                earlier,
                trade: None,
            };
            let mut stage = match self.optimize_from(&start, how, sink, cancel, journal, executor) {
                Ok(stage) => stage,
                // Stopped before this stage's start was flown: the result is the stage before.
                Err(_) if done.is_some() && cancel.is_stopped() && !cancel.is_aborted() => break,
                Err(e) => return Err(e),
            };
            stage.previous = done.map(Box::new);
            done = Some(stage);
        }
        done.ok_or_else(|| Error::run("the plan has no stage"))
    }

    /// One stage: optimizes from `start` as `how` says; `journal` with this stage's index.
    pub(super) fn optimize_from(
        &self,
        start: &[f64],
        how: StageOf,
        sink: &mut dyn Sink,
        cancel: Cancel,
        journal: Option<(&dyn Journal, usize)>,
        executor: &dyn Executor,
    ) -> Result<Optimization> {
        let StageOf {
            fidelity,
            surrogate,
            earlier,
            trade,
        } = how;
        let in_force = self.safety_limits().in_force();
        let started = Instant::now();
        // A stop ends the flights under way at their next step (in the flow solver they take minutes, on a
        // cluster they may wait in its queue), and the optimizer drops the batch they were in.
        let stop = Some(cancel.stop);
        let robust = match &self.robust {
            Some(r) => Some(RobustProblem::new(self, r, fidelity, stop, executor)?),
            None => None,
        };
        let (problem, x0) = match &robust {
            Some(r) => (
                r.problem(self.problem()),
                r.start(start)?
                    .map_err(|e| Error::run(format!("the start procedure does not fly: {e}")))?,
            ),
            None => (self.problem(), start.to_vec()),
        };
        let ask = self.ask_of_optimizer(fidelity, robust.is_some() || surrogate.is_some());
        let sink = RefCell::new(sink);
        // The executor's own failure ends the run: later batches fly nothing.
        let failure: RefCell<Option<Error>> = RefCell::new(None);
        let batch = |xs: &[Vec<f64>]| -> Vec<FlightValue> {
            let recalled: Vec<Option<FlightValue>> = xs
                .iter()
                .map(|x| journal.and_then(|(j, stage)| j.recall(stage, x)))
                .collect();
            let todo: Vec<usize> = (0..xs.len()).filter(|&i| recalled[i].is_none()).collect();
            let points: Vec<Vec<f64>> = todo.iter().map(|&i| xs[i].clone()).collect();
            // A flight a stop cut short is no value of its point.
            let keep = |x: &[f64], value: &FlightValue| {
                if let Some((j, stage)) = journal
                    && !cancel.is_stopped()
                {
                    j.record(stage, x, value);
                }
            };
            let flown = match &*failure.borrow() {
                Some(e) => Err(Error::run(e.to_string())),
                None if points.is_empty() => Ok(Vec::new()),
                None => {
                    let mut progress = |p: Progress| match p {
                        Progress::States(states) => {
                            sink.borrow_mut().event(&RunEvent::Tasks { states })
                        }
                        // Each flight into the journal as it lands, so a killed run keeps it.
                        Progress::Finished { slot, value } if robust.is_none() => {
                            keep(&points[slot], value)
                        }
                        Progress::Finished { .. } => {}
                    };
                    self.values(
                        robust.as_ref(),
                        executor,
                        &points,
                        (fidelity, ask),
                        stop,
                        &mut progress,
                    )
                }
            };
            let flown = match flown {
                Ok(values) => {
                    if robust.is_some() {
                        for (x, v) in points.iter().zip(&values) {
                            keep(x, v);
                        }
                    }
                    values
                }
                Err(e) => {
                    let message = e.to_string();
                    failure.borrow_mut().get_or_insert(e);
                    vec![Err(message); points.len()]
                }
            };
            let mut flown = flown.into_iter();
            recalled
                .into_iter()
                .map(|r| {
                    let value = r
                        .unwrap_or_else(|| flown.next().unwrap_or_else(|| Err("not flown".into())));
                    match trade {
                        Some(t) => value.map(|v| t.apply(&in_force, v)),
                        None => value,
                    }
                })
                .collect()
        };
        let mut observer = |e: optim::Event| sink.borrow_mut().event(&RunEvent::Optimizer(e));
        let optimized = match surrogate {
            Some(cheap) => {
                // The surrogate's flights take milliseconds: here, never on a cluster, nor in the journal.
                let local = Local;
                let robust = match &self.robust {
                    Some(r) => Some(RobustProblem::new(self, r, cheap, stop, &local)?),
                    None => None,
                };
                let coarse = |xs: &[Vec<f64>]| -> Vec<FlightValue> {
                    self.values(
                        robust.as_ref(),
                        &local,
                        xs,
                        (cheap, Ask::Value),
                        stop,
                        &mut |_| {},
                    )
                    .unwrap_or_else(|e| vec![Err(e.to_string()); xs.len()])
                };
                let models = optim::Models {
                    fine: &batch,
                    coarse: &coarse,
                };
                optim::optimize_corrected(
                    models,
                    &problem,
                    &x0,
                    &self.optimizer_settings(cheap),
                    &self.multi,
                    &mut observer,
                    cancel.stop,
                )
            }
            None => optim::optimize_batches(
                &batch,
                &problem,
                &x0,
                &self.optimizer_settings(fidelity),
                &mut observer,
                cancel.stop,
            ),
        };
        if let Some(e) = failure.into_inner() {
            return Err(e);
        }
        let sink = sink.into_inner();
        let mut outcome = optimized.map_err(|e| match e {
            OptimError::StartFailed(_) if cancel.is_stopped() => {
                Error::run("the optimization was stopped before its start point was flown")
            }
            e => self.start_error(e),
        })?;
        let report = match &robust {
            Some(r) => {
                r.strip(&mut outcome);
                let report = r
                    .report(&self.parameter_values(), &outcome.x)
                    .map_err(Error::run)?;
                // The measure as flown, not the worst-case height the optimizer carried (met to its
                // tolerance).
                outcome.value = report.optimized_m;
                Some(report)
            }
            None => None,
        };
        // The two flights of the result are flown whole, even after a stop (not after an abort).
        let initial = self.fly(
            FlightId::in_stage(Role::Initial, fidelity, earlier),
            &self.parameter_values(),
            fidelity,
            sink,
            cancel.abort,
        )?;
        let optimized = self.fly(
            FlightId::in_stage(Role::Optimized, fidelity, earlier),
            &outcome.x,
            fidelity,
            sink,
            cancel.abort,
        )?;
        let optimization = Optimization {
            fidelity,
            outcome,
            initial,
            optimized,
            wall_time_s: started.elapsed().as_secs_f64(),
            surrogate,
            previous: None,
            robust: report,
        };
        sink.event(&RunEvent::OptimizationFinished {
            optimization: &optimization,
        });
        Ok(optimization)
    }
}

impl Study {
    /// What the optimizer's flights at `fidelity` are asked for: with their gradients where the settings take
    /// them and the flights can carry them (the BET model, the study's own flights rather than a condition
    /// set's or a corrected model's).
    fn ask_of_optimizer(&self, fidelity: Fidelity, composite: bool) -> Ask {
        let analytic = self.optimizer.gradient == Gradient::Analytic
            && fidelity == Fidelity::Bet
            && !composite;
        if analytic { Ask::Gradient } else { Ask::Value }
    }

    /// The values of procedures at a fidelity, as asked: each over the condition set's cases where `robust` is
    /// given (it flies them on its own executor), else one flight each on `executor`.
    fn values(
        &self,
        robust: Option<&RobustProblem>,
        executor: &dyn Executor,
        points: &[Vec<f64>],
        (fidelity, ask): (Fidelity, Ask),
        stop: Option<&AtomicBool>,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Vec<FlightValue>> {
        match robust {
            Some(r) => r.values(points, progress),
            None => executor.fly(&Flight::each(self, points), fidelity, ask, stop, progress),
        }
    }
}

/// How a stage optimizes: its flights' fidelity, the cheaper fidelity that stands in for them corrected (if
/// any), whether a stage comes after it (its flights are then named for its fidelity), and what a Pareto
/// front's point asks of a margin (its flights' values traded before the optimizer sees them; the flights of
/// the result keep their own).
#[derive(Debug, Clone, Copy)]
pub(super) struct StageOf {
    pub fidelity: Fidelity,
    pub surrogate: Option<Fidelity>,
    pub earlier: bool,
    pub trade: Option<Trade>,
}
