//! Flying a study's procedure: with the BET model or in the flow solver (a box of air spun up around the
//! aircraft at rest first), to its objective H(X) alone or whole with its events told to a sink.

use super::Study;
use super::evaluation::Evaluation;
use super::events::{RunEvent, Sink};
use super::fidelity::Fidelity;
use super::flight::FlightId;
use super::safety::{Margin, Watched};
use crate::control::{Form, Procedure};
use crate::error::{Error, Result};
use crate::model::aero::{Aerodynamics, BetFlight};
use crate::optim::{FEASIBLE_SLACK, Value};
use crate::real::tape::Recording;
use crate::real::{Dual, Real, Taped};
use crate::sim::{Dynamics, FlightSetup, Pause, Sample, Simulator, Trajectory};
use crate::vbm::CoupledFlow;
use std::sync::atomic::AtomicBool;

/// Most parameters a flight in dual numbers carries derivatives for; past them the tape is cheaper.
pub const MAX_DUAL_PARAMETERS: usize = 8;

/// How a flight's derivatives are carried.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Differentiation {
    /// Forward mode: dual numbers, one derivative per parameter through every operation.
    Forward,
    /// Reverse mode: the operations on a tape, swept back once per result (the discrete adjoint).
    Reverse,
}

/// How much further a flight's dual numbers are carried at a time past the target, where a margin needs them
/// [s].
const CARRY_ON_S: f64 = 1.0;

/// Flight time between the flow planes a coupled flight reports [s].
const FLOW_PLANE_INTERVAL_S: f64 = 0.5;

impl Study {
    /// Simulates the procedure for `params` with the study's settings and the BET model.
    pub fn evaluate(&self, params: &[f64]) -> Result<Evaluation> {
        let mut bet = BetFlight::new(&self.aircraft.rotor);
        self.fly_with(params, &self.setup, None, &mut bet, |_, _| {})
    }

    /// `evaluate`, handing `at_target` the flight as far as the target first (H(X) and the path to it, bit for
    /// bit the whole flight's, without the margins, which need the horizon), so that the preview can show it
    /// while the rest is flown.
    pub fn evaluate_in_two(
        &self,
        params: &[f64],
        at_target: impl FnOnce(Evaluation),
    ) -> Result<Evaluation> {
        let procedure = self.procedure(params);
        let simulator = self.simulator(&procedure, &self.setup, None);
        let mut bet = BetFlight::new(&self.aircraft.rotor);
        let y0 = simulator.initial_state(&bet);
        let mut flight = simulator.start(&mut bet, y0, |_, _| {});
        simulator.fly(&mut bet, &mut flight, Some(Pause::AtTarget), |_, _| {})?;
        if !flight.ended() {
            let so_far = flight.clone().into_trajectory();
            at_target(self.evaluation(params, &self.setup, so_far, Vec::new())?);
        }
        simulator.fly(&mut bet, &mut flight, None, |_, _| {})?;
        let trajectory = flight.into_trajectory();
        let margins = self.safety_limits().margins(&trajectory);
        self.evaluation(params, &self.setup, trajectory, margins)
    }

    /// H(X) of the procedure for `params` at `fidelity`, the flight stopping at the target distance; raising
    /// `stop` ends the flight with an error.
    pub fn objective(
        &self,
        params: &[f64],
        fidelity: Fidelity,
        stop: Option<&AtomicBool>,
    ) -> Result<f64> {
        let setup = FlightSetup {
            after_target_s: None,
            ..self.setup.clone()
        };
        self.fly_quietly(params, fidelity, &setup, stop)
            .map(|e| e.objective_m)
    }

    /// What the optimizer asks of a procedure: H(X) and, when the study enforces its safety limits, their
    /// margins (the flight then goes on to the horizon after the target).
    pub fn value(
        &self,
        params: &[f64],
        fidelity: Fidelity,
        stop: Option<&AtomicBool>,
    ) -> Result<Value> {
        let e = self.fly_quietly(params, fidelity, &self.value_setup(), stop)?;
        let margins = if self.safety.enforce {
            e.margins.iter().map(|m| m.margin).collect()
        } else {
            Vec::new()
        };
        Ok(Value {
            objective: e.objective_m,
            margins,
            gradient: None,
        })
    }

    /// How the optimizer's flights are flown: to the horizon after the target where the safety limits are
    /// enforced (their margins are read up to it), else to the target.
    fn value_setup(&self) -> FlightSetup {
        FlightSetup {
            after_target_s: self.safety.enforce.then_some(self.safety.horizon_s),
            ..self.setup.clone()
        }
    }

