//! What recording to Rerun costs: a classic flight and a classic optimization, each without a sink and with the
//! Rerun recorder writing an .rrd file (opened and closed in every iteration, as a headless run does).
//! Target: at most 20 % slower.

use criterion::{Criterion, criterion_group, criterion_main};
use gyrolab::study::Fidelity;
use gyrolab::study::FidelityPlan;
use gyrolab::study::RunEvent;
use gyrolab::viz::{Recorder, Target};
use std::hint::black_box;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

fn recording(c: &mut Criterion) {
    let study =
        gyrolab::load_study(&Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/classic.toml"))
            .unwrap();
    let params = study.parameter_values();
    let file = std::env::temp_dir().join(format!("gyrolab-bench-{}.rrd", std::process::id()));
    let target = Target::File(file.clone());
    let go = AtomicBool::new(false);
    let mut group = c.benchmark_group("recording");
    group.sample_size(20);
    group.bench_function("classic flight, no sink", |b| {
        b.iter(|| {
            black_box(
                study
                    .fly(
                        gyrolab::FlightId::SIMULATION,
                        &params,
                        Fidelity::Bet,
                        &mut |_: &RunEvent| {},
                        &go,
                    )
                    .unwrap(),
            )
        })
    });
    group.bench_function("classic flight, recorded", |b| {
        b.iter(|| {
            let mut recorder =
                Recorder::open(&target, &study, gyrolab::FlightId::SIMULATION).unwrap();
            let e = study
                .fly(
                    gyrolab::FlightId::SIMULATION,
                    &params,
                    Fidelity::Bet,
                    &mut recorder,
                    &go,
                )
                .unwrap();
            recorder.close().unwrap();
            black_box(e)
        })
    });
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(15));
    group.bench_function("classic optimization, no sink", |b| {
        b.iter(|| {
            black_box(
                study
                    .optimize(
                        FidelityPlan::Bet,
                        &mut |_: &RunEvent| {},
                        gyrolab::study::Cancel::stop_only(&AtomicBool::new(false)),
                    )
                    .unwrap(),
            )
        })
    });
    group.bench_function("classic optimization, recorded", |b| {
        b.iter(|| {
            let mut recorder =
                Recorder::open(&target, &study, gyrolab::FlightId::OPTIMIZED).unwrap();
            let r = study
                .optimize(
                    FidelityPlan::Bet,
                    &mut recorder,
                    gyrolab::study::Cancel::stop_only(&AtomicBool::new(false)),
                )
                .unwrap();
            recorder.close().unwrap();
            black_box(r)
        })
    });
    group.finish();
    let _ = std::fs::remove_file(file);
}

criterion_group!(benches, recording);
criterion_main!(benches);
