//! The flow solver: unsteady incompressible Navier–Stokes on a uniform staggered grid, with the boundary
//! conditions of a box that travels with the aircraft, a direct pressure solve, and the Smagorinsky model.

pub mod blades;
pub mod boundary;
pub mod coupled;
pub mod disc;
pub mod fields;
pub mod grid;
pub mod pressure;
pub mod rotor_flow;
pub mod solid;
pub mod solver;

pub use boundary::{Boundaries, Boundary};
pub use grid::{Field, Grid};
pub use solid::Solid;
pub use solver::Flow;
