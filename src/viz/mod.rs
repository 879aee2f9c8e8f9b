//! Everything a front end shows that is not physics: colormaps and field images, and the Rerun recorder.

pub mod colormap;
pub mod recorder;
