//! The workbench driven as a user drives it (egui_kittest): pick a preset, press Simulate, drag a handle, undo,
//! optimize, stop, drop a broken preset on the window. The numbers it shows are checked against the headless
//! study, which the rest of the suite checks against physics.

mod common;

use common::scratch;
use egui::{Key, Modifiers, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gyrolab::app::document::Document;
use gyrolab::app::playback::Layout;
use gyrolab::app::results::Latest;
use gyrolab::app::{Memory, Rerun, Tab, Workbench};
use gyrolab::control::{Assist, Curve, TrainerSpec};
use gyrolab::optim::StopReason;
use gyrolab::study::Fidelity;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn presets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("presets")
}

/// The window on the classic takeoff, 1440 × 900 points.
fn workbench() -> Harness<'static, Workbench> {
    let mut app = Workbench::new(Memory::default(), &presets());
    app.open(&presets().join("classic.toml"));
    let mut h = Harness::builder()
        .with_size([1440.0, 900.0])
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    h.run_ok();
    h
}

/// Steps frames until `done` holds (the runs are on other threads); five minutes at most.
fn wait_for(h: &mut Harness<Workbench>, what: &str, done: impl Fn(&Workbench) -> bool) {
    let start = Instant::now();
    loop {
        h.step();
        if done(h.state()) {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    h.run_ok();
}

fn wait_for_preview(h: &mut Harness<Workbench>) {
    wait_for(h, "the preview", |w| {
        !w.preview.is_busy() && w.preview.latest.is_some()
    });
}

/// A click where the pointer rests: moved there, pressed and released in frames of their own (a plot reads
/// where its click was from the pointer's position).
fn click_at(h: &mut Harness<Workbench>, at: Pos2) {
    h.hover_at(at);
    h.run_ok();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Modifiers::NONE,
        });
        h.run_ok();
    }
}

fn params(h: &Harness<Workbench>) -> Vec<f64> {
    h.state().doc.as_ref().unwrap().draft.params.clone()
}

#[test]
fn picking_a_scenario_and_simulating_shows_the_flight() {
    let mut h = workbench();
    h.get_by_label("Scenario").click();
    h.run_ok();
    h.get_by_label("Jump takeoff").click();
    h.run_ok();
    let doc = h.state().doc.as_ref().unwrap();
    assert_eq!(doc.loaded().name, "Jump takeoff");

    h.get_by_label("Simulate").click();
    wait_for(&mut h, "the simulation", |w| !w.is_running());
    assert_eq!(
        h.state().memory.tab,
        Tab::Playback,
        "a run opens its playback"
    );
    h.get_by_label("Results").click();
    h.run_ok();
    let Some(Latest::Simulation { evaluation, .. }) = &h.state().results.latest else {
        panic!("no simulation result: {:?}", h.state().error);
    };
    // The window flies exactly what the headless command flies.
    let study = gyrolab::load_study(&presets().join("jump.toml")).unwrap();
    let expected = study.evaluate(&study.parameter_values()).unwrap();
    assert_eq!(evaluation.objective_m, expected.objective_m);
    let heading = format!("Simulation (BET): H(100 m) = {:.3} m", expected.objective_m);
    h.get_by_label(&heading);
}

#[test]
fn dragging_the_ramp_handle_sets_d1_and_f1_and_undo_takes_it_back() {
    let mut h = workbench();
    wait_for_preview(&mut h);
    let start = params(&h);
    assert_eq!(start, vec![4.0, 16.0, 3.0]);
    let transform = h
        .state()
        .editor
        .transforms
        .iter()
        .find(|(c, _)| *c == Curve::PhiR)
        .map(|(_, t)| *t)
        .expect("the φ_R plot is drawn");
    let at = |t: f64, v: f64| transform.position_from_point(&egui_plot::PlotPoint::new(t, v));
    let (from, to): (Pos2, Pos2) = (at(4.0, 16.0), at(6.0, 12.0));
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=8 {
        h.hover_at(from.lerp(to, k as f32 / 8.0));
        h.step();
    }
    h.drop_at(to);
    h.step();
    h.run_ok();

    // One screen point is about 0.02 s and 0.05 deg at this size; the handle snaps to 0.01.
    let moved = params(&h);
    assert!((moved[0] - 6.0).abs() < 0.05, "D1 = {}", moved[0]);
    assert!((moved[1] - 12.0).abs() < 0.1, "F1 = {}", moved[1]);
    assert_eq!(moved[2], start[2], "F2 is not on this handle");
    // The numeric field follows the handle, and the preview flies the new procedure.
    h.get_by_value(&format!("D1 = {:.2} s", moved[0]));
    wait_for_preview(&mut h);
    let flown = h.state().preview.latest.as_ref().unwrap();
    assert_eq!(flown.params, moved);
    let study = gyrolab::load_study(&presets().join("classic.toml")).unwrap();
    let expected = study.evaluate(&moved).unwrap().objective_m;
    assert_eq!(flown.result.as_ref().unwrap().objective_m, expected);

    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert_eq!(
        params(&h),
        start,
        "undo restores the procedure before the drag"
    );
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run_ok();
    assert_eq!(params(&h), moved, "redo replays the drag");
}

