//! Flights on a real Slurm cluster (`--executor slurm`): an optimization and a sweep give what they give here,
//! bit for bit; a stop cancels the jobs (none left in `squeue`); a task that fails is sent again.
//!
//! They need a cluster, so they run only when `GYROLAB_SLURM_TESTS=1` (`.ci/run` starts a single-node one on
//! the machine and sets it; by hand: `scripts/slurm_local.sh start`, then
//! `GYROLAB_SLURM_TESTS=1 cargo test --release --test slurm`). Without the switch each test says it was skipped.
//! They share the one cluster, so they take turns.

mod common;

use common::{aircraft_text, gyrolab, gyrolab_command, scratch, stderr, write_script, write_study};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::time::{Duration, Instant};

static CLUSTER: Mutex<()> = Mutex::new(());

/// Whether the Slurm tests are switched on (else the test says so and passes by doing nothing).
fn cluster_on(test: &str) -> bool {
    let on = std::env::var("GYROLAB_SLURM_TESTS").is_ok_and(|v| v == "1");
    if !on {
        eprintln!("{test}: skipped (set GYROLAB_SLURM_TESTS=1 with a Slurm cluster up)");
    }
    on
}

/// A short classic optimization (three iterations) in `dir`.
fn short_study(dir: &Path) -> PathBuf {
    write_study(dir, &aircraft_text(), |t| {
        t + "\n[optimizer]\nmax_iterations = 3\n"
    })
}

fn slurm_args(shared: &Path) -> Vec<String> {
    vec![
        "--executor".into(),
        "slurm".into(),
        "--cluster".into(),
        format!("shared_dir={}", shared.display()),
    ]
}

fn run(args: &[String]) -> std::process::Output {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    gyrolab(&args)
}

/// result.json without its wall times.
fn result(out: &Path) -> Value {
    common::result_without_wall_times(out)
}

/// The jobs of gyrolab's still in the queue.
fn gyrolab_jobs() -> Vec<String> {
    let out = Command::new("squeue")
        .args(["-h", "-o", "%i %j"])
        .output()
        .expect("squeue runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.contains("gyrolab-"))
        .map(str::to_string)
        .collect()
}

/// Both ways of taking gradients: the flights that carry theirs (asked with `--point gradient`, their gradients
/// read back from point.json) and the difference points (wide batches).
#[test]
fn an_optimization_on_the_cluster_is_the_local_one() {
    if !cluster_on("an_optimization_on_the_cluster_is_the_local_one") {
        return;
    }
    let _turn = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    for (gradient, least) in [("analytic", 5), ("differences", 10)] {
        let dir = scratch(&format!("slurm-optimize-{gradient}"));
        let study = write_study(&dir, &aircraft_text(), |t| {
            t + &format!("\n[optimizer]\nmax_iterations = 3\ngradient = \"{gradient}\"\n")
        });
        let base = |out: &str| -> Vec<String> {
            vec![
                "--headless".into(),
                "optimize".into(),
                study.display().to_string(),
                "--out".into(),
                dir.join(out).display().to_string(),
            ]
        };
        let local = run(&base("local"));
        assert!(local.status.success(), "{}", stderr(&local));
        let mut args = base("slurm");
        args.extend(slurm_args(&dir.join("shared")));
        let on_cluster = run(&args);
        assert!(on_cluster.status.success(), "{}", stderr(&on_cluster));
        let (a, b) = (result(&dir.join("local")), result(&dir.join("slurm")));
        assert!(a["evaluations_total"].as_u64().unwrap() > least, "{a}");
        assert_eq!(a["gradient_source"], gradient, "{a}");
        assert_eq!(
            a, b,
            "the cluster's optimization differs from the local one ({gradient})"
        );
        assert!(gyrolab_jobs().is_empty(), "{:?}", gyrolab_jobs());
    }
}

#[test]
fn a_sweep_on_the_cluster_is_the_local_one_and_a_lost_task_is_sent_again() {
    if !cluster_on("a_sweep_on_the_cluster_is_the_local_one_and_a_lost_task_is_sent_again") {
        return;
    }
    let _turn = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("slurm-sweep");
    let study = short_study(&dir);
    // The tasks run this wrapper: the very first one dies as a node's loss would kill it (no exit code
    // written: the script is killed with it); every run is counted.
    let calls = dir.join("calls");
    let wrapper = dir.join("flaky-gyrolab.sh");
    write_script(
        &wrapper,
        &format!(
            "#!/bin/bash\necho run >> {calls:?}\nif mkdir {once:?} 2>/dev/null; then kill -9 $PPID; exit 9; fi\nexec {bin:?} \"$@\"\n",
            once = dir.join("failed-once"),
            bin = common::bin(),
        ),
    );
    let base = |out: &str| -> Vec<String> {
        vec![
            "--headless".into(),
            "sweep".into(),
            study.display().to_string(),
            "--out".into(),
            dir.join(out).display().to_string(),
            "--param".into(),
            "D1=2:6:3".into(),
            "--param".into(),
            "F1=10:20:3".into(),
        ]
    };
    let local = run(&base("local"));
    assert!(local.status.success(), "{}", stderr(&local));
    let mut args = base("slurm");
    args.extend(slurm_args(&dir.join("shared")));
    args.extend(["--cluster".into(), format!("program={}", wrapper.display())]);
    let on_cluster = run(&args);
    assert!(on_cluster.status.success(), "{}", stderr(&on_cluster));
    let read = |out: &str| std::fs::read(dir.join(out).join("sweep.csv")).unwrap();
    assert_eq!(read("local"), read("slurm"), "the cluster's sweep differs");
    let runs = std::fs::read_to_string(&calls).unwrap().lines().count();
    assert_eq!(runs, 9 + 1, "9 points and the one task sent again");
    assert!(gyrolab_jobs().is_empty(), "{:?}", gyrolab_jobs());
}

#[test]
fn a_task_that_keeps_failing_is_a_failed_point() {
    if !cluster_on("a_task_that_keeps_failing_is_a_failed_point") {
        return;
    }
    let _turn = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("slurm-fail");
    let study = short_study(&dir);
    // Every task of D1 = 2 is killed (its arguments say which it is); one retry.
    let wrapper = dir.join("failing-gyrolab.sh");
    write_script(
        &wrapper,
        &format!(
            "#!/bin/bash\ncase \" $* \" in *' --set=D1=2 '*) echo 'lost' >&2; kill -9 $PPID; exit 9;; esac\nexec {bin:?} \"$@\"\n",
            bin = common::bin(),
        ),
    );
    let mut args: Vec<String> = [
        "--headless",
        "sweep",
        study.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--param",
        "D1=2:4:2",
    ]
    .map(String::from)
    .to_vec();
    args.extend(slurm_args(&dir.join("shared")));
    args.extend([
        "--cluster".into(),
        format!("program={}", wrapper.display()),
        "--cluster".into(),
        "retries=1".into(),
    ]);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("out/sweep.csv")).unwrap();
    assert!(
        csv.contains("the cluster's task failed 2 times"),
        "the point of D1 = 2 is failed after its retry:\n{csv}"
    );
    assert_eq!(csv.lines().count(), 3, "{csv}");
}