    /// `value` with the gradients of H(X) and of the margins in every parameter: one BET flight in dual numbers
    /// ([`crate::real`]) for at most [`MAX_DUAL_PARAMETERS`] parameters, else one on the tape; its values are
    /// the plain flight's bit for bit.
    pub fn value_and_gradient(&self, params: &[f64], stop: Option<&AtomicBool>) -> Result<Value> {
        let mode = if params.len() <= MAX_DUAL_PARAMETERS {
            Differentiation::Forward
        } else {
            Differentiation::Reverse
        };
        self.value_and_gradient_by(mode, params, stop)
    }

    /// `value_and_gradient` in the given mode.
    pub fn value_and_gradient_by(
        &self,
        mode: Differentiation,
        params: &[f64],
        stop: Option<&AtomicBool>,
    ) -> Result<Value> {
        match (mode, params.len()) {
            (Differentiation::Reverse, _) => self.taped_value(params, stop),
            (Differentiation::Forward, 1) => self.dual_value::<1>(params, stop),
            (Differentiation::Forward, 2) => self.dual_value::<2>(params, stop),
            (Differentiation::Forward, 3) => self.dual_value::<3>(params, stop),
            (Differentiation::Forward, 4) => self.dual_value::<4>(params, stop),
            (Differentiation::Forward, 5) => self.dual_value::<5>(params, stop),
            (Differentiation::Forward, 6) => self.dual_value::<6>(params, stop),
            (Differentiation::Forward, 7) => self.dual_value::<7>(params, stop),
            (Differentiation::Forward, 8) => self.dual_value::<8>(params, stop),
            (Differentiation::Forward, n) => Err(Error::run(format!(
                "forward-mode gradients are flown for at most {MAX_DUAL_PARAMETERS} parameters, not {n}"
            ))),
        }
    }

    /// The flight on the thread's tape ([`crate::real::tape`]), the whole way to the horizon where the margins
    /// need it, and one sweep back along it for H(X) and for each margin: a cost that does not grow with the
    /// parameters.
    fn taped_value(&self, params: &[f64], stop: Option<&AtomicBool>) -> Result<Value> {
        let setup = self.value_setup();
        let tape = Recording::start()
            .ok_or_else(|| Error::run("a flight's tape is already recording on this thread"))?;
        let inputs: Vec<Taped> = params.iter().map(|&p| tape.input(p)).collect();
        let procedure = self.procedure_of(inputs.clone());
        let simulator = self.simulator(&procedure, &setup, stop);
        let trajectory = simulator.run(&mut BetFlight::new(&self.aircraft.rotor))?;
        // H(X), then the margins.
        let mut outputs =
            vec![trajectory.height_at_target(setup.target_distance_m, setup.max_time_s)?];
        if self.safety.enforce {
            let margins = self.safety_limits().margins(&trajectory);
            outputs.extend(margins.iter().map(|m| m.margin));
        }
        let gradient = tape.gradients(&outputs, &inputs).map_err(Error::run)?;
        Ok(Value {
            objective: outputs[0].re(),
            margins: outputs[1..].iter().map(|m| m.re()).collect(),
            gradient: Some(gradient),
        })
    }

