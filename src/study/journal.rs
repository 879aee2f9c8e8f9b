//! Where the flights an optimization has finished are kept, so that a run cut short resumes without flying them
//! again: the objective's value (or its failure) by stage and point. The optimizer is deterministic, so a run
//! that recalls its finished flights takes exactly the steps the uninterrupted run took.

use crate::optim::Value;

/// A store of finished flights, shared by the flights of a batch (so `Sync`).
pub trait Journal: Sync {
    /// The value kept for point `x` of stage `stage` (0 for the first of the plan), if it was flown.
    fn recall(&self, stage: usize, x: &[f64]) -> Option<Result<Value, String>>;
    /// Keeps the value of a flight that finished.
    fn record(&self, stage: usize, x: &[f64], value: &Result<Value, String>);
}
