//! Where a batch of flights is flown: on this process's threads ([`Local`], the default) or elsewhere (a
//! cluster's job array, `crate::slurm`). Every executor puts each flight's value in its slot, so a run's
//! result does not depend on where its flights flew.

use super::Study;
use super::fidelity::Fidelity;
use crate::error::Result;
use crate::optim::Value;
use rayon::prelude::*;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;

/// One flight of a batch: a procedure of a study (in a robust run, the study of one of its cases).
#[derive(Debug, Clone, Copy)]
pub struct Flight<'a> {
    pub study: &'a Study,
    pub params: &'a [f64],
}

impl<'a> Flight<'a> {
    /// A flight of `study` for each of `points`.
    pub fn each(study: &'a Study, points: &'a [Vec<f64>]) -> Vec<Flight<'a>> {
        points
            .iter()
            .map(|params| Flight { study, params })
            .collect()
    }
}

/// What a flight of a batch is flown for.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Ask {
    /// H(X) alone, the flight ending at the target: a sweep's point.
    Objective,
    /// What the optimizer takes: H(X) and, where the study enforces its safety limits, their margins
    /// ([`Study::value`]).
    Value,
    /// The value and its gradients, from one BET flight in dual numbers ([`Study::value_and_gradient`]).
    Gradient,
}

/// How one flight of a batch stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskState {
    /// Waiting for a core (a cluster's queue).
    Queued,
    Running,
    /// Failed for a reason of the executor's (a task killed, a node lost) and sent again.
    Retrying,
    /// Its value is in (a failed flight's too).
    Done,
}

/// A flight's value, or why it failed.
pub type FlightValue = std::result::Result<Value, String>;

/// What an executor tells of a batch under way, on the calling thread.
#[derive(Debug, Clone, Copy)]
pub enum Progress<'p> {
    /// How each flight of the batch stands, in its slot.
    States(&'p [TaskState]),
    /// The flight in `slot` is done: its value, the one that will be in its slot.
    Finished { slot: usize, value: &'p FlightValue },
}

/// Flies batches of flights.
pub trait Executor: Sync {
    /// Flies every flight of `batch` at `fidelity`; each one's value (or why its flight failed) lands in its
    /// slot. `progress` hears how the batch's flights stand and each one as it finishes. Raising
    /// `stop` ends the flights under way, whose slots then fail. An error is the executor's own failure, not a
    /// flight's, and ends the run (no cluster, a task that flew another study).
    fn fly(
        &self,
        batch: &[Flight],
        fidelity: Fidelity,
        ask: Ask,
        stop: Option<&AtomicBool>,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Vec<FlightValue>>;
}

/// The flight of one slot, flown here.
pub fn fly_here(
    flight: &Flight,
    fidelity: Fidelity,
    ask: Ask,
    stop: Option<&AtomicBool>,
) -> FlightValue {
    let value = match ask {
        Ask::Objective => flight
            .study
            .objective(flight.params, fidelity, stop)
            .map(Value::from),
        Ask::Value => flight.study.value(flight.params, fidelity, stop),
        Ask::Gradient => match fidelity {
            Fidelity::Bet => flight.study.value_and_gradient(flight.params, stop),
            Fidelity::Cfd => Err(crate::Error::run(
                "analytic gradients are flown with the BET model only",
            )),
        },
    };
    value.map_err(|e| e.to_string())
}

/// The flights on rayon's pool in this process.
#[derive(Debug, Clone, Copy, Default)]
pub struct Local;

impl Executor for Local {
    fn fly(
        &self,
        batch: &[Flight],
        fidelity: Fidelity,
        ask: Ask,
        stop: Option<&AtomicBool>,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Vec<FlightValue>> {
        let fly_all = |done: &(dyn Fn(usize, &FlightValue) + Sync)| -> Vec<_> {
            batch
                .par_iter()
                .enumerate()
                .map(|(i, f)| {
                    let value = fly_here(f, fidelity, ask, stop);
                    done(i, &value);
                    value
                })
                .collect()
        };
        // On one of the pool's own threads, waiting for the others would take a worker from them: the flights
        // are flown without telling their progress.
        if rayon::current_thread_index().is_some() {
            return Ok(fly_all(&|_, _| {}));
        }
        let mut states = vec![TaskState::Running; batch.len()];
        progress(Progress::States(&states));
        let (tx, rx) = mpsc::channel();
        let values = std::thread::scope(|s| {
            let flights = s.spawn(move || {
                fly_all(&|slot, value| {
                    // The receiver outlives the flights.
                    let _ = tx.send((slot, value.clone()));
                })
            });
            for (slot, value) in rx {
                progress(Progress::Finished {
                    slot,
                    value: &value,
                });
                states[slot] = TaskState::Done;
                progress(Progress::States(&states));
            }
            flights.join()
        });
        Ok(values.unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
    }
}
