//! Robust procedures: one procedure flown in each case of a set of conditions (say headwinds of 0, 5 and 10 kt,
//! or a gust at several places along the runway), optimized for the worst case or for the mean of H(X) over them,
//! every case held to the safety limits.
//!
//! The worst case min_k H_k is not smooth where two cases swap, so it is optimized in its epigraph form: maximize
//! a height h that every case must reach, H_k(x) - h ≥ 0 being state constraints beside the safety limits'. The
//! optimizer differences h like a parameter; those evaluations fly nothing, the flights of each procedure being
//! kept. The cases of every procedure of a batch fly as one batch of the executor's.

use super::Study;
use super::executor::{Ask, Executor, Flight, FlightValue, Progress};
use super::fidelity::Fidelity;
use super::safety::holds;
use crate::error::Result;
use crate::optim::{Outcome, Problem, StateConstraint, Value};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

/// Most cases of a condition set.
pub const MAX_CASES: usize = 64;

/// The extra parameter of the worst-case problem: the height every case reaches at X.
pub const WORST_HEIGHT: &str = "H_worst";

/// Box of the worst-case height [m]: what a light gyroplane can be at X, from on the gear to far up.
const WORST_HEIGHT_BOX: (f64, f64) = (-10.0, 200.0);

/// A case's H counts as met to a centimetre when the optimizer weighs it.
const HEIGHT_SCALE_M: f64 = 0.01;

/// What is optimized over the cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// The lowest H(X) over the cases.
    Worst,
    /// The mean H(X) over the cases.
    Mean,
}

/// One case of the set: its name and its overrides over the study's conditions (`--condition` keys).
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub name: String,
    pub overrides: Vec<(String, String)>,
}

/// A study's `[robust]` table, read.
#[derive(Debug, Clone, PartialEq)]
pub struct Robust {
    pub measure: Measure,
    pub cases: Vec<Case>,
}

/// H and the safety margins of a procedure in one case.
#[derive(Debug, Clone, Serialize)]
pub struct CaseResult {
    pub name: String,
    pub objective_m: f64,
    /// Each safety limit's margin, by its key (none where the study only reports its limits).
    pub margins: Vec<(String, f64)>,
    /// Every safety limit holds, to the optimizer's tolerance (unknown where the study only reports them).
    pub safe: Option<bool>,
}

/// The robust side of a finished optimization: the measure at the start and the optimum, and each case.
#[derive(Debug, Clone, Serialize)]
pub struct RobustReport {
    pub measure: Measure,
    /// Flights flown: each procedure the optimizer asked about, once in each case.
    pub flights: usize,
    pub initial_m: f64,
    pub optimized_m: f64,
    pub initial: Vec<CaseResult>,
    pub optimized: Vec<CaseResult>,
}

impl Measure {
    fn of(self, heights: &[f64]) -> f64 {
        match self {
            Measure::Worst => heights.iter().copied().fold(f64::INFINITY, f64::min),
            Measure::Mean => heights.iter().sum::<f64>() / heights.len() as f64,
        }
    }
}

/// The optimization over a condition set at one fidelity: the case studies and the flights flown so far.
pub struct RobustProblem<'a> {
    measure: Measure,
    names: Vec<String>,
    cases: Vec<Study>,
    fidelity: Fidelity,
    stop: Option<&'a AtomicBool>,
    executor: &'a dyn Executor,
    /// Each procedure's values per case, by the bits of its parameters.
    flown: Mutex<Flown>,
}

/// A procedure's value in each case, or why one of its flights failed.
type CaseValues = std::result::Result<Vec<Value>, String>;

/// What the flights of the cases gave, by the bits of a procedure's parameters.
type Flown = HashMap<Vec<u64>, CaseValues>;

