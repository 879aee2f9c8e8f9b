//! The lifecycle of one run's Rerun recording: a file written under a temporary name and renamed into place
//! when the run succeeds (removed when it fails), or a live viewer that the run goes on without if it cannot be
//! reached.

use super::recorder::{Recorder, Target};
use crate::error::{Error, Result};
use crate::files::temp_path;
use crate::study::{FlightId, RunEvent, Sink, Study};
use std::path::PathBuf;

/// A Rerun recording of one run (`--rrd FILE` or `--viewer`, or the window's Rerun choice). A file is written under a temporary name
/// and renamed when the run succeeds, so a failed run leaves no half recording; a viewer that cannot be reached
/// is said in one line and the run goes on without it.
pub struct Recording {
    recorder: Recorder,
    /// (temporary, final) names of the file.
    file: Option<(PathBuf, PathBuf)>,
}

impl Recording {
    /// `focus` is the flight the viewer's close view follows (the simulation, or the optimum); `warn` hears why
    /// a viewer could not be reached (the run then goes on without it).
    pub fn open(
        target: Option<&Target>,
        study: &Study,
        focus: FlightId,
        warn: &dyn Fn(String),
    ) -> Result<Option<Recording>> {
        match target {
            None => Ok(None),
            Some(Target::File(path)) => {
                let tmp = temp_path(path);
                let recorder = Recorder::open(&Target::File(tmp.clone()), study, focus)
                    .map_err(|e| Error::in_file(path, None, format!("--rrd: {e}")))?;
                Ok(Some(Recording {
                    recorder,
                    file: Some((tmp, path.clone())),
                }))
            }
            Some(Target::Viewer) => match Recorder::open(&Target::Viewer, study, focus) {
                Ok(recorder) => Ok(Some(Recording {
                    recorder,
                    file: None,
                })),
                Err(e) => {
                    warn(format!("{e}; the run goes on without it"));
                    Ok(None)
                }
            },
        }
    }

    /// Closes the recording after `run`: renames the file into place if the run succeeded, removes it if not.
    pub fn close<T>(
        recording: Option<Recording>,
        run: Result<T>,
        warn: &dyn Fn(String),
    ) -> Result<T> {
        let Some(r) = recording else {
            return run;
        };
        let closed = r.recorder.close();
        match (&r.file, run) {
            (Some((tmp, _)), Err(e)) => {
                let _ = std::fs::remove_file(tmp);
                Err(e)
            }
            (_, Err(e)) => Err(e),
            (None, Ok(value)) => {
                // A viewer that went away mid-run costs the run nothing but the rest of the stream.
                if let Err(e) = closed {
                    warn(format!(
                        "the Rerun viewer stopped receiving ({e}); the results are complete"
                    ));
                }
                Ok(value)
            }
            (Some((tmp, path)), Ok(value)) => {
                closed.map_err(|e| Error::run(format!("the Rerun recording failed: {e}")))?;
                std::fs::rename(tmp, path)
                    .map_err(|e| Error::in_file(path, None, format!("cannot write: {e}")))?;
                Ok(value)
            }
        }
    }

    pub fn sink(recording: &mut Option<Recording>) -> impl FnMut(&RunEvent) + '_ {
        move |e| {
            if let Some(r) = recording.as_mut() {
                r.recorder.event(e)
            }
        }
    }
}
