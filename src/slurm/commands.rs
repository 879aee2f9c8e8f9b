//! Slurm's own commands, run as child processes: `sbatch` submits, `squeue` tells, `scancel` cancels.

use crate::error::{Error, Result};
use std::collections::HashMap;
use std::path::Path;
use std::process::{Command, Output};

/// Runs a Slurm command; a missing program is an error that says to install Slurm.
fn run(program: &str, args: &[String]) -> Result<Output> {
    Command::new(program).args(args).output().map_err(|e| {
        Error::run(format!(
            "cannot run {program}: {e} (the slurm executor needs Slurm's commands on PATH)"
        ))
    })
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).trim().to_string()
}

/// Slurm answers: `squeue` runs and reaches its controller.
pub fn check_slurm() -> Result<()> {
    let out = run("squeue", &["-h".into(), "-o".into(), "%i".into()])?;
    if out.status.success() {
        Ok(())
    } else {
        Err(Error::run(format!(
            "squeue failed: {} (is the Slurm controller up?)",
            stderr(&out)
        )))
    }
}

/// What an array job asks for.
pub struct Submission<'a> {
    pub name: String,
    pub script: &'a Path,
    /// The array's task ids, `sbatch --array` style (`0-7`, `2,5`).
    pub tasks: String,
    pub attempt: u32,
    pub partition: Option<&'a str>,
    pub minutes: u64,
    pub cpus: u32,
    /// Where Slurm writes each task's own output (`%a` the task id).
    pub log: &'a Path,
}

/// Submits an array job; its id.
pub fn sbatch(s: &Submission) -> Result<String> {
    let mut args = vec![
        "--parsable".to_string(),
        format!("--job-name={}", s.name),
        format!("--array={}", s.tasks),
        format!("--time={}", s.minutes),
        format!("--cpus-per-task={}", s.cpus),
        "--ntasks=1".into(),
        format!("--output={}", s.log.display()),
        // A task the cluster preempts is sent again by the executor, which counts the attempts.
        "--no-requeue".into(),
    ];
    if let Some(p) = s.partition {
        args.push(format!("--partition={p}"));
    }
    args.push(s.script.display().to_string());
    args.push(s.attempt.to_string());
    let out = run("sbatch", &args)?;
    if !out.status.success() {
        return Err(Error::run(format!(
            "sbatch refused the batch: {}",
            stderr(&out)
        )));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    // `--parsable` prints `id` or `id;cluster`.
    let id = text.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(Error::run(format!(
            "sbatch answered `{}`, not a job id",
            text.trim()
        )));
    }
    Ok(id)
}

/// The tasks of job `id` that Slurm still holds (queued or running), each with its state code (`PD`, `R`,
/// ...); `None` when the controller did not answer this time. A job Slurm has forgotten has none.
pub fn squeue(id: &str) -> Result<Option<HashMap<usize, String>>> {
    let args = ["-h", "-r", "-j", id, "-o", "%K %t"].map(String::from);
    let out = run("squeue", &args)?;
    if !out.status.success() {
        let e = stderr(&out);
        return Ok(e.contains("Invalid job id").then(HashMap::new));
    }
    let mut tasks = HashMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let mut parts = line.split_whitespace();
        if let (Some(task), Some(state)) = (parts.next(), parts.next())
            && let Ok(task) = task.parse::<usize>()
        {
            tasks.insert(task, state.to_string());
        }
    }
    Ok(Some(tasks))
}

/// Cancels job `id` (all its tasks).
pub fn scancel(id: &str) -> Result<()> {
    let out = run("scancel", &[id.to_string()])?;
    if out.status.success() {
        Ok(())
    } else {
        Err(Error::run(format!("scancel {id} failed: {}", stderr(&out))))
    }
}
