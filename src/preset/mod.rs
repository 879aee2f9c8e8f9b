//! Presets: the TOML files that hold aircraft and studies. Every value is checked as it is read, against ranges
//! declared next to the spec it sets ([`crate::bounds`]), and every error names the file, the line and the key.

mod aircraft;
pub mod history;
mod optimizer;
mod study;
mod text;

pub use aircraft::load_aircraft;
pub use history::{History, load_cockpit, load_history};
pub use study::{load_study, load_study_as, study_from_text};
pub use text::PresetText;

use crate::error::Result;
use crate::files::{MAX_PRESET_BYTES, read_input};
use crate::model::Aircraft;
use crate::study::{Model, Study};
use std::path::Path;

/// A preset of either kind.
pub enum Preset {
    Study(Box<Study>),
    Aircraft(Box<Aircraft>),
}

/// Loads a study preset or an aircraft preset, whichever `preset` is (a study names its takeoff's scenario), for
/// its aircraft (`trim`, `rotor`): a study is read in 3 DOF, its dynamics not being flown, so that an aircraft
/// without the 6-DOF tables reads too.
pub fn load_any(preset: &Path) -> Result<Preset> {
    let text = read_input(preset, "preset", MAX_PRESET_BYTES)?;
    let is_study = text
        .parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("scenario"));
    Ok(if is_study {
        Preset::Study(Box::new(load_study_as(preset, Some(Model::ThreeDof))?))
    } else {
        Preset::Aircraft(Box::new(load_aircraft(preset)?))
    })
}