    /// The flight in dual numbers to the target, then on to the horizon in plain numbers from where it is there;
    /// the dual numbers are carried further, a second at a time, only as far as a margin's worst value needs
    /// them. A plain sample enters the margins with unknown (NaN) derivatives, so a margin that depends on one
    /// shows it. The values, and the derivatives of what they depend on, are the whole flight's in dual numbers
    /// bit for bit (`tests/flight_gradient.rs`); the horizon, half the flight, costs what a
    /// plain flight's does.
    fn dual_value<const N: usize>(
        &self,
        params: &[f64],
        stop: Option<&AtomicBool>,
    ) -> Result<Value> {
        let setup = self.value_setup();
        let procedure = self.procedure_of((0..N).map(|i| Dual::<N>::input(params[i], i)).collect());
        let simulator = self.simulator(&procedure, &setup, stop);
        let mut aero = BetFlight::new(&self.aircraft.rotor);
        let y0 = simulator.initial_state(&aero);
        let mut flight = simulator.start(&mut aero, y0, |_, _| {});
        simulator.fly(&mut aero, &mut flight, Some(Pause::AtTarget), |_, _| {})?;
        let objective = match flight.target() {
            Some(crossing) => crossing.z,
            // Short of the target: the trajectory's error says where the flight was.
            None => flight
                .clone()
                .into_trajectory()
                .height_at_target(setup.target_distance_m, setup.max_time_s)?,
        };
        let margins: Vec<Dual<N>> = if self.safety.enforce {
            let plain_procedure = self.procedure_of(params.to_vec());
            let plain = self.simulator(&plain_procedure, &setup, stop);
            let mut horizon = flight.values();
            plain.fly(&mut aero.values(), &mut horizon, None, |_, _| {})?;
            let horizon = horizon.into_trajectory();
            let limits = self.safety_limits();
            loop {
                let mut watched = Watched::default();
                watched.extend(flight.samples(), |v| v);
                let carried = watched.last_time();
                let beyond = horizon.samples.partition_point(|s| s.t <= carried);
                watched.extend(&horizon.samples[beyond..], Dual::unknown);
                let margins: Vec<Dual<N>> = limits
                    .margins_of(&watched, flight.liftoff(), flight.target().map(|c| c.t))
                    .iter()
                    .map(|m| m.margin)
                    .collect();
                if flight.ended() || margins.iter().all(|m| m.du.iter().all(|d| !d.is_nan())) {
                    break margins;
                }
                let on = Pause::At(carried + CARRY_ON_S);
                simulator.fly(&mut aero, &mut flight, Some(on), |_, _| {})?;
            }
        } else {
            Vec::new()
        };
        Ok(Value {
            objective: objective.re,
            margins: margins.iter().map(|m| m.re).collect(),
            gradient: Some(
                std::iter::once(&objective)
                    .chain(&margins)
                    .map(|d| d.du.to_vec())
                    .collect(),
            ),
        })
    }

    /// Flies the procedure for `params` at `fidelity` with `setup`, telling nobody.
    fn fly_quietly(
        &self,
        params: &[f64],
        fidelity: Fidelity,
        setup: &FlightSetup,
        stop: Option<&AtomicBool>,
    ) -> Result<Evaluation> {
        match fidelity {
            Fidelity::Bet => {
                let mut bet = BetFlight::new(&self.aircraft.rotor);
                self.fly_with(params, setup, stop, &mut bet, |_, _| {})
            }
            Fidelity::Cfd => {
                let mut flow = self.flow_for(params)?;
                let setup = self.in_the_flow(setup);
                self.fly_with(params, &setup, stop, &mut flow, |_, _| {})
            }
        }
    }

    /// Flies the procedure for `params` at `fidelity` with the study's settings, telling `sink` about the flight
    /// as it goes; raising `stop` ends the flight with an error.
    pub fn fly(
        &self,
        flight: FlightId,
        params: &[f64],
        fidelity: Fidelity,
        sink: &mut dyn Sink,
        stop: &AtomicBool,
    ) -> Result<Evaluation> {
        let evaluation = match fidelity {
            Fidelity::Bet => {
                sink.event(&RunEvent::FlightStarted { flight });
                let mut bet = BetFlight::new(&self.aircraft.rotor);
                self.fly_with(params, &self.setup, Some(stop), &mut bet, |sample, _| {
                    sink.event(&RunEvent::Sample { flight, sample })
                })
            }
            Fidelity::Cfd => {
                let mut flow = self.flow_for(params)?;
                sink.event(&RunEvent::FlightStarted { flight });
                let mut views = FlowViews::new(&self.field_times_s);
                self.fly_with(
                    params,
                    &self.in_the_flow(&self.setup),
                    Some(stop),
                    &mut flow,
                    |sample, flow| {
                        sink.event(&RunEvent::Sample { flight, sample });
                        views.show(flight, sample, flow, sink);
                    },
                )
                .map(|e| Evaluation {
                    flow_grid: Some(Box::new(flow.grid_report())),
                    ..e
                })
            }
        }?;
        sink.event(&RunEvent::FlightFinished {
            flight,
            evaluation: &evaluation,
        });
        Ok(evaluation)
    }

    /// `setup` as a flight in the flow solver flies it: at the study's step for the flow, and in 6 DOF at most
    /// the rigid body's own step (beyond it RK4 rocks the aircraft on its main wheels at rest,
    /// docs/six_dof.md).
    fn in_the_flow(&self, setup: &FlightSetup) -> FlightSetup {
        let step = match setup.dynamics {
            Dynamics::ThreeDof => self.flow_time_step_s,
            Dynamics::SixDof(_) => self.flow_time_step_s.min(setup.time_step_s),
        };
        FlightSetup {
            time_step_s: step,
            ..setup.clone()
        }
    }

