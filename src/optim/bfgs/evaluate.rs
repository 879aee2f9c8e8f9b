//! Evaluating points: the objective and the state constraints' margins of scaled points, a batch at a time into
//! ordered slots, each told to the observer; the budget and the cancellation checked between batches.
use super::{Phase, Search};
use crate::optim::{EvaluationRecord, Event, Purpose, StopReason, Value};
use std::sync::atomic::Ordering;

impl Search<'_> {
    /// Evaluates scaled points in parallel into ordered slots; values are points in the minimized sense
    /// ([`merit`]).
    pub(super) fn evaluate_now(
        &mut self,
        points: &[Vec<f64>],
        purpose: Purpose,
    ) -> Vec<Result<Vec<f64>, String>> {
        let xs: Vec<Vec<f64>> = points.iter().map(|z| self.space.to_x(z)).collect();
        let mut values = (self.objective)(&xs);
        // A batch that answers for fewer points than it was given fails the rest.
        values.resize_with(xs.len(), || Err("the batch returned no value".into()));
        let values: Vec<Result<Value, String>> =
            values.into_iter().map(|v| self.points.checked(v)).collect();
        let mut out = Vec::with_capacity(points.len());
        for ((z, x), value) in points.iter().zip(xs).zip(values) {
            out.push(
                value
                    .as_ref()
                    .map(|v| self.points.of(v))
                    .map_err(Clone::clone),
            );
            let (value, margins) = match value {
                Ok(v) => (Ok(v.objective), v.margins),
                Err(e) => (Err(e), Vec::new()),
            };
            let record = EvaluationRecord {
                index: self.evaluations,
                iteration: self.iteration,
                purpose,
                x,
                feasible: self.space.is_feasible(z),
                value,
                margins,
            };
            self.evaluations += 1;
            (self.observer)(Event::Evaluation(&record));
        }
        out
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
        if self.evaluations + points.len() > self.settings.max_evaluations {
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
