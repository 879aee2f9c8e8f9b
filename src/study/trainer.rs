//! Flying from the cockpit: the study flown by a pilot's own controls, step by step as they are moved (the
//! trainer) or whole from a recorded history (`simulate --pilot`); the flight's score; and the paper-form
//! procedure closest to what was flown, so that an optimization can start from a pilot's own takeoff.

use super::{Model, Study};
use crate::control::{Cockpit, CockpitHistory, Form, Procedure, cockpit};
use crate::error::{Error, Result};
use crate::model::aero::BetFlight;
use crate::optim::{self, Gradient, Problem, Sense};
use crate::sim::{
    Crossing, Dynamics, Flight, FlightSetup, Pause, Sample, Simulator, SixDof, Trajectory,
};
use crate::study::{Evaluation, Margin};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

impl Study {
    /// This study flown from the cockpit along `history`: no design parameters, the stick on the rotor head.
    /// The 3-DOF model has no head to tilt: an error says so.
    pub fn from_cockpit(&self, history: CockpitHistory) -> Result<Study> {
        if self.dynamics.model != Model::SixDof {
            return Err(Error::input(format!(
                "{}: a pilot's controls fly the 6-DOF aircraft (the stick tilts the rotor head), and this \
                 study flies the paper's 3-DOF model: choose 6 DOF (the study panel's Dynamics, \
                 --dynamics 6dof, or [dynamics] model = \"6dof\")",
                self.path.display()
            )));
        }
        let mut setup = self.setup.clone();
        if let Dynamics::SixDof(model) = &self.setup.dynamics {
            let trained = SixDof {
                trainer: self.trainer,
                ..SixDof::clone(model)
            };
            setup.dynamics = Dynamics::SixDof(Arc::new(trained));
        }
        Ok(Study {
            form: Form::Cockpit(Arc::new(history)),
            parameters: Vec::new(),
            robust: None,
            setup,
            ..self.clone()
        })
    }

    /// Where a pilot's controls stand at the study's start: the stick where the procedure's start puts the
    /// head, its collective, full throttle, the pre-rotator and the brakes as the start has them.
    pub fn cockpit_at_start(&self) -> Cockpit {
        let controls = self.procedure(&self.parameter_values()).controls(0.0);
        let stick = self.aircraft.head.map_or(0.0, |head| {
            let (lo, hi) = (head.pitch_min_deg, head.pitch_max_deg);
            2.0 * (controls.phi_r.to_degrees() - lo) / (hi - lo) - 1.0
        });
        let on = |until: f64| if until > 0.0 { 1.0 } else { 0.0 };
        let collective = cockpit::RANGES[4];
        Cockpit {
            stick_pitch: stick.clamp(-1.0, 1.0),
            stick_roll: 0.0,
            pedal: 0.0,
            throttle: 1.0,
            collective_deg: controls
                .theta0
                .to_degrees()
                .clamp(collective.0, collective.1),
            prerotator: on(self.setup.prerotator_off_s),
            brake: on(self.setup.brakes_off_s),
        }
    }

    /// The paper-form parameters whose φ_R(t) and θ₀(t) come closest, in least squares over the samples up to
    /// the target (all of them, short of it), to the disc's pitch to the horizon and the collective that
    /// `flight` flew; inside the boxes and the paper's constraints.
    pub fn fit_procedure(&self, flight: &Trajectory) -> Result<Vec<f64>> {
        let Form::Paper(_) = self.form else {
            return Err(Error::input(
                "a procedure is fitted in the paper's form: this study's procedure is not",
            ));
        };
        let until = flight.target.map_or(f64::INFINITY, |c| c.t);
        let flown: Vec<(f64, [f64; 2])> = flight
            .samples
            .iter()
            .filter(|s| s.t <= until)
            .map(|s| {
                let deg = [s.condition.shaft_tilt, s.controls.theta0].map(f64::to_degrees);
                (s.t, deg)
            })
            .collect();
        let misfit = |p: &[f64]| -> std::result::Result<f64, String> {
            let procedure = self.procedure(p);
            let sum: f64 = flown
                .iter()
                .map(|(t, [phi_r, theta0])| {
                    let c = procedure.controls(*t);
                    (c.phi_r.to_degrees() - phi_r).powi(2)
                        + (c.theta0.to_degrees() - theta0).powi(2)
                })
                .sum();
            Ok(sum / flown.len().max(1) as f64)
        };
        let problem = Problem {
            state: Vec::new(),
            sense: Sense::Minimize,
            ..self.problem()
        };
        let settings = optim::Settings {
            gradient: Gradient::Differences,
            ..self.optimizer
        };
        let start = self.parameter_values();
        let cancel = AtomicBool::new(false);
        let outcome = optim::optimize(&misfit, &problem, &start, &settings, &mut |_| {}, &cancel)
            .map_err(|e| Error::run(format!("fitting a procedure: {e}")))?;
        Ok(outcome.x)
    }
}

/// A flight from the cockpit under way, flown on as the pilot moves the controls: each step holds the
/// controls given for its end, linear from the step before, and records them, so that its history flown again
/// (`simulate --pilot`) is this flight bit for bit.
pub struct PilotFlight {
    /// The study flown from the cockpit, its history the rows so far.
    study: Study,
    setup: FlightSetup,
    flight: Flight,
    /// Why the flight ended before its end (the rotor stopped, the flight diverged).
    failure: Option<String>,
}