#[test]
fn a_stopped_run_leaves_no_job_in_the_queue() {
    if !cluster_on("a_stopped_run_leaves_no_job_in_the_queue") {
        return;
    }
    let _turn = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("slurm-cancel");
    let study = short_study(&dir);
    // A job that holds every core keeps the run's tasks queued.
    let blocker = Command::new("sbatch")
        .args([
            "--parsable",
            "--job-name=blocker",
            "--output=/dev/null",
            "--exclusive",
            "--wrap",
            "sleep 120",
        ])
        .output()
        .expect("sbatch runs");
    assert!(
        blocker.status.success(),
        "{}",
        String::from_utf8_lossy(&blocker.stderr)
    );
    let blocker = String::from_utf8_lossy(&blocker.stdout).trim().to_string();
    let mut args: Vec<String> = [
        "--headless",
        "optimize",
        study.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec();
    args.extend(slurm_args(&dir.join("shared")));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let mut cmd = gyrolab_command(&args);
    let child = cmd
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts");
    let since = Instant::now();
    while gyrolab_jobs().is_empty() {
        assert!(
            since.elapsed() < Duration::from_secs(60),
            "no job was submitted"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let _ = Command::new("scancel").arg(&blocker).status();
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert!(
        gyrolab_jobs().is_empty(),
        "jobs left after the stop: {:?}",
        gyrolab_jobs()
    );
    assert!(!dir.join("out/result.json").exists());
}

#[test]
fn a_task_that_flies_another_study_ends_the_run_and_a_whole_batch_leaves_no_files() {
    if !cluster_on("a_task_that_flies_another_study_ends_the_run_and_a_whole_batch_leaves_no_files")
    {
        return;
    }
    let _turn = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("slurm-foreign");
    let study = short_study(&dir);
    let sweep = |out: &str, extra: &[String]| {
        let mut args: Vec<String> = [
            "--headless",
            "sweep",
            study.to_str().unwrap(),
            "--out",
            dir.join(out).to_str().unwrap(),
            "--param",
            "D1=2:4:3",
        ]
        .map(String::from)
        .to_vec();
        args.extend(slurm_args(&dir.join("shared")));
        args.extend_from_slice(extra);
        run(&args)
    };
    // A whole batch: its folder and the run's are gone.
    let o = sweep("good", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(dir.join("shared")).unwrap().collect();
    assert!(left.is_empty(), "files left in the shared folder: {left:?}");
    // Nodes that fly another day (a headwind the study does not have) are caught by the study's checksum.
    let wrapper = dir.join("windy-gyrolab.sh");
    write_script(
        &wrapper,
        &format!(
            "#!/bin/bash\nexec {bin:?} \"$@\" --condition headwind_mps=3\n",
            bin = common::bin()
        ),
    );
    let o = sweep(
        "foreign",
        &["--cluster".into(), format!("program={}", wrapper.display())],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("flew another study than this run's"), "{e}");
    assert!(!dir.join("foreign/sweep.csv").exists());
    assert!(gyrolab_jobs().is_empty(), "{:?}", gyrolab_jobs());
}
