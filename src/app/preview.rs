//! The live preview: the BET flight of the procedure being edited, flown on threads of its own so that a drag
//! never waits for it. Only the newest request is flown; requests that arrive while the threads are busy replace
//! each other. Two threads take turns, so that an edit does not wait for the flight of the edit before it. A
//! flight is sent twice: as far as the target (H(X) and the path to it, shown while the rest is flown), then
//! whole, to the safety limits' horizon.

use crate::error::panic_message;
use crate::study::{Evaluation, Study};
use std::panic::AssertUnwindSafe;
use std::sync::mpsc;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread;
use std::time::{Duration, Instant};

/// Threads flying previews.
const WORKERS: usize = 2;

struct Request {
    id: u64,
    study: Arc<Study>,
    params: Vec<f64>,
    asked: Instant,
    ctx: egui::Context,
}

#[derive(Default)]
struct Slot {
    request: Option<Request>,
    closed: bool,
}

/// A previewed flight.
pub struct Flown {
    id: u64,
    pub params: Vec<f64>,
    pub result: Result<Evaluation, String>,
    /// Whether it was flown to its end (else as far as the target, its margins not yet known).
    pub whole: bool,
    asked: Instant,
}

#[derive(Default)]
pub struct Preview {
    shared: Arc<(Mutex<Slot>, Condvar)>,
    results: Option<mpsc::Receiver<Flown>>,
    workers: Vec<thread::JoinHandle<()>>,
    /// The id of the newest request.
    asked: u64,
    /// The newest flight received.
    pub latest: Option<Flown>,
    /// From the edit to the first frame that shows its flight (as far as the target, or whole where it ends
    /// there), and to the first that shows it whole.
    pub latency: Option<Duration>,
    pub whole_latency: Option<Duration>,
    /// Whether the newest request's whole flight has not arrived yet. An id, not the parameters: a change of
    /// the conditions or the aircraft asks again for the same parameters.
    pending: bool,
}

impl Preview {
    /// Asks for the flight of `params` (the worker starts on the first request).
    pub fn request(&mut self, ctx: &egui::Context, study: Arc<Study>, params: &[f64]) {
        if self.workers.is_empty() {
            let (tx, rx) = mpsc::channel();
            // A thread that cannot start leaves the preview to the others (with none, it stays empty).
            self.workers = (0..WORKERS)
                .filter_map(|_| {
                    let (shared, tx) = (self.shared.clone(), tx.clone());
                    thread::Builder::new()
                        .name("preview".into())
                        .spawn(move || fly_requests(&shared, &tx))
                        .ok()
                })
                .collect();
            self.results = Some(rx);
        }
        self.asked += 1;
        let (slot, wake) = &*self.shared;
        lock(slot).request = Some(Request {
            id: self.asked,
            study,
            params: params.to_vec(),
            asked: Instant::now(),
            ctx: ctx.clone(),
        });
        wake.notify_one();
        self.pending = true;
    }

    /// Takes the flights that arrived (a flight that finishes after a newer one is dropped); returns whether
    /// there was one.
    pub fn poll(&mut self) -> bool {
        let Some(rx) = &self.results else {
            return false;
        };
        let mut arrived = false;
        while let Ok(flown) = rx.try_recv() {
            if self.latest.as_ref().is_some_and(|l| l.id > flown.id) {
                continue;
            }
            let elapsed = flown.asked.elapsed();
            if self.latest.as_ref().is_none_or(|l| l.id != flown.id) {
                self.latency = Some(elapsed);
            }
            if flown.whole {
                self.whole_latency = Some(elapsed);
                if flown.id == self.asked {
                    self.pending = false;
                }
            }
            self.latest = Some(flown);
            arrived = true;
        }
        arrived
    }

    /// Whether a requested flight has not arrived whole yet.
    pub fn is_busy(&self) -> bool {
        self.pending
    }

    /// Whether the newest request's flight has arrived, as far as the target or whole.
    pub fn shows_newest(&self) -> bool {
        self.latest.as_ref().is_some_and(|l| l.id == self.asked)
    }
}

impl Drop for Preview {
    fn drop(&mut self) {
        let (slot, wake) = &*self.shared;
        if let Ok(mut s) = slot.lock() {
            s.closed = true;
        }
        wake.notify_all();
        for worker in self.workers.drain(..) {
            let _ = worker.join();
        }
    }
}

/// The slot, whoever held it before (it holds plain data, always valid).
fn lock(slot: &Mutex<Slot>) -> MutexGuard<'_, Slot> {
    slot.lock().unwrap_or_else(PoisonError::into_inner)
}

fn fly_requests(shared: &(Mutex<Slot>, Condvar), results: &mpsc::Sender<Flown>) {
    let (slot, wake) = shared;
    loop {
        let request = {
            let mut s = lock(slot);
            loop {
                if s.closed {
                    return;
                }
                if let Some(r) = s.request.take() {
                    break r;
                }
                s = wake.wait(s).unwrap_or_else(PoisonError::into_inner);
            }
        };
        let send = |result, whole| {
            let flown = Flown {
                id: request.id,
                params: request.params.clone(),
                result,
                whole,
                asked: request.asked,
            };
            let sent = results.send(flown).is_ok();
            request.ctx.request_repaint();
            sent
        };
        // A panic in a flight is its error, and the thread goes on with the next request.
        let result = std::panic::catch_unwind(AssertUnwindSafe(|| {
            let at_target = |e| {
                send(Ok(e), false);
            };
            request.study.evaluate_in_two(&request.params, at_target)
        }))
        .map_err(|payload| panic_message(payload.as_ref()))
        .and_then(|r| r.map_err(|e| e.to_string()));
        if !send(result, true) {
            return;
        }
    }
}
