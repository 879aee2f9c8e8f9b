//! Attack: the bundled presets and polars mutated at random (numbers made extreme or nonsense, lines deleted,
//! repeated, swapped, truncated, bytes spoiled, keys renamed), and command lines built at random from the
//! options and values a hostile but fair user would type. Every case runs the real program under a time and a
//! memory bound and must exit 0, 1 or 2 with no panic; every exit-2 message must name the file, the line and
//! the key (a preset or polar), or the option (the command line).
//!
//! The generator is seeded, so a case that fails is replayed by its number. The suite runs `ATTACK_PRESETS`
//! and `ATTACK_COMMANDS` cases (120 and 60 here); `cargo test --release --test attack -- --ignored` runs the
//! 2000 and 400 of the reliability note.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

/// Time a case may take [s] and memory it may map [KiB].
const CASE_SECONDS: f64 = 90.0;
const MEMORY_KIB: u64 = 6 << 20;

/// A small, seeded generator (xorshift64*): the same seed, the same cases.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Values a number may be replaced by.
const EXTREMES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "1e-300",
    "99999999999999999999",
    "-0",
    "0.5",
    "1e6",
    "-45",
    "3600",
    "\"x\"",
    "[]",
    "{}",
    "true",
    "2",
    "1e-4",
];
/// Lines that may be inserted.
const GARBAGE: &[&str] = &[
    "[x]",
    "= 1",
    "a = [1, 2",
    "key = \"str\"",
    "[[t]]",
    "x = { y = 1 }",
    "name = 5",
    "[start]",
    "points = [[1e308, 1e308]]",
    "times_s = [-1]",
    "\u{0}",
    "[parameters]\nD9 = { start = 1, min = 0, max = 2 }",
    "[dynamics]\nmodel = \"6dof\"",
    "[dynamics]\nmodel = \"7dof\"",
    "[dynamics.pilot]\ndelay_s = -1",
    "[dynamics]\ntime_step_s = 1e-9",
    "[gear.wheels]\nnose_from_hub_m = -3",
    "[[tail.surfaces]]",
];

/// `text` mutated one to three times.
fn mutate(text: &str, rng: &mut Rng) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(3) {
        let s = String::from_utf8_lossy(&bytes).to_string();
        let mut lines: Vec<String> = s.lines().map(String::from).collect();
        if lines.is_empty() {
            lines.push(String::new());
        }
        let i = rng.below(lines.len());
        match rng.below(10) {
            0..=3 => {
                // A number replaced: the commonest attack, on the values the checks are for.
                let numbers: Vec<(usize, usize, usize)> = lines
                    .iter()
                    .enumerate()
                    .flat_map(|(k, l)| number_spans(l).into_iter().map(move |(a, b)| (k, a, b)))
                    .collect();
                if let Some(&(k, a, b)) = numbers.get(rng.below(numbers.len())) {
                    let v = rng.pick(EXTREMES);
                    lines[k].replace_range(a..b, v);
                }
            }
            4 => {
                lines.remove(i);
            }
            5 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            6 => {
                let j = rng.below(lines.len());
                lines.swap(i, j);
            }
            7 => lines.insert(i, rng.pick(GARBAGE).to_string()),
            8 => {
                if let Some(eq) = lines[i].find('=') {
                    lines[i].insert_str(eq, "_x");
                }
            }
            _ => {
                let mut b = lines.join("\n").into_bytes();
                if !b.is_empty() {
                    let at = rng.below(b.len());
                    if rng.below(2) == 0 {
                        b.truncate(at);
                    } else {
                        b[at] = *rng.pick(&[0xFF, 0x00, b'"', b'[']);
                    }
                }
                bytes = b;
                continue;
            }
        }
        bytes = (lines.join("\n") + "\n").into_bytes();
    }
    bytes
}

/// Byte ranges of the numbers in a line (outside comments).
fn number_spans(line: &str) -> Vec<(usize, usize)> {
    let code = line.split('#').next().unwrap_or("");
    let b = code.as_bytes();
    let mut spans = Vec::new();
    let mut k = 0;
    while k < b.len() {
        let starts =
            b[k].is_ascii_digit() || (b[k] == b'-' && b.get(k + 1).is_some_and(u8::is_ascii_digit));
        let inside_word =
            k > 0 && (b[k - 1].is_ascii_alphanumeric() || b[k - 1] == b'_' || b[k - 1] == b'.');
        if starts && !inside_word {
            let start = k;
            k += 1;
            while k < b.len() && (b[k].is_ascii_alphanumeric() || b"+-._".contains(&b[k])) {
                k += 1;
            }
            spans.push((start, k));
        } else {
            k += 1;
        }
    }
    spans
}

