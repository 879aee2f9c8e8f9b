//! Evaluating scaled points for a search: a batch at a time into ordered slots, each value checked and told to
//! the observer as an evaluation record numbered in order. What both searches share ([`bfgs`](super::bfgs) and
//! [`corrected`](super::corrected)); their budgets and stops are their own.

use super::merit::Points;
use super::space::Space;
use super::{Batch, EvaluationRecord, Event, IterationRecord, Purpose};

/// What a search has told its observer: the evaluations and iterations so far.
pub struct Tally<'a> {
    pub observer: &'a mut dyn FnMut(Event),
    /// Evaluations so far.
    pub evaluations: usize,
    /// The iteration under way (0: the start).
    pub iteration: usize,
    /// The iterates, as told.
    pub history: Vec<IterationRecord>,
    /// The gradients (scaled, of each entry of the point) that the last batch's values carried, by point.
    pub gradients: Vec<(Vec<f64>, Vec<Vec<f64>>)>,
}

impl<'a> Tally<'a> {
    pub fn new(observer: &'a mut dyn FnMut(Event)) -> Tally<'a> {
        Tally {
            observer,
            evaluations: 0,
            iteration: 0,
            history: Vec::new(),
            gradients: Vec::new(),
        }
    }

    /// Evaluates scaled points with `batch` into ordered slots: each a point in the minimized sense, or why it
    /// was rejected (an error, a non-finite value, a batch that answered for fewer points).
    pub fn evaluate(
        &mut self,
        batch: &Batch,
        space: &Space,
        points: &Points,
        zs: &[Vec<f64>],
        purpose: Purpose,
    ) -> Vec<Result<Vec<f64>, String>> {
        let xs: Vec<Vec<f64>> = zs.iter().map(|z| space.to_x(z)).collect();
        let mut values = batch(&xs);
        values.resize_with(xs.len(), || Err("the batch returned no value".into()));
        let mut out = Vec::with_capacity(zs.len());
        self.gradients.clear();
        for ((z, x), value) in zs.iter().zip(xs).zip(values) {
            let value = points.checked(value);
            if let Some(g) = value
                .as_ref()
                .ok()
                .and_then(|v| points.gradients_of(v, space.width()))
            {
                self.gradients.push((z.clone(), g));
            }
            out.push(value.as_ref().map(|v| points.of(v)).map_err(Clone::clone));
            let (value, margins) = match value {
                Ok(v) => (Ok(v.objective), v.margins),
                Err(e) => (Err(e), Vec::new()),
            };
            let record = EvaluationRecord {
                index: self.evaluations,
                iteration: self.iteration,
                purpose,
                x,
                feasible: space.is_feasible(z),
                value,
                margins,
            };
            self.evaluations += 1;
            (self.observer)(Event::Evaluation(&record));
        }
        out
    }

    /// The gradients the last batch's values carried for the point z.
    pub fn gradient_at(&self, z: &[f64]) -> Option<Vec<Vec<f64>>> {
        self.gradients
            .iter()
            .find(|(at, _)| at.as_slice() == z)
            .map(|(_, g)| g.clone())
    }

    /// Tells of an iterate: at `x` with `value` and `margins`, the projected gradient's largest component
    /// `stationarity` there.
    pub fn iterated(&mut self, x: Vec<f64>, value: f64, margins: Vec<f64>, stationarity: f64) {
        let record = IterationRecord {
            iteration: self.iteration,
            x,
            value,
            evaluations: self.evaluations,
            projected_gradient: stationarity,
            margins,
        };
        (self.observer)(Event::Iteration(&record));
        self.history.push(record);
    }
}
