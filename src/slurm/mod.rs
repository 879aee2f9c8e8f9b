//! Flights on a Slurm cluster: each batch of flights becomes one job array (`sbatch --array`), each task
//! running `gyrolab --headless simulate --point` for one flight into a folder every node sees; the executor
//! watches the tasks (`squeue`), reads each point.json back, sends again a task the cluster lost (a bounded
//! number of times) and cancels the job (`scancel`) on a stop. A point's numbers come back exactly, and each
//! is checked to be of the study that sent it, so a run on the cluster is bit for bit the run here.

mod batch;
mod commands;

use crate::error::{Error, Result};
use crate::study::{
    Ask, Cluster, Executor, ExecutorKind, Fidelity, Flight, FlightValue, Local, Progress, Study,
    TaskState,
};
use batch::Batch;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

/// How often the tasks of a batch are looked at.
const POLL: Duration = Duration::from_millis(250);

/// The executor `study`'s `[cluster]` table chooses: this machine's threads, or a Slurm cluster (made ready:
/// Slurm answers, the shared folder is there).
pub fn executor_for(study: &Study) -> Result<Box<dyn Executor>> {
    Ok(match study.cluster.executor {
        ExecutorKind::Local => Box::new(Local),
        ExecutorKind::Slurm => Box::new(Slurm::new(study)?),
    })
}

/// Sends a study's batches of flights to Slurm.
#[derive(Debug)]
pub struct Slurm {
    settings: Cluster,
    /// The program the tasks run.
    program: PathBuf,
    /// This run's folder under the shared folder: a folder per batch below it.
    run_dir: PathBuf,
    batches: AtomicUsize,
}

impl Slurm {
    /// The executor of `study`'s `[cluster]` table, its tasks' files under a new folder of the shared folder.
    /// Checks that Slurm answers (`squeue`) and that the shared folder can be written.
    pub fn new(study: &Study) -> Result<Slurm> {
        let settings = study.cluster.clone();
        let program = match &settings.program {
            Some(p) => p.clone(),
            None => std::env::current_exe()
                .map_err(|e| Error::run(format!("cannot tell this program's path: {e}")))?,
        };
        let shared = match &settings.shared_dir {
            Some(dir) => dir.clone(),
            None => study
                .path
                .parent()
                .unwrap_or(Path::new("."))
                .join("gyrolab-slurm"),
        };
        let shared = absolute(&shared)?;
        std::fs::create_dir_all(&shared).map_err(|e| {
            Error::run(format!(
                "[cluster] shared_dir {}: cannot create it: {e}",
                shared.display()
            ))
        })?;
        commands::check_slurm()?;
        let run_dir = new_run_dir(&shared)?;
        Ok(Slurm {
            settings,
            program,
            run_dir,
            batches: AtomicUsize::new(0),
        })
    }
}

impl Drop for Slurm {
    /// The run's folder goes when it holds nothing (a failed batch's folder stays, to be looked into).
    fn drop(&mut self) {
        let _ = std::fs::remove_dir(&self.run_dir);
    }
}

impl Executor for Slurm {
    fn fly(
        &self,
        batch: &[Flight],
        fidelity: Fidelity,
        ask: Ask,
        stop: Option<&AtomicBool>,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Vec<FlightValue>> {
        if batch.is_empty() {
            return Ok(Vec::new());
        }
        let index = self.batches.fetch_add(1, Ordering::Relaxed);
        let dir = self.run_dir.join(format!("batch-{index:05}"));
        let mut job = Batch::prepare(&dir, &self.program, batch, fidelity, ask)?;
        let values = job.run(&self.settings, stop, progress)?;
        // A batch that came back whole leaves nothing behind.
        let _ = std::fs::remove_dir_all(&dir);
        Ok(values)
    }
}

/// `path` made absolute against the current folder (the tasks run elsewhere).
fn absolute(path: &Path) -> Result<PathBuf> {
    std::path::absolute(path)
        .map_err(|e| Error::run(format!("cannot make {} absolute: {e}", path.display())))
}

/// A new folder for this run's batches: `run-PID-N`, the first N free.
fn new_run_dir(shared: &Path) -> Result<PathBuf> {
    for n in 0..1000 {
        let dir = shared.join(format!("run-{}-{n}", std::process::id()));
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => {
                return Err(Error::run(format!(
                    "cannot create a folder in {}: {e}",
                    shared.display()
                )));
            }
        }
    }
    Err(Error::run(format!(
        "{}: a thousand runs of this process id are there already; clear it",
        shared.display()
    )))
}

/// A task's states as Slurm's short codes tell them (`squeue -o %t`).
fn state_of(code: &str) -> TaskState {
    match code {
        "PD" | "CF" | "RQ" | "RF" | "RH" | "S" | "ST" => TaskState::Queued,
        _ => TaskState::Running,
    }
}
