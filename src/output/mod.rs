//! What runs leave behind: the result files of the command-line contract (summary.json, result.json, the
//! trajectories, the sweep and trim tables) and the flow fields, written so that no half-written file is left
//! where a result was expected. The commands and the window's export both write through here.

mod fields;
mod fixed;
mod journal;
mod json;
mod point;
mod results;
mod set;
mod tables;
mod trajectory;
mod vti;

pub use fields::{FieldWriter, write_rotor_fields};
pub use journal::{FileJournal, JOURNAL};
pub use json::{result_json, summary_json};
pub use point::{POINT_FILE, Point, read_point, write_point};
pub use results::{
    FREE_FORM_FILES, PARETO_FILE, SIMULATION_FILES, optimization_files, write_optimization,
    write_simulation,
};
pub use set::{MANIFEST, ResultSet};
pub use tables::{level_flight_csv, modes_csv, pareto_csv, pilot_csv, sweep_csv, trim_csv};
pub use trajectory::{TRAJECTORY_COLUMNS, trajectory_csv};
pub use vti::{vtk_extension, write_vtk};