#[test]
fn optimizing_improves_the_objective_and_the_table_shows_it() {
    let mut h = workbench();
    h.get_by_label("Optimize").click();
    h.step();
    assert!(h.state().is_running());
    wait_for(&mut h, "the optimization", |w| !w.is_running());
    let Some(Latest::Optimization {
        optimization: o, ..
    }) = &h.state().results.latest
    else {
        panic!("no optimization result: {:?}", h.state().error);
    };
    let (start, end) = (o.initial.objective_m, o.optimized.objective_m);
    assert!(end > start + 1.0, "H(X) {start} -> {end}");
    let values: Vec<f64> = o.outcome.iterations.iter().map(|it| it.value).collect();
    assert!(values.windows(2).all(|w| w[1] >= w[0]), "{values:?}");
    assert!(o.optimized.feasible);
    let optimum = o.optimized.params.clone();
    // The playback shows the optimum with the start beside it.
    let w = h.state();
    assert_eq!(w.memory.tab, Tab::Playback);
    let name = |i: Option<usize>| i.map(|i| w.results.flights[i].name.clone());
    assert_eq!(name(w.playback.main).as_deref(), Some("optimized 1 (BET)"));
    assert_eq!(name(w.playback.other).as_deref(), Some("start 1 (BET)"));
    h.get_by_label("Results").click();
    h.run_ok();
    h.get_by_label_contains(&format!("{start:.3} m to {end:.3} m"));
    // The comparison pairs the start and the optimum.
    h.get_by_label("Compare").click();
    h.run_ok();
    for flight in ["start 1 (BET)", "optimized 1 (BET)"] {
        assert!(
            h.query_all_by_label(flight).count() >= 1,
            "{flight} is listed"
        );
    }
    // Taking the optimum into the editor makes it the draft.
    h.get_by_label("Results").click();
    h.run_ok();
    h.get_by_label("Use the optimized procedure in the editor")
        .click();
    h.run_ok();
    assert_eq!(params(&h), optimum);
    // Another takeoff's editor has other parameters: the optimum is not offered there.
    h.state_mut().open(&presets().join("jump.toml"));
    h.get_by_label("Results").click();
    h.run_ok();
    assert!(
        h.query_by_label("Use the optimized procedure in the editor")
            .is_none()
    );
}

#[test]
fn stop_ends_an_optimization_with_the_best_procedure_found() {
    let mut h = workbench();
    h.state_mut().open(&presets().join("jump.toml"));
    h.run_ok();
    h.get_by_label("Optimize").click();
    wait_for(&mut h, "two iterations", |w| {
        w.job
            .as_ref()
            .is_some_and(|j| j.progress.iterations.len() >= 3)
    });
    let asked = Instant::now();
    h.get_by_label("Stop").click();
    wait_for(&mut h, "the stop", |w| !w.is_running());
    eprintln!(
        "stopped {:.0} ms after Stop",
        asked.elapsed().as_secs_f64() * 1e3
    );
    let Some(Latest::Optimization {
        optimization: o, ..
    }) = &h.state().results.latest
    else {
        panic!("no result kept: {:?}", h.state().error);
    };
    assert_eq!(o.outcome.stop, StopReason::Cancelled);
    assert!(o.optimized.objective_m > o.initial.objective_m);
    // The best point found, which may be a line-search point beyond the last iteration.
    let last = o.outcome.iterations.last().unwrap().value;
    assert!(o.outcome.value >= last, "{} < {last}", o.outcome.value);
    assert_eq!(o.optimized.params, o.outcome.x);
}

