//! gyrolab: simulate the takeoff of a light gyroplane and optimize how it is flown.
//!
//! Data flows one way: a preset becomes a [`study::Study`]; a parameter vector becomes a
//! [`control::Procedure`]; the [`sim::Simulator`] flies it with the [`model`] and returns a trajectory; the
//! [`optim`] optimizer searches the parameters; the study reports all of it as [`events`] to sinks (the terminal's
//! progress, the Rerun recorder in [`viz`]), and the headless commands write files from the results.

pub mod app;
pub mod control;
pub mod error;
pub mod events;
pub mod flow;
pub mod headless;
pub mod model;
pub mod optim;
pub mod output;
pub mod sim;
pub mod study;
pub mod viz;

pub use error::{Error, Result};