impl<'a> RobustProblem<'a> {
    pub fn new(
        study: &Study,
        robust: &Robust,
        fidelity: Fidelity,
        stop: Option<&'a AtomicBool>,
        executor: &'a dyn Executor,
    ) -> Result<RobustProblem<'a>> {
        let cases = robust
            .cases
            .iter()
            .map(|c| {
                let mut s = study.clone();
                s.robust = None;
                s.set_conditions(&c.overrides)?;
                Ok(s)
            })
            .collect::<Result<Vec<Study>>>()?;
        Ok(RobustProblem {
            measure: robust.measure,
            names: robust.cases.iter().map(|c| c.name.clone()).collect(),
            cases,
            fidelity,
            stop,
            executor,
            flown: Mutex::new(HashMap::new()),
        })
    }

    /// The study's problem over the set: the worst case's height as an extra parameter with one constraint per
    /// case, and every case's safety limits.
    pub fn problem(&self, mut p: Problem) -> Problem {
        let safety = self.cases[0].safety_limits().state_constraints();
        if self.measure == Measure::Worst {
            p.names.push(WORST_HEIGHT.into());
            p.lower.push(WORST_HEIGHT_BOX.0);
            p.upper.push(WORST_HEIGHT_BOX.1);
            for c in &mut p.constraints {
                c.coefficients.push(0.0);
            }
            p.state = self
                .names
                .iter()
                .map(|n| StateConstraint {
                    name: format!("{WORST_HEIGHT}@{n}"),
                    scale: HEIGHT_SCALE_M,
                })
                .collect();
        } else {
            p.state.clear();
        }
        for n in &self.names {
            p.state.extend(safety.iter().map(|s| StateConstraint {
                name: format!("{}@{n}", s.name),
                scale: s.scale,
            }));
        }
        p
    }

    /// The optimizer's start from the procedure `params`: with the worst case's height where it has one.
    pub fn start(&self, params: &[f64]) -> Result<std::result::Result<Vec<f64>, String>> {
        let mut x = params.to_vec();
        if self.measure == Measure::Worst {
            let heights: Vec<f64> = match self.fly(params)? {
                Ok(values) => values.iter().map(|v| v.objective).collect(),
                Err(e) => return Ok(Err(e)),
            };
            x.push(Measure::Worst.of(&heights));
        }
        Ok(Ok(x))
    }

    /// The measure and the state constraints' margins at each `x` (the procedure, then the worst case's height
    /// where there is one), the cases of every procedure not flown before flown as one batch.
    pub fn values(
        &self,
        xs: &[Vec<f64>],
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Vec<FlightValue>> {
        let procedures: Vec<&[f64]> = xs.iter().map(|x| self.params(x)).collect();
        let cases = self.fly_all(&procedures, progress)?;
        Ok(xs
            .iter()
            .zip(cases)
            .map(|(x, values)| {
                let values = values?;
                let heights: Vec<f64> = values.iter().map(|v| v.objective).collect();
                let (objective, mut margins) = match self.measure {
                    Measure::Worst => {
                        let h = x[x.len() - 1];
                        (h, heights.iter().map(|hk| hk - h).collect::<Vec<f64>>())
                    }
                    Measure::Mean => (Measure::Mean.of(&heights), Vec::new()),
                };
                for v in &values {
                    margins.extend(&v.margins);
                }
                Ok(Value {
                    objective,
                    margins,
                    gradient: None,
                })
            })
            .collect())
    }

    /// The procedure's part of `x`.
    fn params<'x>(&self, x: &'x [f64]) -> &'x [f64] {
        match self.measure {
            Measure::Worst => &x[..x.len() - 1],
            Measure::Mean => x,
        }
    }

    /// One procedure flown in every case, or its values from before.
    fn fly(&self, params: &[f64]) -> Result<CaseValues> {
        let mut all = self.fly_all(&[params], &mut |_| {})?;
        Ok(all.remove(0))
    }

    /// Each procedure flown in every case (all of them one batch), or its values from before.
    fn fly_all(
        &self,
        procedures: &[&[f64]],
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Vec<CaseValues>> {
        let key = |p: &[f64]| -> Vec<u64> { p.iter().map(|v| v.to_bits()).collect() };
        let mut todo: Vec<&[f64]> = Vec::new();
        {
            let flown = self.lock();
            for p in procedures {
                if !flown.contains_key(&key(p)) && !todo.iter().any(|q| key(q) == key(p)) {
                    todo.push(p);
                }
            }
        }
        let flights: Vec<Flight> = todo
            .iter()
            .flat_map(|p| self.cases.iter().map(|study| Flight { study, params: p }))
            .collect();
        // Every procedure flown before (the worst-case height's differences): nothing to send.
        let values = if flights.is_empty() {
            Vec::new()
        } else {
            self.executor
                .fly(&flights, self.fidelity, Ask::Value, self.stop, progress)?
        };
        {
            let mut flown = self.lock();
            for (p, values) in todo.iter().zip(values.chunks(self.cases.len())) {
                let case_values: CaseValues = values
                    .iter()
                    .zip(&self.names)
                    .map(|(v, name)| v.clone().map_err(|e| format!("{name}: {e}")))
                    .collect();
                flown.insert(key(p), case_values);
            }
        }
        let flown = self.lock();
        Ok(procedures
            .iter()
            .map(|p| {
                flown
                    .get(&key(p))
                    .cloned()
                    .unwrap_or_else(|| Err("not flown".into()))
            })
            .collect())
    }

    /// Flights flown so far (each procedure once in each case).
    pub fn flights(&self) -> usize {
        self.lock().len() * self.cases.len()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Flown> {
        self.flown.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The outcome in the procedure's terms: the worst case's height dropped from every parameter vector (the
    /// outcome's value is the measure).
    pub fn strip(&self, o: &mut Outcome) {
        if self.measure != Measure::Worst {
            return;
        }
        let n = o.x.len() - 1;
        o.x.truncate(n);
        o.fd_steps.truncate(n);
        if let Some(g) = &mut o.gradient {
            g.truncate(n);
        }
        for it in &mut o.iterations {
            it.x.truncate(n);
        }
    }

    /// Each case at the start and the optimum.
    pub fn report(
        &self,
        initial: &[f64],
        optimized: &[f64],
    ) -> std::result::Result<RobustReport, String> {
        let limits = &self.cases[0].safety_limits();
        let enforced = limits.safety.enforce;
        let results = |params: &[f64]| -> std::result::Result<Vec<CaseResult>, String> {
            let values = self.fly(params).map_err(|e| e.to_string())??;
            Ok(values
                .iter()
                .zip(&self.names)
                .map(|(v, name)| CaseResult {
                    name: name.clone(),
                    objective_m: v.objective,
                    margins: limits
                        .in_force()
                        .iter()
                        .zip(&v.margins)
                        .map(|(l, m)| (l.key().to_string(), *m))
                        .collect(),
                    safe: enforced.then(|| {
                        limits
                            .in_force()
                            .iter()
                            .zip(&v.margins)
                            .all(|(l, m)| holds(*l, *m))
                    }),
                })
                .collect())
        };
        let (initial, optimized) = (results(initial)?, results(optimized)?);
        let measure = |r: &[CaseResult]| {
            self.measure
                .of(&r.iter().map(|c| c.objective_m).collect::<Vec<f64>>())
        };
        Ok(RobustReport {
            measure: self.measure,
            flights: self.flights(),
            initial_m: measure(&initial),
            optimized_m: measure(&optimized),
            initial,
            optimized,
        })
    }
}
