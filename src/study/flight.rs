//! Which flight of a run a flight is: the names its events, files and recordings carry.

use super::fidelity::Fidelity;
use std::fmt;

/// What a flight is for in its run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The one flight of a simulation.
    Simulation,
    /// An optimization's start procedure, flown whole.
    Initial,
    /// An optimization's optimum, flown whole.
    Optimized,
}

/// A flight of a run: its role, and for the flights of an earlier stage of a multi-fidelity optimization that
/// stage's fidelity (so that they stand apart from the result's).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FlightId {
    pub role: Role,
    pub earlier_stage: Option<Fidelity>,
}

impl FlightId {
    pub const SIMULATION: FlightId = FlightId::of(Role::Simulation);
    /// The optimum of an optimization (of its last stage).
    pub const OPTIMIZED: FlightId = FlightId::of(Role::Optimized);

    pub const fn of(role: Role) -> FlightId {
        FlightId {
            role,
            earlier_stage: None,
        }
    }

    /// The flight `role` of a stage at `fidelity`: `earlier` when another stage comes after it.
    pub fn in_stage(role: Role, fidelity: Fidelity, earlier: bool) -> FlightId {
        FlightId {
            role,
            earlier_stage: earlier.then_some(fidelity),
        }
    }

    /// Whether this is a flight of the result a user looks at (a simulation, or the last stage's optimum).
    pub fn is_of_interest(&self) -> bool {
        self.earlier_stage.is_none() && matches!(self.role, Role::Simulation | Role::Optimized)
    }
}

/// "simulation", "initial", "optimized", and "initial_bet", "optimized_bet" for an earlier BET stage: the names
/// of the trajectory files (`trajectory_NAME.csv`) and of the flights' folders and entities.
impl fmt::Display for FlightId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let role = match self.role {
            Role::Simulation => "simulation",
            Role::Initial => "initial",
            Role::Optimized => "optimized",
        };
        match self.earlier_stage {
            None => f.write_str(role),
            Some(fidelity) => write!(f, "{role}_{}", fidelity.key()),
        }
    }
}
