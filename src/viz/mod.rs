//! Everything a front end shows that is not physics: colormaps and field images, the colour palette, the Rerun
//! recorder, and the lifecycle of one run's recording.

pub mod colormap;
pub mod palette;
mod recorder;
mod recording;

pub use recorder::{Recorder, Target};
pub use recording::Recording;
