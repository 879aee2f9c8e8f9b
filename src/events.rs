//! What a run tells its front ends as it happens: data flows one way, from the physics through these events to
//! the sinks (the terminal's progress bar, the Rerun recorder, the GUI), none of which reaches back.

use crate::flow::Flow;
use crate::flow::fields::PlaneField;
use crate::optim;
use crate::sim::Sample;
use crate::study::optimize::Optimization;
use crate::study::{Evaluation, Fidelity};

#[derive(Debug, Clone, Copy)]
pub enum RunEvent<'a> {
    /// A flight begins. `label` names it among the flights of one run ("simulation", "initial", "optimized").
    FlightStarted { label: &'a str },
    /// One integration step of that flight, in time order.
    Sample { label: &'a str, sample: &'a Sample },
    FlightFinished {
        label: &'a str,
        evaluation: &'a Evaluation,
    },
    /// The flow around a flight flown with the flow solver at time `t`: the speed on the planes through the hub.
    FlowPlanes {
        label: &'a str,
        t: f64,
        planes: &'a [PlaneField],
    },
    /// A stage of an optimization begins: stage `index` of `count`, its flights at `fidelity` (a multi-fidelity
    /// study has two; the optimizer's iterations and evaluations count again from 0 in each).
    StageStarted {
        fidelity: Fidelity,
        index: usize,
        count: usize,
    },
    /// The whole flow around a flight in the flow solver at one of the study's field times: at the first step
    /// at or after it, `t`, the rotor's hub at `hub` in the box.
    FlowSnapshot {
        label: &'a str,
        t: f64,
        flow: &'a Flow,
        hub: [f64; 3],
    },
    /// An optimizer evaluation or iteration (the flights it evaluates are not streamed: there are hundreds).
    Optimizer(optim::Event<'a>),
    /// A stage of the optimization and its two flights are done.
    OptimizationFinished { optimization: &'a Optimization },
}

/// A consumer of run events.
pub trait Sink {
    fn event(&mut self, event: &RunEvent);
}

impl<F: FnMut(&RunEvent)> Sink for F {
    fn event(&mut self, event: &RunEvent) {
        self(event)
    }
}
