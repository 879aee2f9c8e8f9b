//! Evaluating points: the objective and the state constraints' margins of scaled points, a batch at a time into
//! ordered slots, each told to the observer; the budget and the cancellation checked between batches.
use super::{Phase, Search};
use crate::optim::{Purpose, StopReason};
use std::sync::atomic::Ordering;

impl Search<'_> {
    /// Evaluates scaled points in parallel into ordered slots; values are points in the minimized sense
    /// ([`merit`]).
    pub(super) fn evaluate_now(
        &mut self,
        points: &[Vec<f64>],
        purpose: Purpose,
    ) -> Vec<Result<Vec<f64>, String>> {
        self.tally
            .evaluate(self.objective, &self.space, &self.points, points, purpose)
    }

    /// Like `evaluate_now`, between the cancellation checks and after the budget check; a rejected point is
    /// `None`.
    pub(super) fn evaluate(
        &mut self,
        points: &[Vec<f64>],
        purpose: Purpose,
    ) -> Phase<Vec<Option<Vec<f64>>>> {
        if self.cancel.load(Ordering::Relaxed) {
            return Err(StopReason::Cancelled);
        }
        if self.tally.evaluations + points.len() > self.settings.max_evaluations {
            return Err(StopReason::MaxEvaluations);
        }
        let values = self.evaluate_now(points, purpose);
        // A stop asked for during the batch may have cut its flights short: their values say nothing.
        if self.cancel.load(Ordering::Relaxed) {
            return Err(StopReason::Cancelled);
        }
        Ok(values.into_iter().map(Result::ok).collect())
    }
}