/// What one case did.
struct Outcome {
    case: String,
    code: Option<i32>,
    stderr: String,
    seconds: f64,
}

/// Runs `args` under the bounds: bash sets the memory limit and execs the program.
fn run_case(case: String, args: &[String], cwd: &Path) -> Outcome {
    let quoted: Vec<String> = args
        .iter()
        .map(|a| format!("'{}'", a.replace('\'', "'\\''")))
        .collect();
    let script = format!(
        "ulimit -v {MEMORY_KIB}; exec '{}' {}",
        bin().display(),
        quoted.join(" ")
    );
    let (o, took) = run_bounded(
        Command::new("bash").args(["-c", &script]).current_dir(cwd),
        CASE_SECONDS,
    );
    Outcome {
        case,
        code: o.status.code(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        seconds: took.as_secs_f64(),
    }
}

/// Whether an exit-2 message names the file, the line and the key: `FILE:LINE[:COL]: ` then a `key`.
fn names_file_line_and_key(message: &str) -> bool {
    let body = gyrolab_line(message).trim_start_matches("gyrolab: ");
    let mut parts = body.splitn(3, ':');
    let (file, line) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
    !file.is_empty()
        && !line.is_empty()
        && line.chars().all(|c| c.is_ascii_digit())
        && body.contains('`')
}

/// Whether an exit-2 message about a command line names what to fix: the option or argument (clap quotes it,
/// on its first line or the next), a value in a file with its line and key, or a file that cannot be read at
/// all (which has no line to name).
fn names_what_to_fix(message: &str) -> bool {
    if message.starts_with("error:") {
        let head: String = message.lines().take(2).collect::<Vec<_>>().join(" ");
        return head.contains('\'') || head.contains("--") || head.contains('<');
    }
    let body = gyrolab_line(message).trim_start_matches("gyrolab: ");
    names_file_line_and_key(message)
        || body.starts_with("--")
        || body.contains(" --")
        || body.contains(": cannot read")
        || body.contains("output folder")
        || body.contains(": --")
}

/// The line of a message that gyrolab wrote.
fn gyrolab_line(message: &str) -> &str {
    message
        .lines()
        .find(|l| l.starts_with("gyrolab: "))
        .unwrap_or("")
}

/// The files a preset case starts from: (what, path), the polar last.
fn originals() -> Vec<(&'static str, PathBuf)> {
    vec![
        ("classic", repo().join("presets/classic.toml")),
        ("jump", repo().join("presets/jump.toml")),
        ("aircraft", repo().join("presets/aircraft/g600.toml")),
        (
            "polar",
            repo().join("assets/airfoils/naca8h12_re1.0e6_m0.21.pol"),
        ),
    ]
}

/// Preset case `n`: one of the study, aircraft or polar files mutated, the study flown (or swept, or trimmed).
fn preset_case(n: u64, root: &Path) -> Outcome {
    let mut rng = Rng::new(n);
    let dir = root.join(format!("p{n}"));
    std::fs::create_dir_all(&dir).unwrap();
    let files = originals();
    let what = files[rng.below(files.len())].0;
    let (study_path, aircraft_path, polar) = (
        dir.join("study.toml"),
        dir.join("aircraft.toml"),
        dir.join("polar.pol"),
    );
    // The study names this aircraft, whose first blade polar is this copy.
    let study_original = if what == "jump" {
        &files[1].1
    } else {
        &files[0].1
    };
    let mut study = std::fs::read_to_string(study_original)
        .unwrap()
        .replace(
            "\"aircraft/g600.toml\"",
            &format!("{:?}", aircraft_path.display().to_string()),
        )
        .into_bytes();
    let mut aircraft = aircraft_text()
        .replace(
            &format!("{:?}", files[3].1.display().to_string()),
            &format!("{:?}", polar.display().to_string()),
        )
        .into_bytes();
    let mut polar_text = std::fs::read(&files[3].1).unwrap();
    let target = match what {
        "aircraft" => &mut aircraft,
        "polar" => &mut polar_text,
        _ => &mut study,
    };
    *target = mutate(&String::from_utf8_lossy(target), &mut rng);
    std::fs::write(&study_path, study).unwrap();
    std::fs::write(&aircraft_path, aircraft).unwrap();
    std::fs::write(&polar, polar_text).unwrap();
    let (s, o) = (
        study_path.display().to_string(),
        dir.join("out").display().to_string(),
    );
    let args: Vec<String> = match rng.below(10) {
        0 => vec![
            "--headless",
            "sweep",
            &s,
            "--out",
            &o,
            "--param",
            "D1=1:8:3",
        ]
        .into_iter()
        .map(String::from)
        .collect(),
        // --modes: the 6-DOF trim and its linear model as well.
        1 => vec![
            "--headless",
            "trim",
            &s,
            "--out",
            &o,
            "--speeds",
            "15:40:5",
            "--modes",
        ]
        .into_iter()
        .map(String::from)
        .collect(),
        // The 6-DOF model reads the aircraft's body, head, tail and wheel tables.
        2 | 3 => vec![
            "--headless",
            "simulate",
            &s,
            "--out",
            &o,
            "--dynamics",
            "6dof",
        ]
        .into_iter()
        .map(String::from)
        .collect(),
        _ => vec!["--headless", "simulate", &s, "--out", &o]
            .into_iter()
            .map(String::from)
            .collect(),
    };
    let outcome = run_case(format!("preset case {n} ({what}): {args:?}"), &args, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    outcome
}

/// Command-line case `n`: a well-formed command of a random subcommand, then none to three spoilings (a value
/// replaced by a bad one, an option dropped, repeated or made up, the order shuffled).
fn command_case(n: u64, root: &Path) -> Outcome {
    let mut rng = Rng::new(n ^ 0xC0FF_EE00);
    let dir = root.join(format!("c{n}"));
    std::fs::create_dir_all(&dir).unwrap();
    let a_file = dir.join("a-file");
    std::fs::write(&a_file, "x").unwrap();
    let out = dir.join("out").display().to_string();
    let rrd = dir.join("run.rrd").display().to_string();
    let bad_paths = [
        "/".to_string(),
        "/dev/null".into(),
        a_file.display().to_string(),
        dir.display().to_string(),
        String::new(),
        "presets/nope.toml".into(),
        "/dev/zero".into(),
        "README.md".into(),
    ];
    let bad_numbers = [
        "0",
        "-2",
        "1e308",
        "-1e308",
        "nan",
        "inf",
        "abc",
        "",
        "-0",
        "1e-300",
        "99999999999",
        "-45",
        "1,2",
        "0x10",
        "--",
    ];
    let preset = repo()
        .join(rng.pick(&["presets/classic.toml", "presets/jump.toml"]))
        .display()
        .to_string();
    let sub = *rng.pick(&[
        "simulate", "simulate", "optimize", "sweep", "trim", "rotor", "rotor", "bogus",
    ]);
    // (option, value) pairs of a command that works.
    let mut options: Vec<(String, Option<String>)> = match sub {
        "simulate" => vec![
            ("--out".into(), Some(out.clone())),
            (
                "--set".into(),
                Some(format!("F2={}", rng.pick(&["2", "3", "4.5", "-0.5"]))),
            ),
        ],
        "optimize" => vec![
            ("--out".into(), Some(out.clone())),
            ("--set".into(), Some("D1=3".into())),
        ],
        "sweep" => vec![
            ("--out".into(), Some(out.clone())),
            (
                "--param".into(),
                Some(format!("D1={}", rng.pick(&["2:6:3", "1:15:4", "4:4:1"]))),
            ),
        ],
        "trim" => vec![
            ("--out".into(), Some(out.clone())),
            (
                "--speeds".into(),
                Some(rng.pick(&["15:40:5", "20:30:2.5", "30:30:1"]).to_string()),
            ),
        ],
        "rotor" => vec![
            ("--rpm".into(), Some("380".into())),
            (
                "--collective".into(),
                Some(rng.pick(&["3", "-2", "0", "8"]).to_string()),
            ),
            (
                "--shaft".into(),
                Some(rng.pick(&["10", "-5", "0"]).to_string()),
            ),
            ("--airspeed".into(), Some("25".into())),
            (
                "--height".into(),
                Some(rng.pick(&["3", "0", "100"]).to_string()),
            ),
        ],
        _ => vec![("--out".into(), Some(out.clone()))],
    };
    if matches!(sub, "simulate" | "optimize") && rng.below(4) == 0 {
        options.push(("--rrd".into(), Some(rrd.clone())));
    }
    if matches!(sub, "simulate" | "optimize" | "sweep") && rng.below(3) == 0 {
        options.push((
            "--dynamics".into(),
            Some(rng.pick(&["6dof", "3dof"]).to_string()),
        ));
    }
    let mut positional = Some(preset);
    for _ in 0..*rng.pick(&[0, 0, 1, 1, 2, 3]) {
        match rng.below(8) {
            0 | 1 => {
                // A value made bad.
                let k = rng.below(options.len().max(1));
                if let Some((name, value)) = options.get_mut(k) {
                    let bad = if name == "--out" || name == "--rrd" {
                        rng.pick(&bad_paths).clone()
                    } else if name == "--set" || name == "--param" {
                        let v = rng.pick(&bad_numbers);
                        match rng.below(3) {
                            0 => format!("D1={v}"),
                            1 => format!("X9={v}:{v}:3"),
                            _ => {
                                format!("F1=1:{v}:{}", rng.pick(&["3", "0", "1000000000000", "x"]))
                            }
                        }
                    } else if name == "--speeds" {
                        format!(
                            "{}:{}:{}",
                            rng.pick(&bad_numbers),
                            rng.pick(&bad_numbers),
                            rng.pick(&bad_numbers)
                        )
                    } else {
                        rng.pick(&bad_numbers).to_string()
                    };
                    *value = Some(bad);
                }
            }
            2 => {
                if !options.is_empty() {
                    options.remove(rng.below(options.len()));
                }
            }
            3 => {
                if let Some(o) = options.get(rng.below(options.len().max(1))).cloned() {
                    options.push(o);
                }
            }
            4 => options.push((
                rng.pick(&[
                    "--bogus",
                    "-x",
                    "--fidelity",
                    "--dynamics",
                    "--field-times",
                    "--fields",
                    "--viewer=1",
                ])
                .to_string(),
                Some(rng.pick(&bad_numbers).to_string()),
            )),
            5 => positional = Some(rng.pick(&bad_paths).clone()),
            6 => positional = None,
            _ => {
                let (i, j) = (
                    rng.below(options.len().max(1)),
                    rng.below(options.len().max(1)),
                );
                if i < options.len() && j < options.len() {
                    options.swap(i, j);
                }
            }
        }
    }
    let mut args: Vec<String> = Vec::new();
    if rng.below(12) > 0 {
        args.push("--headless".into());
    }
    args.push(sub.into());
    args.extend(positional);
    for (name, value) in options {
        args.push(name);
        args.extend(value);
    }
    // In the case's own folder: a relative output path lands there, never in the repository.
    let outcome = run_case(format!("command case {n}: {args:?}"), &args, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    outcome
}

/// Runs `count` cases of `case` on two threads and checks every outcome by `rule` (which exit-2 messages name
/// what to fix); returns them.
fn attack(
    name: &str,
    count: u64,
    case: fn(u64, &Path) -> Outcome,
    rule: fn(&str) -> bool,
) -> Vec<Outcome> {
    let root = scratch(name);
    let next = Mutex::new(0u64);
    let outcomes = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let n = {
                        let mut k = next.lock().unwrap();
                        *k += 1;
                        *k
                    };
                    if n > count {
                        return;
                    }
                    let o = case(n, &root);
                    outcomes.lock().unwrap().push(o);
                }
            });
        }
    });
    let _ = std::fs::remove_dir_all(&root);
    let outcomes = outcomes.into_inner().unwrap();
    let mut exits = [0usize; 3];
    let (mut named, mut bad) = (0usize, Vec::new());
    for o in &outcomes {
        let panicked = o.stderr.contains("panicked") || o.stderr.contains("internal error");
        match o.code {
            Some(c @ 0..=2) if !panicked => exits[c as usize] += 1,
            _ => bad.push(format!("{}: exit {:?}: {}", o.case, o.code, o.stderr)),
        }
        if o.code == Some(2) {
            if rule(&o.stderr) {
                named += 1;
            } else {
                eprintln!("unnamed: {}: {}", o.case, o.stderr.trim());
            }
        }
    }
    let slowest = outcomes.iter().map(|o| o.seconds).fold(0.0, f64::max);
    let share = named as f64 / exits[2].max(1) as f64;
    eprintln!(
        "{name}: {} cases: exit 0 {}, exit 1 {}, exit 2 {} ({named} = {:.1} % naming file, line and key or \
         the option); slowest {slowest:.1} s; {} panics, aborts or hangs",
        outcomes.len(),
        exits[0],
        exits[1],
        exits[2],
        100.0 * share,
        bad.len()
    );
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert!(
        share >= 0.98,
        "{name}: only {:.1} % of the exit-2 messages name what to fix",
        100.0 * share
    );
    outcomes
}

fn cases(var: &str, default: u64) -> u64 {
    std::env::var(var)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn mutated_presets_and_polars_never_panic_and_name_what_to_fix() {
    attack(
        "attack-presets",
        cases("ATTACK_PRESETS", 120),
        preset_case,
        names_file_line_and_key,
    );
}

#[test]
fn random_command_lines_never_panic_and_name_what_to_fix() {
    attack(
        "attack-commands",
        cases("ATTACK_COMMANDS", 60),
        command_case,
        names_what_to_fix,
    );
}

/// The counts of the reliability note: 2000 preset cases and 400 command lines.
#[test]
#[ignore]
fn the_full_attack() {
    attack(
        "attack-presets-full",
        2000,
        preset_case,
        names_file_line_and_key,
    );
    attack("attack-commands-full", 400, command_case, names_what_to_fix);
}