    /// The flow a flight in the flow solver flies in: a box of air that travels with the aircraft, spun up for
    /// `spin_up_s` with the aircraft at rest before the start.
    fn flow_for(&self, params: &[f64]) -> Result<CoupledFlow<'_>> {
        let procedure = self.procedure(params);
        let at_rest = self.simulator(&procedure, &self.setup, None);
        let start = at_rest.initial_state(&BetFlight::new(&self.aircraft.rotor));
        let settings = &self.flow;
        let pose = at_rest.step_end(0.0, &start);
        let mut flow = CoupledFlow::new(
            &self.aircraft,
            pose.height,
            settings,
            self.setup.wind.clone(),
        )
        .map_err(Error::input)?;
        flow.spin_up(settings.spin_up_s, &pose)
            .map_err(|e| Error::run(format!("the flow solver: {e}")))?;
        Ok(flow)
    }

    /// The study's aircraft flying `procedure` with `setup`; raising `stop` ends its flight with an error.
    fn simulator<'a, T>(
        &'a self,
        procedure: &'a Procedure<T>,
        setup: &'a FlightSetup,
        stop: Option<&'a AtomicBool>,
    ) -> Simulator<'a, T> {
        Simulator::new(&self.aircraft, setup, procedure, stop)
    }

    /// Flies the procedure for `params` with `setup` and the rotor's loads from `aero`, handing each sample
    /// to `observe` with the aerodynamics as they are after its step.
    fn fly_with<A: Aerodynamics>(
        &self,
        params: &[f64],
        setup: &FlightSetup,
        stop: Option<&AtomicBool>,
        aero: &mut A,
        observe: impl FnMut(&Sample, &A),
    ) -> Result<Evaluation> {
        let procedure = self.procedure(params);
        let simulator = self.simulator(&procedure, setup, stop);
        let y0 = simulator.initial_state(aero);
        let trajectory = simulator.run_from(aero, y0, observe)?;
        let margins = self.safety_limits().margins(&trajectory);
        self.evaluation(params, setup, trajectory, margins)
    }

    /// The evaluation of the procedure for `params` flown with `setup` along `trajectory`.
    pub(super) fn evaluation(
        &self,
        params: &[f64],
        setup: &FlightSetup,
        trajectory: Trajectory,
        margins: Vec<Margin>,
    ) -> Result<Evaluation> {
        let objective_m = trajectory.height_at_target(setup.target_distance_m, setup.max_time_s)?;
        let (constraint_slack, feasible) = match &self.form {
            Form::Paper(_) => {
                let problem = self.problem();
                let slack = problem
                    .rows()
                    .iter()
                    .map(|c| (c.name.clone(), c.slack(params)))
                    .collect();
                (slack, problem.is_feasible(params))
            }
            // A line per limit, however many knots (a control history may have many).
            Form::Free(knots) => {
                let slack = knots.limit_slack(params, &self.limits);
                let feasible = slack.iter().all(|(_, s)| *s <= FEASIBLE_SLACK);
                (slack, feasible)
            } // A pilot's flight has no parameters to constrain.
            Form::Cockpit(_) => (Vec::new(), true),
        };
        Ok(Evaluation {
            params: params.to_vec(),
            trajectory,
            objective_m,
            constraint_slack,
            feasible,
            margins,
            flow_grid: None,
        })
    }
}

/// What a flight in the flow shows of it as it flies: the planes through the hub every
/// `FLOW_PLANE_INTERVAL_S`, and the whole flow at the study's field times.
struct FlowViews<'t> {
    next_planes: f64,
    snapshots: std::iter::Peekable<std::slice::Iter<'t, f64>>,
}

impl<'t> FlowViews<'t> {
    fn new(field_times_s: &'t [f64]) -> Self {
        FlowViews {
            next_planes: 0.0,
            snapshots: field_times_s.iter().peekable(),
        }
    }

    fn show(&mut self, flight: FlightId, sample: &Sample, flow: &CoupledFlow, sink: &mut dyn Sink) {
        if sample.t >= self.next_planes {
            let planes = flow.planes();
            sink.event(&RunEvent::FlowPlanes {
                flight,
                t: sample.t,
                planes: &planes,
            });
            self.next_planes += FLOW_PLANE_INTERVAL_S;
        }
        // The first step at or after a requested time (within a rounding of it).
        let due = |t: &&f64| sample.t >= **t - 1e-9;
        if self.snapshots.next_if(due).is_some() {
            while self.snapshots.next_if(due).is_some() {}
            sink.event(&RunEvent::FlowSnapshot {
                flight,
                t: sample.t,
                flow: flow.flow(),
                planes: &flow.planes(),
            });
        }
    }
}
