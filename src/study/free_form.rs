//! A study's free-form twin: the same aircraft, day, flight and limits, its φ_R and θ₀ curves free between knots
//! ([`crate::control::free_form`]), for the bound on what any procedure could reach, or flying a given control
//! history.

use super::{Parameter, Study};
use crate::control::free_form::check_knot_count;
use crate::control::{Curve, Form, Knots, Takeoff};
use crate::error::{Error, Result};
use crate::optim::Settings;

/// How far past the start procedure's crossing of X the knots reach: the free-form optimum may get there later.
const SPAN_MARGIN: f64 = 0.1;

impl Study {
    /// The free-form study on `knots`, starting from the paper-form procedure `start` sampled at the knots. Each
    /// curve's values are boxed by the paper-form parameters that set it (φ_R by F1's box, θ₀ by the
    /// collectives'), widened to hold the start, and capped by φ_Rmax and θ₀max; the slopes between knots are
    /// held to λ₁ and λ₂ (`Study::constraints`).
    pub fn free_form(&self, knots: Knots, start: &[f64]) -> Study {
        let paper = self.procedure(start);
        let n = knots.len();
        let sampled: Vec<[f64; 2]> = knots
            .times()
            .iter()
            .map(|&t| {
                let c = paper.controls(t);
                [c.phi_r.to_degrees(), c.theta0.to_degrees()]
            })
            .collect();
        let mut parameters = Vec::with_capacity(2 * n);
        for (k, (curve, cap)) in [
            (Curve::PhiR, self.limits.phi_r_max_deg),
            (Curve::Theta0, self.limits.theta0_max_deg),
        ]
        .into_iter()
        .enumerate()
        {
            let (lo, hi) = self.curve_box(curve, sampled.iter().map(|v| v[k]));
            let names = knots.parameter_names();
            for (j, v) in sampled.iter().enumerate() {
                parameters.push(Parameter {
                    name: names[k * n + j].clone(),
                    value: v[k],
                    min: lo,
                    max: hi.min(cap).max(lo),
                    line: None,
                });
            }
        }
        Study {
            form: Form::Free(knots),
            parameters,
            robust: None,
            // Its curvature model, on twice the knots' parameters, would see a plateau long before it is one
            // (tests/optimal_control.rs): the run stops on the objective's tolerance instead.
            optimizer: Settings {
                plateau: 0.0,
                ..self.optimizer
            },
            ..self.clone()
        }
    }

    /// The box of a curve's values: the union of the boxes of the paper-form angles that set it and of `values`.
    fn curve_box(&self, curve: Curve, values: impl Iterator<Item = f64>) -> (f64, f64) {
        let boxes = self
            .parameters
            .iter()
            .enumerate()
            .filter(|(i, p)| Takeoff::unit(&p.name) == "deg" && self.takeoff.shapes(curve, *i))
            .map(|(_, p)| (p.min, p.max));
        let (mut lo, mut hi) = boxes.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), b| {
            (lo.min(b.0), hi.max(b.1))
        });
        for v in values {
            (lo, hi) = (lo.min(v), hi.max(v));
        }
        (lo, hi)
    }

    /// `count` knots, one every so many steps of the flight, from the start to a tenth past where the procedure
    /// `params` crosses X.
    pub fn knots_to_target(&self, params: &[f64], count: usize) -> Result<Knots> {
        check_knot_count(count).map_err(Error::input)?;
        let crossing = self
            .evaluate(params)?
            .trajectory
            .target
            .ok_or_else(|| Error::run("the start procedure does not reach the target distance"))?
            .t;
        // On the integrator's step grid, t = step · dt, so that no knot cuts a step.
        let dt = self.setup.time_step_s;
        let steps = ((crossing * (1.0 + SPAN_MARGIN)) / (count - 1) as f64 / dt).ceil() as usize;
        Knots::new((0..count).map(|k| (k * steps) as f64 * dt).collect()).map_err(Error::run)
    }

    /// The study flying a given control history: φ_R and θ₀ [deg] at each of `knots`.
    pub fn with_history(&self, knots: Knots, phi_r: &[f64], theta0: &[f64]) -> Study {
        let values: Vec<f64> = phi_r.iter().chain(theta0).copied().collect();
        let parameters = knots
            .parameter_names()
            .into_iter()
            .zip(&values)
            .map(|(name, &value)| Parameter {
                name,
                value,
                min: value,
                max: value,
                line: None,
            })
            .collect();
        Study {
            form: Form::Free(knots),
            parameters,
            robust: None,
            ..self.clone()
        }
    }
}