impl PilotFlight {
    /// The study's flight from its start with the controls at `first`; flown to the safety horizon past the
    /// target, as an optimizer's flights are.
    pub fn new(study: &Study, first: Cockpit) -> Result<PilotFlight> {
        let history = CockpitHistory::starting(first).map_err(Error::input)?;
        let study = study.from_cockpit(history)?;
        let setup = FlightSetup {
            after_target_s: Some(study.safety.horizon_s),
            ..study.setup.clone()
        };
        let flight = {
            let procedure = study.procedure(&[]);
            let simulator = simulator(&study, &procedure, &setup);
            let mut aero = BetFlight::new(&study.aircraft.rotor);
            let y0 = simulator.initial_state(&aero);
            simulator.start(&mut aero, y0, |_, _| {})
        };
        Ok(PilotFlight {
            study,
            setup,
            flight,
            failure: None,
        })
    }

    /// The physics' fixed step [s].
    pub fn step_s(&self) -> f64 {
        self.setup.time_step_s
    }

    /// The flight's clock: the time of its last step [s].
    pub fn time(&self) -> f64 {
        self.flight.samples().last().map_or(0.0, |s| s.t)
    }

    /// Whether it is over: past the horizon after the target, at the time limit, or failed.
    pub fn ended(&self) -> bool {
        self.flight.ended() || self.failure.is_some()
    }

    pub fn samples(&self) -> &[Sample] {
        self.flight.samples()
    }

    /// The controls recorded so far, a row per step.
    pub fn history(&self) -> &CockpitHistory {
        match &self.study.form {
            Form::Cockpit(history) => history,
            _ => unreachable!("a pilot's flight flies from the cockpit"),
        }
    }

    /// The study as it flies this flight (from the cockpit, its history so far).
    pub fn study(&self) -> &Study {
        &self.study
    }

    /// Flies on to the last step at or before `to` [s] with the controls at `controls` from now; a failure
    /// (the rotor stopped, the flight diverged) ends the flight and is kept as its reason.
    pub fn advance(&mut self, to: f64, controls: Cockpit) -> Result<()> {
        if self.ended() {
            return Ok(());
        }
        let dt = self.setup.time_step_s;
        let done = self.history().len() - 1;
        let steps = ((to / dt).floor() as usize).min(crate::sim::MAX_STEPS);
        if steps <= done {
            return Ok(());
        }
        let Form::Cockpit(history) = &mut self.study.form else {
            unreachable!("a pilot's flight flies from the cockpit");
        };
        let history = Arc::make_mut(history);
        for step in done + 1..=steps {
            history
                .push(step as f64 * dt, controls)
                .map_err(Error::input)?;
        }
        let procedure = self.study.procedure(&[]);
        let simulator = simulator(&self.study, &procedure, &self.setup);
        let mut aero = BetFlight::new(&self.study.aircraft.rotor);
        let pause = Pause::At(steps as f64 * dt);
        if let Err(e) = simulator.fly(&mut aero, &mut self.flight, Some(pause), |_, _| {}) {
            self.failure = Some(e.to_string());
        }
        Ok(())
    }

    /// The flight so far.
    pub fn trajectory(&self) -> Trajectory {
        self.flight.clone().into_trajectory()
    }

    /// Where it lifted off and crossed the target, so far.
    pub fn crossings(&self) -> (Option<Crossing>, Option<Crossing>) {
        (self.flight.liftoff(), self.flight.target())
    }

    /// The flight as the session keeps a flown procedure; an error short of the target.
    pub fn evaluation(&self) -> Result<Evaluation> {
        let trajectory = self.trajectory();
        let margins = self.study.safety_limits().margins(&trajectory);
        self.study.evaluation(&[], &self.setup, trajectory, margins)
    }

    /// The flight so far scored.
    pub fn score(&self) -> Score {
        let mut score = Score::of(&self.study, &self.trajectory());
        score.failure = self.failure.clone();
        score
    }
}

fn simulator<'a>(
    study: &'a Study,
    procedure: &'a Procedure,
    setup: &'a FlightSetup,
) -> Simulator<'a> {
    Simulator::new(&study.aircraft, setup, procedure, None)
}

/// What a takeoff is judged by: the score card's numbers.
#[derive(Debug, Clone)]
pub struct Score {
    /// H at the target distance [m]; none short of it.
    pub height_at_target_m: Option<f64>,
    pub ground_run_m: Option<f64>,
    pub liftoff_airspeed_mps: Option<f64>,
    /// How far and how long it flew [m, s].
    pub distance_m: f64,
    pub time_s: f64,
    /// Every safety limit's worst margin, up to the horizon past the target (to the end short of it).
    pub margins: Vec<Margin>,
    /// Why the flight ended early, if it did.
    pub failure: Option<String>,
}

impl Score {
    pub fn of(study: &Study, flight: &Trajectory) -> Score {
        let last = flight.samples.last();
        Score {
            height_at_target_m: flight.target.map(|c| c.z),
            ground_run_m: flight.liftoff.map(|c| c.x),
            liftoff_airspeed_mps: flight.liftoff.map(|c| c.airspeed),
            distance_m: last.map_or(0.0, |s| s.distance()),
            time_s: flight.final_time(),
            margins: study.safety_limits().margins(flight),
            failure: None,
        }
    }

    /// Every limit held, and the flight was not cut short.
    pub fn safe(&self) -> bool {
        self.failure.is_none() && self.margins.iter().all(Margin::holds)
    }
}
