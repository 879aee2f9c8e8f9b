//! A study's `[cluster]` table: whether its batches of flights are flown on this machine or sent to a Slurm
//! cluster, and how (the executor itself is `crate::slurm`).

use crate::bounds::{Bound, Bounded, parse_finite};
use serde::Deserialize;
use std::path::PathBuf;

/// Where a study's flights are flown.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ExecutorKind {
    /// On this process's threads.
    #[default]
    Local,
    /// As the tasks of Slurm job arrays, one per batch.
    Slurm,
}

/// The `[cluster]` table (`--cluster KEY=VALUE` overrides its keys).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cluster {
    #[serde(default)]
    pub executor: ExecutorKind,
    /// The Slurm partition (none: the cluster's default).
    #[serde(default)]
    pub partition: Option<String>,
    /// Each task's time limit [min] (`sbatch --time`).
    #[serde(default = "default_time_limit")]
    pub time_limit_min: f64,
    /// Cores each flight's task asks for (`--cpus-per-task`).
    #[serde(default = "one")]
    pub cpus_per_flight: u32,
    /// A folder every node sees, for the tasks' files (none: `gyrolab-slurm` beside the study's preset, which
    /// the nodes must see anyway to read it).
    #[serde(default)]
    pub shared_dir: Option<PathBuf>,
    /// How many times a task that failed for a reason of the cluster's (killed, preempted, a node lost) is
    /// sent again before its flight counts as failed.
    #[serde(default = "default_retries")]
    pub retries: u32,
    /// The gyrolab program the tasks run (none: this one; it must be at the same path on the nodes).
    #[serde(default)]
    pub program: Option<PathBuf>,
}

fn default_time_limit() -> f64 {
    60.0
}
fn one() -> u32 {
    1
}
fn default_retries() -> u32 {
    2
}

impl Default for Cluster {
    fn default() -> Self {
        Cluster {
            executor: ExecutorKind::Local,
            partition: None,
            time_limit_min: default_time_limit(),
            cpus_per_flight: one(),
            shared_dir: None,
            retries: default_retries(),
            program: None,
        }
    }
}

/// The keys `--cluster` takes.
pub const CLUSTER_KEYS: [&str; 7] = [
    "executor",
    "partition",
    "time_limit_min",
    "cpus_per_flight",
    "shared_dir",
    "retries",
    "program",
];

impl Cluster {
    /// Sets one key from its text (a `--cluster KEY=VALUE` option); the ranges are checked by `bounds`.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let number = || parse_finite(value);
        let whole = || {
            value
                .trim()
                .parse::<u32>()
                .map_err(|_| format!("`{value}` is not a whole number"))
        };
        let text = || {
            let v = value.trim();
            (!v.is_empty())
                .then(|| v.to_string())
                .ok_or_else(|| "an empty value".to_string())
        };
        match key {
            "executor" => {
                self.executor = match value.trim() {
                    "local" => ExecutorKind::Local,
                    "slurm" => ExecutorKind::Slurm,
                    other => return Err(format!("`{other}`: expected local or slurm")),
                }
            }
            "partition" => self.partition = Some(text()?),
            "time_limit_min" => self.time_limit_min = number()?,
            "cpus_per_flight" => self.cpus_per_flight = whole()?,
            "shared_dir" => self.shared_dir = Some(PathBuf::from(text()?)),
            "retries" => self.retries = whole()?,
            "program" => self.program = Some(PathBuf::from(text()?)),
            other => {
                return Err(format!(
                    "no key `{other}` (the keys are {})",
                    CLUSTER_KEYS.join(", ")
                ));
            }
        }
        Ok(())
    }

    /// Whole minutes of each task's time limit, at least one.
    pub fn minutes(&self) -> u64 {
        (self.time_limit_min.ceil() as u64).max(1)
    }
}

impl Bounded for Cluster {
    fn bounds(&self) -> Vec<Bound> {
        vec![
            Bound::new("time_limit_min", self.time_limit_min, 1.0, 10_080.0, "min"),
            Bound::new(
                "cpus_per_flight",
                f64::from(self.cpus_per_flight),
                1.0,
                256.0,
                "cores",
            ),
            Bound::new("retries", f64::from(self.retries), 0.0, 10.0, ""),
        ]
    }
}
