//! Finite differences: the noise level (ECnoise), the step per coordinate from it and the curvature, the
//! one-sided gradient of the objective and the state constraints from the same points, and central differences
//! at the optimum.

use super::{Iterate, Phase, Search};
use crate::optim::noise::{self, NoiseEstimate};
use crate::optim::space::shifted;
use crate::optim::{FdStep, Purpose, StopReason};

/// Values on the ECnoise stencil: the start point and eight more (Moré & Wild use 7 to 9).
const NOISE_STENCIL: usize = 9;
/// First spacing of the ECnoise stencil in unit-box widths; it is rescaled by 100 when ECnoise asks.
const NOISE_SPACING: f64 = 1e-3;
/// Widest spacing of the curvature probe in unit-box widths.
const MAX_PROBE: f64 = 0.1;
/// Tries of the noise and curvature probes.
const PROBE_TRIES: usize = 4;

impl Search<'_> {
    /// Central differences at the final iterate where the other side is feasible too, so that the reported
    /// gradient and multipliers carry an O(h²) error instead of the one-sided O(h). Best effort: a point that
    /// fails keeps its one-sided value, and nothing is done past the evaluation budget.
    pub(super) fn refine_gradient(&mut self, it: &mut Iterate) {
        let Some(grads) = it.grads.clone() else {
            return;
        };
        let (index, points): (Vec<usize>, Vec<Vec<f64>>) = (0..it.z.len())
            .map(|i| (i, shifted(&it.z, i, -it.sides[i] * it.steps[i])))
            .filter(|(_, p)| self.space.is_feasible(p))
            .unzip();
        let Ok(values) = self.evaluate(&points, Purpose::Gradient) else {
            return;
        };
        let mut refined = grads.clone();
        for (&i, value) in index.iter().zip(values) {
            if let Some(opposite) = value {
                let h = it.sides[i] * it.steps[i];
                for (k, g) in refined.iter_mut().enumerate() {
                    // p(z + h eᵢ), recovered from the one-sided difference that used it.
                    let used = it.p[k] + h * grads[k][i];
                    g[i] = (used - opposite[k]) / (2.0 * h);
                }
            }
        }
        it.grads = Some(refined);
    }

    /// One-sided differences, forward unless that leaves the feasible set; a failed point is retried on the other
    /// side. Returns the gradient of each entry of the point `p0` at z, and the side (±1) each component used.
    pub(super) fn gradient(
        &mut self,
        z: &[f64],
        p0: &[f64],
        steps: &[f64],
    ) -> Phase<(Vec<Vec<f64>>, Vec<f64>)> {
        let n = z.len();
        let mut side: Vec<f64> = (0..n)
            .map(|i| {
                if self.space.is_feasible(&shifted(z, i, steps[i])) {
                    1.0
                } else {
                    -1.0
                }
            })
            .collect();
        let mut g = vec![vec![f64::NAN; n]; p0.len()];
        let mut pending: Vec<usize> = (0..n).collect();
        for attempt in 0..2 {
            let points: Vec<Vec<f64>> = pending
                .iter()
                .map(|&i| shifted(z, i, side[i] * steps[i]))
                .collect();
            let values = self.evaluate(&points, Purpose::Gradient)?;
            let mut failed = Vec::new();
            for (&i, v) in pending.iter().zip(values) {
                match v {
                    Some(v) => {
                        for (k, g) in g.iter_mut().enumerate() {
                            g[i] = (v[k] - p0[k]) / (side[i] * steps[i]);
                        }
                    }
                    None => failed.push(i),
                }
            }
            if failed.is_empty() {
                return Ok((g, side));
            }
            if attempt == 1 {
                break;
            }
            for &i in &failed {
                side[i] = -side[i];
            }
            pending = failed;
        }
        Err(StopReason::GradientFailed)
    }

    /// The noise level and the forward-difference step per coordinate (scaled units).
    pub(super) fn difference_steps(&mut self, z: &[f64], f0: f64) -> Phase<(f64, Vec<f64>)> {
        if let FdStep::Fixed(h) = self.settings.fd_step {
            return Ok((0.0, self.space.width().iter().map(|w| h / w).collect()));
        }
        let noise = self.noise_level(z, f0)?;
        let n = z.len();
        let mut spacing = vec![noise.powf(0.25).clamp(1e-6, MAX_PROBE); n];
        let mut steps: Vec<Option<f64>> = vec![None; n];
        for _ in 0..PROBE_TRIES {
            let pending: Vec<usize> = (0..n).filter(|&i| steps[i].is_none()).collect();
            if pending.is_empty() {
                break;
            }
            let mut points = Vec::new();
            let mut reach = Vec::new();
            for &i in &pending {
                let h = if self.space.is_feasible(&shifted(z, i, 2.0 * spacing[i])) {
                    spacing[i]
                } else {
                    -spacing[i]
                };
                points.push(shifted(z, i, h));
                points.push(shifted(z, i, 2.0 * h));
                reach.push(h);
            }
            let values = self.evaluate(&points, Purpose::Noise)?;
            for (k, &i) in pending.iter().enumerate() {
                let objective = |v: &Option<Vec<f64>>| v.as_ref().map(|p| p[0]);
                match (objective(&values[2 * k]), objective(&values[2 * k + 1])) {
                    (Some(f1), Some(f2)) => match noise::curvature(f0, f1, f2, reach[k], noise) {
                        Some(mu) => steps[i] = Some(noise::forward_step(noise, mu)),
                        None if spacing[i] < MAX_PROBE => {
                            spacing[i] = (10.0 * spacing[i]).min(MAX_PROBE)
                        }
                        // Flatter than the noise resolves even at the widest probe: take the step for the
                        // largest curvature consistent with that, 100 ε / h².
                        None => {
                            steps[i] = Some(noise::forward_step(
                                noise,
                                100.0 * noise / (spacing[i] * spacing[i]),
                            ))
                        }
                    },
                    _ => spacing[i] *= 0.1,
                }
            }
        }
        let steps = (0..n)
            .map(|i| {
                steps[i]
                    .unwrap_or_else(|| {
                        noise::forward_step(noise, 100.0 * noise / (spacing[i] * spacing[i]))
                    })
                    .clamp(1e-12, 0.05)
            })
            .collect();
        Ok((noise, steps))
    }

    /// ECnoise on a stencil from z into the feasible set; machine precision when no noise shows.
    fn noise_level(&mut self, z: &[f64], f0: f64) -> Phase<f64> {
        let floor = f64::EPSILON * f0.abs().max(1.0);
        let mut spacing = NOISE_SPACING;
        for _ in 0..PROBE_TRIES {
            let reach = spacing * (NOISE_STENCIL - 1) as f64;
            let Some(p) = self.stencil_direction(z, reach) else {
                break;
            };
            let points: Vec<Vec<f64>> = (1..NOISE_STENCIL)
                .map(|k| {
                    z.iter()
                        .zip(&p)
                        .map(|(z, p)| z + k as f64 * spacing * p)
                        .collect()
                })
                .collect();
            let values = self.evaluate(&points, Purpose::Noise)?;
            let Some(values) = std::iter::once(Some(f0))
                .chain(values.into_iter().map(|v| v.map(|p| p[0])))
                .collect::<Option<Vec<f64>>>()
            else {
                spacing *= 0.01;
                continue;
            };
            match noise::ecnoise(&values) {
                NoiseEstimate::Level(e) => return Ok(e.max(floor)),
                NoiseEstimate::SpacingTooSmall => spacing *= 100.0,
                NoiseEstimate::SpacingTooLarge => spacing *= 0.01,
            }
        }
        Ok(floor)
    }

    /// A direction with alternating signs (turned inward at bounds) along which z + reach·p stays feasible.
    fn stencil_direction(&self, z: &[f64], reach: f64) -> Option<Vec<f64>> {
        let p: Vec<f64> = (0..z.len())
            .map(|i| {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                if self.space.is_feasible(&shifted(z, i, reach * sign)) {
                    sign
                } else {
                    -sign
                }
            })
            .collect();
        let end = |p: &[f64]| -> Vec<f64> { z.iter().zip(p).map(|(z, p)| z + reach * p).collect() };
        if self.space.is_feasible(&end(&p)) {
            return Some(p);
        }
        let flipped: Vec<f64> = p.iter().map(|v| -v).collect();
        self.space.is_feasible(&end(&flipped)).then_some(flipped)
    }
}