/// A file dropped on the window.
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn a_malformed_preset_shows_its_error_and_changes_nothing() {
    let mut h = workbench();
    h.state_mut().doc.as_mut().unwrap().draft.params[0] = 5.0;
    h.run_ok();
    let dir = scratch("malformed");
    let bad = dir.join("broken.toml");
    let good = std::fs::read_to_string(presets().join("classic.toml")).unwrap();
    let line = 1 + good
        .lines()
        .position(|l| l.starts_with("target_distance_m"))
        .unwrap();
    let text = good.replace("target_distance_m = 200.0", "target_distance_m = \"far\"");
    std::fs::write(&bad, text).unwrap();

    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(bad.clone())));
    h.run_ok();
    let w = h.state();
    let error = w.error.as_ref().expect("an error is shown");
    let place = format!("broken.toml:{line}");
    assert!(error.contains(&place), "{error}");
    h.get_by_label_contains(&place);
    let doc = w.doc.as_ref().unwrap();
    assert!(doc.path.ends_with("classic.toml"), "the open study stays");
    assert_eq!(doc.draft.params, vec![5.0, 16.0, 3.0], "the edit stays");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_run_is_recorded_for_rerun_when_asked_and_exported_as_files() {
    let dir = scratch("record");
    let mut h = workbench();
    let rrd = dir.join("run.rrd");
    h.state_mut().memory.rerun = Rerun::File(rrd.clone());
    h.get_by_label("Simulate").click();
    wait_for(&mut h, "the simulation", |w| !w.is_running());
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);

    let out = dir.join("export");
    h.state_mut().export(&out);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert!(csv.starts_with("t_s,x_m,z_m"));
    let Some(Latest::Simulation { evaluation, .. }) = &h.state().results.latest else {
        panic!("no simulation");
    };
    assert_eq!(
        summary["objective_m"].as_f64(),
        Some(evaluation.objective_m)
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// A copy of the classic preset with its aircraft and airfoils, laid out as in the repository.
fn copy_of_classic(dir: &Path) -> PathBuf {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    for folder in ["presets/aircraft", "assets/airfoils"] {
        std::fs::create_dir_all(dir.join(folder)).unwrap();
        for f in std::fs::read_dir(repo.join(folder)).unwrap() {
            let f = f.unwrap().path();
            std::fs::copy(&f, dir.join(folder).join(f.file_name().unwrap())).unwrap();
        }
    }
    let path = dir.join("presets/classic.toml");
    std::fs::copy(repo.join("presets/classic.toml"), &path).unwrap();
    path
}

#[test]
fn a_typed_value_past_a_limit_is_shown_broken_and_ctrl_s_saves_it() {
    let dir = scratch("typed");
    let path = copy_of_classic(&dir);
    let mut h = workbench();
    h.state_mut().open(&path);
    h.run_ok();
    h.get_by_value("F1 = 16.00°").focus();
    h.run_ok();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.event(egui::Event::Text("24".into()));
    h.key_press(Key::Enter);
    h.run_ok();
    assert_eq!(params(&h)[1], 24.0);
    // F1 = 24° is inside its box but above φ_R max (20°) and, over D1 = 4 s, faster than λ₁ (20°/s: 6°/s).
    h.get_by_label("violated: F1 <= phi_r_max by 4.000");

    h.key_press_modifiers(Modifiers::COMMAND, Key::S);
    h.run_ok();
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    let saved = gyrolab::load_study(&path).unwrap();
    assert_eq!(saved.parameter_values(), vec![4.0, 24.0, 3.0]);
    assert!(!h.state().doc.as_ref().unwrap().is_modified());

    // The recent files list opens what it lists.
    h.state_mut().open(&presets().join("jump.toml"));
    h.run_ok();
    h.get_by_label(&path.display().to_string()).click();
    h.run_ok();
    assert_eq!(
        h.state().doc.as_ref().unwrap().loaded().parameter_values(),
        vec![4.0, 24.0, 3.0]
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_cfd_fidelity_flies_in_the_flow_on_the_background_thread() {
    // The classic study on a coarse grid of equal cells (6 per radius): a flight of some 20 s.
    let dir = scratch("cfd");
    let path = copy_of_classic(&dir);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(
        &path,
        format!("{text}\n[flow]\ncells_per_radius = 6\nstretch = 1.0\n"),
    )
    .unwrap();
    let mut h = workbench();
    h.state_mut().open(&path);
    h.run_ok();
    h.get_by_label("CFD").click();
    h.run_ok();
    h.get_by_label("Simulate").click();
    // The window keeps drawing while the coupled flight runs, and shows how far it has got.
    wait_for(&mut h, "the coupled flight to get going", |w| {
        w.job.as_ref().is_some_and(|j| {
            j.progress.distance_m > 10.0
                && j.progress.flow.as_ref().is_some_and(|(_, p)| p.len() == 2)
        })
    });
    // The results view shows the flow as the flight goes.
    h.get_by_label("Results").click();
    h.run_ok();
    h.get_by_label("symmetry plane (x right, z up)");
    // The playback follows the flight under way.
    h.get_by_label("Playback").click();
    h.run_ok();
    wait_for(&mut h, "the flight under way in the playback", |w| {
        w.playback.t > 0.5 || !w.is_running()
    });
    assert!(h.state().is_running(), "the flight is still under way");
    h.get_by_label("following the flight under way");
    wait_for(&mut h, "the coupled flight", |w| !w.is_running());
    h.get_by_label("Results").click();
    h.run_ok();
    let Some(Latest::Simulation {
        evaluation, flow, ..
    }) = &h.state().results.latest
    else {
        panic!("no result: {:?}", h.state().error);
    };
    assert!(
        flow.len() >= 2 && flow.iter().all(|(_, planes)| planes.len() == 2),
        "the flow's planes over the flight are kept with the result"
    );
    let heading = format!(
        "Simulation (CFD): H(200 m) = {:.3} m",
        evaluation.objective_m
    );
    let second = flow[1].0;
    // The results show the planes at the playback's time: the last sent at or before it.
    h.state_mut().playback.t = second + 0.01;
    h.run_ok();
    h.get_by_label(&format!(
        "Speed in the flow at t = {second:.1} s, the aircraft in white (click to enlarge)"
    ));
    h.get_by_label(&heading);
    // The flight is kept with its flow over time, which the playback draws behind the aircraft.
    let kept = h.state().results.flights.last().unwrap();
    assert!(kept.flow.len() >= 2, "{} pictures", kept.flow.len());
    assert!(kept.flow.windows(2).all(|w| w[1].0 > w[0].0));
    h.get_by_label("Compare").click();
    h.run_ok();
    assert!(h.query_all_by_label("simulation 1 (CFD)").count() >= 1);
}

#[test]
fn a_multi_fidelity_optimization_goes_on_with_cfd_and_shows_both_stages() {
    let dir = scratch("multi");
    let path = copy_of_classic(&dir);
    // A coarse flow grid and one iteration in it, with a fixed difference step: some 15 flights of 1.5 s.
    let text = std::fs::read_to_string(&path).unwrap();
    let without_fields = text.split("\n[fields]").next().unwrap();
    let coarse = "[flow]\ncells_per_radius = 3\nstretch = 1.0\nfuselage = false\npropeller = false\n\n\
         [optimizer]\ncfd_max_iterations = 1\nfd_step = 0.01\n";
    std::fs::write(&path, format!("{without_fields}\n{coarse}")).unwrap();
    let mut h = workbench();
    h.state_mut().open(&path);
    h.run_ok();
    h.get_by_label("BET then CFD").click();
    h.run_ok();
    h.get_by_label("Optimize").click();
    wait_for(&mut h, "the CFD stage", |w| {
        w.job
            .as_ref()
            .is_some_and(|j| j.progress.stage.as_ref().is_some_and(|s| s.index == 1))
    });
    h.run_ok();
    assert!(
        h.query_by_label_contains("CFD stage 2/2").is_some(),
        "the progress bar names the stage"
    );
    wait_for(&mut h, "the optimization", |w| !w.is_running());
    let Some(Latest::Optimization {
        optimization: o,
        history,
        ..
    }) = &h.state().results.latest
    else {
        panic!("no result: {:?}", h.state().error);
    };
    let stages = o.stages();
    assert_eq!(stages.len(), 2);
    assert_eq!(stages[0].fidelity, Fidelity::Bet);
    assert_eq!(o.fidelity, Fidelity::Cfd);
    assert_eq!(o.outcome.iterations[0].x, stages[0].optimized.params);
    // The history runs on through both stages.
    let counts: usize = stages.iter().map(|s| s.outcome.iterations.len()).sum();
    assert_eq!(history.len(), counts);
    assert!(
        history
            .windows(2)
            .all(|w| w[1].iteration == w[0].iteration + 1)
    );
    let heading = format!(
        "Optimization (CFD): H(200 m) {:.3} m to {:.3} m ({:+.3} m)",
        o.initial.objective_m,
        o.optimized.objective_m,
        o.optimized.objective_m - o.initial.objective_m
    );
    h.get_by_label("Results").click();
    h.run_ok();
    h.get_by_label(&heading);
    h.get_by_label("Compare").click();
    h.run_ok();
    for flight in ["start 1 (CFD)", "optimized 1 (CFD)"] {
        assert!(h.query_all_by_label(flight).count() >= 1, "{flight}");
    }
    let names: Vec<&str> = h
        .state()
        .results
        .flights
        .iter()
        .map(|f| f.name.as_str())
        .collect();
    assert!(names.contains(&"optimized 1, BET stage"), "{names:?}");
    std::fs::remove_dir_all(dir).unwrap();
}

// The document behind the editor: undo, and saving into the preset's own text.

#[test]
fn undo_and_redo_step_through_edits() {
    let dir = scratch("undo");
    let mut doc = Document::open(&copy_of_classic(&dir)).unwrap();
    let start = doc.draft.clone();
    doc.draft.params[0] = 6.0;
    doc.checkpoint();
    doc.draft.params[1] = 12.0;
    assert!(doc.can_undo() && !doc.can_redo());
    doc.undo();
    assert_eq!(doc.draft.params[0], 6.0);
    assert_eq!(doc.draft.params[1], start.params[1]);
    doc.undo();
    assert_eq!(doc.draft, start);
    doc.redo();
    doc.redo();
    assert_eq!(doc.draft.params[1], 12.0);
    assert!(!doc.can_redo());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn saving_keeps_comments_and_reloads_the_draft() {
    let dir = scratch("save");
    let path = copy_of_classic(&dir);
    let mut doc = Document::open(&path).unwrap();
    doc.draft.params = vec![5.5, 18.0, 4.25];
    doc.draft.target_distance_m = 180.0;
    doc.draft.optimizer.max_iterations = 7;
    // The Fly view's lesson: the stick on the head, the engine failing at 9.5 s or 4 m up.
    let lesson = TrainerSpec {
        assist: Assist::Lateral,
        engine_failure_s: Some(9.5),
        engine_failure_height_m: Some(4.0),
    };
    doc.draft.trainer = lesson;
    doc.save_as(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("# Classic takeoff"), "comments survive");
    let again = gyrolab::load_study(&path).unwrap();
    assert_eq!(again.parameter_values(), vec![5.5, 18.0, 4.25]);
    assert_eq!(again.setup.target_distance_m, 180.0);
    assert_eq!(again.optimizer.max_iterations, 7);
    assert_eq!(again.trainer, lesson);
    assert!(!doc.is_modified());
    doc.draft.trainer.engine_failure_s = None;
    doc.save_as(&path).unwrap();
    assert_eq!(
        gyrolab::load_study(&path).unwrap().trainer.engine_failure_s,
        None
    );

    // A copy in another folder still finds its aircraft.
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    doc.save_as(&elsewhere.join("copy.toml")).unwrap();
    assert!(gyrolab::load_study(&elsewhere.join("copy.toml")).is_ok());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_draft_the_loader_refuses_leaves_the_file_alone() {
    let dir = scratch("refuse");
    let path = copy_of_classic(&dir);
    let before = std::fs::read_to_string(&path).unwrap();
    let mut doc = Document::open(&path).unwrap();
    doc.draft.params[0] = 100.0; // outside D1's box
    let err = doc.save_as(&path).unwrap_err().to_string();
    assert!(err.contains("parameters.D1.start"), "{err}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), before);
    let leftovers = std::fs::read_dir(path.parent().unwrap()).unwrap().count();
    assert_eq!(leftovers, 2, "only classic.toml and aircraft/ remain");
    std::fs::remove_dir_all(dir).unwrap();
}

/// The conditions panel and the aircraft switch: the preview follows both (it flies what the headless study
/// flies with the same conditions and aircraft), and saving writes both into the preset.
#[test]
fn conditions_and_aircraft_reach_the_preview_and_the_saved_preset() {
    let dir = scratch("conditions");
    let path = copy_of_classic(&dir);
    let mut h = workbench();
    h.state_mut().open(&path);
    h.run_ok();
    h.get_by_label("Conditions of the day").click();
    h.run_ok();
    h.get_by_label("a gust (1 - cos over the runway)");
    wait_for_preview(&mut h);
    let calm = preview_height(&h);

    h.state_mut()
        .doc
        .as_mut()
        .unwrap()
        .draft
        .conditions
        .headwind_mps = 5.0;
    h.run_ok();
    wait_for_preview(&mut h);
    let mut expected = gyrolab::load_study(&path).unwrap();
    expected
        .set_conditions(&[("headwind_mps".into(), "5".into())])
        .unwrap();
    let headwind = preview_height(&h);
    assert_eq!(headwind, flown(&expected));
    assert!(headwind > calm + 1.0, "{calm} -> {headwind}");

    h.get_by_label("Aircraft").click();
    h.run_ok();
    h.get_by_label("AutoGyro Cavalon two-seat enclosed gyroplane")
        .click();
    h.run_ok();
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    wait_for_preview(&mut h);
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("aircraft/g600.toml", "aircraft/cavalon.toml");
    let mut cavalon =
        gyrolab::preset::study_from_text(gyrolab::preset::PresetText { path: &path, text })
            .unwrap();
    cavalon
        .set_conditions(&[("headwind_mps".into(), "5".into())])
        .unwrap();
    assert_eq!(preview_height(&h), flown(&cavalon));

    h.key_press_modifiers(Modifiers::COMMAND, Key::S);
    h.run_ok();
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    let saved = gyrolab::load_study(&path).unwrap();
    assert_eq!(saved.conditions.headwind_mps, 5.0);
    assert_eq!(saved.aircraft.name, cavalon.aircraft.name);
    assert_eq!(flown(&saved), flown(&cavalon));
    std::fs::remove_dir_all(dir).unwrap();
}

fn preview_height(h: &Harness<Workbench>) -> f64 {
    let latest = h.state().preview.latest.as_ref().expect("a preview");
    latest.result.as_ref().expect("it flew").objective_m
}

fn flown(study: &gyrolab::study::Study) -> f64 {
    study
        .evaluate(&study.parameter_values())
        .unwrap()
        .objective_m
}

/// The playback after a simulation: it opens on the flight, playing from the start at the frames' pace; Space pauses,
/// the arrow keys scrub (0.1 s, with Shift 1 s), Home and End go to the ends. Its time is the cursor of every
/// plot against time in the results, and a click on one of those plots moves the playback there.
#[test]
fn the_playback_plays_scrubs_and_is_the_plots_cursor() {
    let mut h = workbench();
    h.get_by_label("Simulate").click();
    wait_for(&mut h, "the simulation", |w| !w.is_running());
    assert_eq!(h.state().memory.tab, Tab::Playback);
    let end = match &h.state().results.latest {
        Some(Latest::Simulation { evaluation, .. }) => evaluation.trajectory.final_time(),
        _ => panic!("no simulation: {:?}", h.state().error),
    };
    // Playing: each frame moves the time on by the frame's time (capped at 0.1 s), times the speed (×1).
    assert!(h.state().playback.playing);
    h.state_mut().playback.seek(0.0);
    h.run_ok();
    h.get_by_label("Play").click();
    h.step();
    let t0 = h.state().playback.t;
    let mut frames = 0.0;
    for _ in 0..5 {
        h.step();
        frames += f64::from(h.ctx.input(|i| i.stable_dt)).min(0.1);
    }
    let played = h.state().playback.t - t0;
    assert!(
        played > 0.0 && (played - frames).abs() < 1e-6,
        "5 frames of {frames} s played {played} s"
    );
    h.key_press(Key::Space);
    h.run_ok();
    let paused = h.state().playback.t;
    assert!(!h.state().playback.playing);
    h.run_steps(3);
    assert_eq!(h.state().playback.t, paused, "paused");
    h.key_press(Key::ArrowRight);
    h.run_ok();
    assert!((h.state().playback.t - (paused + 0.1)).abs() < 1e-9);
    h.key_press_modifiers(Modifiers::SHIFT, Key::ArrowRight);
    h.run_ok();
    assert!((h.state().playback.t - (paused + 1.1)).abs() < 1e-9);
    h.key_press(Key::End);
    h.run_ok();
    assert_eq!(h.state().playback.t, end);
    h.key_press(Key::Home);
    h.run_ok();
    assert_eq!(h.state().playback.t, 0.0);

    // The time cursor: one line on each of the four plots against time.
    h.state_mut().playback.seek(5.0);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num2);
    h.run_ok();
    assert_eq!(h.state().memory.tab, Tab::Results);
    assert_eq!(h.query_all_by_label("t = 5.00 s").count(), 4);
    // A click on the height plot moves the playback to the time under the pointer.
    let title = h.get_by_label("Height H(t)").rect();
    let at = Pos2::new(title.center().x + 120.0, title.bottom() + 80.0);
    click_at(&mut h, at);
    let t = h.state().playback.t;
    assert!(t != 5.0 && (0.0..=end).contains(&t), "clicked to {t}");
    assert_eq!(
        h.query_all_by_label(&format!("t = {t:.2} s")).count(),
        4,
        "every plot follows the click"
    );
}

/// Two flights in the playback: the start as a ghost beside the optimum on one runway, or each in its lane; and
/// the whole window's zoom (Ctrl +, Ctrl 0), remembered by the next window.
#[test]
fn the_playback_shows_two_flights_and_the_window_zooms() {
    let mut h = workbench();
    h.get_by_label("Optimize").click();
    h.step();
    wait_for(&mut h, "the optimization", |w| !w.is_running());
    assert_eq!(h.state().memory.tab, Tab::Playback);
    assert_eq!(h.state().playback.layout, Layout::Ghost);
    h.get_by_label("lanes").click();
    h.run_ok();
    assert_eq!(h.state().playback.layout, Layout::Lanes);
    h.key_press(Key::L);
    h.run_ok();
    assert_eq!(
        h.state().playback.layout,
        Layout::Ghost,
        "L toggles the layout"
    );
    let other = h
        .state()
        .playback
        .other
        .expect("the start beside the optimum");
    // "with" none: the optimum alone.
    h.get_by_label("with").click();
    h.run_ok();
    h.get_by_label("none").click();
    h.run_ok();
    assert_eq!(h.state().playback.other, None);
    assert!(other < h.state().results.flights.len());

    assert_eq!(h.ctx.zoom_factor(), 1.0);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Plus);
    h.run_ok();
    h.run_ok();
    assert!((h.ctx.zoom_factor() - 1.1).abs() < 1e-6);
    let memory = h.state().memory.clone();
    assert_eq!(memory.zoom, Some(h.ctx.zoom_factor()));
    let mut again = Harness::builder()
        .with_size([1440.0, 900.0])
        .build_ui_state(
            |ui, app: &mut Workbench| app.ui(ui),
            Workbench::new(memory, &presets()),
        );
    again.run_ok();
    assert!(
        (again.ctx.zoom_factor() - 1.1).abs() < 1e-6,
        "the zoom is remembered"
    );
    again.key_press_modifiers(Modifiers::COMMAND, Key::Num0);
    again.run_ok();
    again.run_ok();
    assert_eq!(again.ctx.zoom_factor(), 1.0);
    assert_eq!(again.state().memory.zoom, None);
}

/// Every plot of the results (after a simulation and after an optimization) and of the comparison: no two lines
/// share a colour and a line style, every legend entry is its own, and a quantity has the same colour in every
/// plot it is in.
#[test]
fn no_two_lines_of_a_plot_share_colour_and_style() {
    use gyrolab::app::compare::comparison_figures;
    use gyrolab::app::plots::Figure;
    use gyrolab::app::results::{Flight, figures};
    use std::sync::Arc;
    let study = Arc::new(gyrolab::load_study(&presets().join("classic.toml")).unwrap());
    let optimized = study
        .optimize(
            gyrolab::study::FidelityPlan::Bet,
            &mut |_: &gyrolab::study::RunEvent| {},
            gyrolab::study::Cancel::stop_only(&std::sync::atomic::AtomicBool::new(false)),
        )
        .unwrap();
    let (evaluation, second) = (optimized.initial.clone(), optimized.optimized.clone());
    let optimization = Latest::Optimization {
        study: study.clone(),
        optimization: Box::new(optimized),
        history: Vec::new(),
        beyond: Default::default(),
    };
    let simulation = Latest::Simulation {
        study: study.clone(),
        evaluation: evaluation.clone(),
        fidelity: Fidelity::Bet,
        flow: Default::default(),
    };
    let flight = |name: &str, evaluation: &gyrolab::study::Evaluation| Flight {
        name: name.into(),
        study: study.clone(),
        evaluation: evaluation.clone(),
        flow: Default::default(),
    };
    let (a, b) = (flight("A", &evaluation), flight("B", &second));
    let mut all: Vec<Figure> = figures(&simulation);
    all.extend(figures(&optimization));
    all.extend(comparison_figures(&a, &b));
    let mut colours = std::collections::HashMap::new();
    for figure in &all {
        for (i, l) in figure.lines.iter().enumerate() {
            for m in &figure.lines[i + 1..] {
                assert!(
                    (l.color, l.style) != (m.color, m.style),
                    "{}: {} and {} look alike",
                    figure.title,
                    l.label,
                    m.label
                );
                assert_ne!(l.label, m.label, "{}", figure.title);
            }
            let c = colours.entry((l.quantity, l.role)).or_insert(l.color);
            assert_eq!(*c, l.color, "{} in {}", l.label, figure.title);
        }
    }
}

/// The landscape: H(X) over two parameters fills in the background (the same values as the headless sweep of
/// those boxes), a run can be cancelled, and a click takes that point into the draft, which Ctrl+Z undoes.
#[test]
fn the_landscape_fills_cancels_and_a_click_loads_its_point() {
    let mut h = workbench();
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num5);
    h.run_ok();
    assert_eq!(h.state().memory.tab, Tab::Landscape);
    h.state_mut().landscape.points = 9;
    h.get_by_label("Compute").click();
    h.run_ok();
    wait_for(&mut h, "the landscape", |w| !w.landscape.is_running());
    assert_eq!(h.state().landscape.progress(), Some((81, 81)));
    h.get_by_label("81 of 81 flights");
    let study = gyrolab::load_study(&presets().join("classic.toml")).unwrap();
    let axis = |i: usize| gyrolab::study::Axis {
        name: study.parameters[i].name.clone(),
        lo: study.parameters[i].min,
        hi: study.parameters[i].max,
        count: 9,
    };
    let stop = std::sync::atomic::AtomicBool::new(false);
    let swept = study
        .sweep(
            &[axis(0), axis(1)],
            &gyrolab::study::Local,
            &mut || {},
            &stop,
        )
        .unwrap();
    let shown = h.state().landscape.values();
    for (k, (p, v)) in swept.iter().zip(&shown).enumerate() {
        let v = v.as_ref().expect("every point is done");
        assert_eq!(
            v.as_ref().ok().map(|x| x.to_bits()),
            p.objective.as_ref().ok().map(|x| x.to_bits()),
            "point {k}"
        );
    }

    // A click on the picture takes that point into the draft; Ctrl+Z takes it back.
    let before = params(&h);
    let label = h.get_by_label_contains("Click to take a point").rect();
    let at = Pos2::new(label.left() + 300.0, label.bottom() + 250.0);
    click_at(&mut h, at);
    let after = params(&h);
    assert_ne!(after[..2], before[..2], "the click moved D1 and F1");
    assert_eq!(after[2], before[2], "F2 is held");
    for (i, v) in after.iter().take(2).enumerate() {
        let p = &study.parameters[i];
        assert!((p.min..=p.max).contains(v), "{} = {v}", p.name);
        assert_eq!((v * 100.0).round() / 100.0, *v, "on the editor's 0.01 grid");
    }
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert_eq!(params(&h), before);

    // A big landscape cancelled soon after it starts stops there.
    h.state_mut().landscape.points = 61;
    h.get_by_label("Compute").click();
    h.run_ok();
    assert!(h.state().landscape.is_running());
    h.get_by_label("Cancel").click();
    h.run_ok();
    assert!(!h.state().landscape.is_running());
    std::thread::sleep(Duration::from_millis(300));
    h.run_ok();
    let (done, total) = h.state().landscape.progress().unwrap();
    std::thread::sleep(Duration::from_millis(300));
    h.run_ok();
    assert_eq!(
        h.state().landscape.progress(),
        Some((done, total)),
        "nothing flies after Cancel"
    );
    assert!(done < total / 4, "{done} of {total}");
}

/// An optimization cut short in the window (its journal kept, as when the window is killed mid-run) is offered
/// on reopening the study; Resume ends with the uninterrupted run's optimum, and the journal goes once the run
/// has ended.
#[test]
fn reopening_a_study_offers_to_resume_its_cut_short_optimization() {
    let dir = scratch("resume");
    let preset = presets().join("classic.toml");
    // The uninterrupted run, headless: its journal holds every flight.
    let whole = dir.join("whole");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gyrolab"))
        .args(["--headless", "optimize"])
        .arg(&preset)
        .arg("--out")
        .arg(&whole)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("result.json")).unwrap()).unwrap();
    let journal = std::fs::read_to_string(whole.join("journal.gyrolab")).unwrap();
    // The window's journal as a run killed halfway through its flights leaves it (a header line, then a line
    // per flight).
    let half = result["evaluations_total"].as_u64().unwrap() as usize / 2;
    let mut app = Workbench::new(Memory::default(), &presets());
    app.journals = Some(dir.join("runs"));
    app.open(&preset);
    let kept = app.journal_dir().expect("a journal folder for the study");
    std::fs::create_dir_all(&kept).unwrap();
    let cut: String = journal
        .lines()
        .take(1 + half)
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(kept.join("journal.gyrolab"), cut).unwrap();
    // Reopened, the study offers the run.
    app.open(&preset);
    assert_eq!(app.interrupted, Some(half));
    let mut h = Harness::builder()
        .with_size([1440.0, 900.0])
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    h.run_ok();
    h.get_by_label_contains(&format!("cut short after {half} flights"));
    h.get_by_label("Resume").click();
    h.step();
    wait_for(&mut h, "the resumed optimization", |w| !w.is_running());
    let Some(Latest::Optimization {
        optimization: o, ..
    }) = &h.state().results.latest
    else {
        panic!("no optimization result: {:?}", h.state().error);
    };
    let study = gyrolab::load_study(&preset).unwrap();
    let optimum: Vec<f64> = study
        .parameters
        .iter()
        .map(|p| result["optimized"]["params"][&p.name].as_f64().unwrap())
        .collect();
    assert_eq!(
        o.optimized.params, optimum,
        "the uninterrupted run's optimum"
    );
    assert_eq!(
        o.optimized.objective_m,
        result["optimized"]["objective_m"].as_f64().unwrap()
    );
    assert_eq!(
        o.evaluations_total() as u64,
        result["evaluations_total"].as_u64().unwrap()
    );
    assert!(h.state().interrupted.is_none());
    assert!(
        h.state()
            .status
            .contains(&format!("resumed: {half} finished flights recalled")),
        "{}",
        h.state().status
    );
    assert!(
        !kept.join("journal.gyrolab").exists(),
        "a run that ended in the window leaves no journal"
    );
}

/// Draw the front in the Results view: an optimization with the BET model, then its Pareto front against the
/// limit picked (the rotor-speed floor, 4 points), drawn as the headless front is (the same numbers bit for
/// bit); a click on a point takes its procedure into the editor.
#[test]
fn the_results_view_draws_the_pareto_front_and_a_click_takes_a_point() {
    let mut h = workbench();
    h.get_by_label("Results").click();
    h.run_ok();
    h.state_mut().beyond.points = 4;
    h.get_by_label("Draw the front").click();
    h.step();
    assert!(h.state().is_running());
    wait_for(&mut h, "the front", |w| !w.is_running());
    assert_eq!(h.state().memory.tab, Tab::Results);
    let (study, front) = h
        .state()
        .results
        .front()
        .map(|(s, f)| (s.clone(), f.clone()))
        .unwrap_or_else(|| panic!("no front: {:?}", h.state().error));
    assert_eq!(front.points.len(), 4);
    let never = std::sync::atomic::AtomicBool::new(false);
    let cancel = gyrolab::study::Cancel::stop_only(&never);
    let optimum = study
        .optimize(
            gyrolab::study::FidelityPlan::Bet,
            &mut |_: &gyrolab::study::RunEvent| {},
            cancel,
        )
        .unwrap();
    let headless = study
        .pareto(
            gyrolab::study::Limit::RotorFloor,
            4,
            &optimum.optimized.params,
            &mut |_: &gyrolab::study::RunEvent| {},
            cancel,
            &mut |_, _| {},
        )
        .unwrap();
    for (a, b) in front.points.iter().zip(&headless.points) {
        assert_eq!(
            a.evaluation.objective_m.to_bits(),
            b.evaluation.objective_m.to_bits()
        );
    }
    h.get_by_label_contains("Click a point to take its procedure");
    let drawn = h.state().beyond.drawn.clone();
    assert_eq!(drawn.len(), 4);
    click_at(&mut h, drawn[2]);
    assert_eq!(params(&h), front.points[2].evaluation.params);
}

/// Find the bound in the Results view: the classic's free form on 8 knots in 3 DOF from the window's optimum,
/// as the headless study finds it (bit for bit); the results state the paper form's share of it, the editor
/// draws its curves beside the draft's, and the landscape states it beside its own best.
#[test]
fn the_bound_is_found_in_the_window_and_shown_by_the_results_the_editor_and_the_landscape() {
    let mut h = workbench();
    if let Some(doc) = h.state_mut().doc.as_mut() {
        doc.draft.dynamics = gyrolab::study::Model::ThreeDof;
    }
    h.get_by_label("Results").click();
    h.run_ok();
    h.state_mut().beyond.knots = 8;
    h.get_by_label("Find the bound").click();
    h.step();
    assert!(h.state().is_running());
    wait_for(&mut h, "the bound", |w| !w.is_running());
    assert_eq!(h.state().memory.tab, Tab::Results);
    let loaded = h.state().doc.as_ref().unwrap().loaded().clone();
    let (found, paper) = {
        let Some(Latest::Optimization { optimization, .. }) = &h.state().results.latest else {
            panic!("no optimization: {:?}", h.state().error);
        };
        let free = h
            .state()
            .results
            .free_form_for(&loaded)
            .expect("a bound for the open study");
        (
            free.optimization.optimized.objective_m,
            optimization.optimized.objective_m,
        )
    };
    let mut study = gyrolab::load_study(&presets().join("classic.toml")).unwrap();
    study.set_dynamics(gyrolab::study::Model::ThreeDof).unwrap();
    let never = std::sync::atomic::AtomicBool::new(false);
    let cancel = gyrolab::study::Cancel::stop_only(&never);
    let quiet = |_: &gyrolab::study::RunEvent| {};
    let optimum = study
        .optimize(gyrolab::study::FidelityPlan::Bet, &mut { quiet }, cancel)
        .unwrap();
    let start = &optimum.optimized.params;
    let free = study.free_form(study.knots_to_target(start, 8).unwrap(), start);
    let bound = free
        .optimize(gyrolab::study::FidelityPlan::Bet, &mut { quiet }, cancel)
        .unwrap();
    assert_eq!(found.to_bits(), bound.optimized.objective_m.to_bits());
    assert!(
        found > paper,
        "{found} m against the paper form's {paper} m"
    );
    h.get_by_label_contains(&format!(
        "reaches {:.0} % of the best possible",
        100.0 * paper / found
    ));
    h.get_by_label("Editor").click();
    h.run_ok();
    assert!(
        h.query_all_by_label_contains("free-form bound").count() >= 2,
        "both curves' plots name the bound"
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num5);
    h.run_ok();
    h.state_mut().landscape.points = 5;
    h.get_by_label("Compute").click();
    h.run_ok();
    wait_for(&mut h, "the landscape", |w| !w.landscape.is_running());
    h.get_by_label_contains(&format!("The free-form bound: {found:.2} m at X"));
}
