//! The rotor's aerodynamics as the flight integrator sees them. Whatever computes the rotor's loads — the blade
//! element model with its momentum inflow, or virtual blades in a flow solution — plugs in here, so the
//! integrator never knows which one it flies with.

use super::propeller::PropellerLoads;
use super::rotor::{BetRotor, RotorCondition, RotorLoads};
use crate::real::Real;
use std::cell::Cell;

/// Where the flight is at the end of an integration step: what a backend with a state of its own (a flow)
/// advances to.
#[derive(Debug, Clone, Copy)]
pub struct StepEnd<T = f64> {
    /// Flight time at the end of the step [s].
    pub t: f64,
    /// The rotor's condition: its velocity relative to the air.
    pub condition: RotorCondition<T>,
    /// The air's velocity over the ground at the hub (along the runway, up) [m/s].
    pub wind: [T; 2],
    /// The aircraft's mean acceleration along the runway over the step [m/s²].
    pub acceleration: T,
    pub propeller: PropellerLoads<T>,
}

/// A source of rotor loads for the flight integrator, in numbers of type `T` (plain, or dual numbers that carry
/// derivatives: [`crate::real`]).
pub trait Aerodynamics<T: Real = f64> {
    /// The rotor's loads at `condition` with the induced-velocity state `inflow` [m/s].
    fn loads(&self, condition: &RotorCondition<T>, inflow: T) -> RotorLoads<T>;

    /// The rate of the induced-velocity state with those loads [m/s²]; zero where the induced velocity is the
    /// backend's own (a flow's).
    fn inflow_rate(&self, condition: &RotorCondition<T>, inflow: T, loads: &RotorLoads<T>) -> T;

    /// The induced-velocity state a flight starts with: in equilibrium, so there is no spurious transient.
    fn initial_inflow(&self, condition: &RotorCondition<T>) -> T;

    /// Called after each integration step. `end` builds where the flight got to; it is a closure because most
    /// backends need nothing and its propeller loads cost as much as a rotor evaluation.
    fn after_step(&mut self, end: &dyn Fn() -> StepEnd<T>) -> Result<(), String> {
        let _ = end;
        Ok(())
    }
}

/// Blade element theory with the Pitt–Peters uniform inflow state, for one flight: each evaluation starts its
/// flap solve from the evaluation before, whose condition differs by a fraction of an integration step, and so
/// needs one pass over the disc where a cold start needs two.
pub struct BetFlight<'a, T = f64> {
    rotor: &'a BetRotor,
    flap: Cell<Option<[T; 2]>>,
}

impl<'a, T: Real> BetFlight<'a, T> {
    pub fn new(rotor: &'a BetRotor) -> BetFlight<'a, T> {
        BetFlight {
            rotor,
            flap: Cell::new(None),
        }
    }

    /// The same in plain numbers: how a flight in dual numbers goes on without them
    /// ([`crate::sim::Flight::values`]).
    pub fn values(&self) -> BetFlight<'a> {
        BetFlight {
            rotor: self.rotor,
            flap: Cell::new(self.flap.get().map(|flap| flap.map(Real::re))),
        }
    }
}

impl<T: Real> Aerodynamics<T> for BetFlight<'_, T> {
    fn loads(&self, condition: &RotorCondition<T>, inflow: T) -> RotorLoads<T> {
        let loads = match self.flap.get() {
            Some(flap) => self.rotor.loads_from(condition, inflow, flap),
            None => self.rotor.loads(condition, inflow),
        };
        self.flap.set(Some([loads.flap_a1, loads.flap_b1]));
        loads
    }

    fn inflow_rate(&self, condition: &RotorCondition<T>, inflow: T, loads: &RotorLoads<T>) -> T {
        self.rotor.inflow_rate(condition, inflow, loads)
    }

    fn initial_inflow(&self, condition: &RotorCondition<T>) -> T {
        self.rotor.steady_inflow(condition)
    }
}
