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
        let m = self.scales.len();
        let xs: Vec<Vec<f64>> = points.iter().map(|z| self.space.to_x(z)).collect();
        let mut values = (self.objective)(&xs);
        // A batch that answers for fewer points than it was given fails the rest.
        values.resize_with(xs.len(), || Err("the batch returned no value".into()));
        let values: Vec<Result<Value, String>> =
            values.into_iter().map(|v| checked(v, m)).collect();
        let mut out = Vec::with_capacity(points.len());
        for ((z, x), value) in points.iter().zip(xs).zip(values) {
            out.push(value.as_ref().map(|v| self.point(v)).map_err(Clone::clone));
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

    /// The minimized objective and the scaled violations of an evaluation.
    fn point(&self, v: &Value) -> Vec<f64> {
        std::iter::once(self.sign * v.objective)
            .chain(v.margins.iter().zip(&self.scales).map(|(m, s)| -m / s))
            .collect()
    }

    /// The margins in the caller's units of a point.
    pub(super) fn margins(&self, p: &[f64]) -> Vec<f64> {
        p[1..]
            .iter()
            .zip(&self.scales)
            .map(|(c, s)| -c * s)
            .collect()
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

/// An evaluation as the search takes it: a finite objective and one finite margin per state constraint.
fn checked(value: Result<Value, String>, constraints: usize) -> Result<Value, String> {
    let v = value?;
    if !v.objective.is_finite() {
        return Err(format!("the objective is {}", v.objective));
    }
    if v.margins.len() != constraints {
        return Err(format!(
            "{} margins for {constraints} state constraints",
            v.margins.len()
        ));
    }
    if let Some(m) = v.margins.iter().find(|m| !m.is_finite()) {
        return Err(format!("a state constraint's margin is {m}"));
    }
    Ok(v)
}
