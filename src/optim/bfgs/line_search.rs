//! The batched backtracking line search on the merit, with the second-order correction of a whole step that
//! the state constraints' curvature refused.

use super::{Iterate, Phase, Search};
use crate::optim::Purpose;
use crate::optim::merit;
use nalgebra::{DMatrix, DVector};

/// Sufficient-decrease constant of the Armijo test.
const ARMIJO: f64 = 1e-4;

impl Search<'_> {
    /// Trial steps 1, 1/2, 1/4, … along d, `line_search_batch` at a time; the best one that passes the Armijo
    /// test on the merit is taken. `None` when the budget is spent without one. Where the whole step was
    /// refused because the state constraints curve away from their linearization (the Maratos effect), the
    /// step corrected to second order is tried before the shorter ones.
    pub(super) fn line_search(
        &mut self,
        it: &Iterate,
        d: &DVector<f64>,
        slope: f64,
        model: &DMatrix<f64>,
        grads: &[Vec<f64>],
    ) -> Phase<Option<(Vec<f64>, Vec<f64>)>> {
        let weights = &self.weights.clone();
        let start = merit::merit(&it.p, weights);
        let batch = self.settings.line_search_batch.max(1);
        let budget = self.settings.line_search_budget.max(1);
        let mut alpha = 1.0;
        let mut spent = 0;
        while spent < budget {
            if spent == batch.min(budget)
                && let Some(corrected) = self.corrected_step(it, d, model, grads)
            {
                let point = vec![corrected];
                spent += 1;
                if let Some(p) = self.evaluate(&point, Purpose::LineSearch)?.remove(0)
                    && merit::merit(&p, weights) <= start + ARMIJO * slope
                {
                    return Ok(Some((point[0].clone(), p)));
                }
                continue;
            }
            let alphas: Vec<f64> = (0..batch.min(budget - spent))
                .map(|j| alpha * 0.5f64.powi(j as i32))
                .collect();
            let points: Vec<Vec<f64>> = alphas
                .iter()
                .map(|a| it.z.iter().zip(d.iter()).map(|(z, d)| z + a * d).collect())
                .collect();
            let values = self.evaluate(&points, Purpose::LineSearch)?;
            spent += alphas.len();
            let best = (0..alphas.len())
                .filter_map(|j| values[j].as_ref().map(|p| (j, merit::merit(p, weights))))
                .filter(|&(j, v)| v <= start + ARMIJO * alphas[j] * slope)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((j, _)) = best {
                let p = values[j].clone().unwrap_or_default();
                return Ok(Some((points[j].clone(), p)));
            }
            if alpha == 1.0 {
                self.full_step = values[0].clone();
            }
            alpha = alphas[alphas.len() - 1] * 0.5;
        }
        Ok(None)
    }

    /// The second-order correction of a refused whole step d (Nocedal & Wright §18.3): the subproblem again with
    /// each state constraint's linearization moved to agree with its value at z + d, so the step bends along the
    /// constraints. `None` where it does not apply: no state constraints, the whole step failed or did not add
    /// violation.
    fn corrected_step(
        &mut self,
        it: &Iterate,
        d: &DVector<f64>,
        model: &DMatrix<f64>,
        grads: &[Vec<f64>],
    ) -> Option<Vec<f64>> {
        let full = self.full_step.take()?;
        if full.len() < 2 || merit::violation(&full) <= merit::violation(&it.p) {
            return None;
        }
        let moved: Vec<f64> = std::iter::once(full[0])
            .chain(
                full[1..]
                    .iter()
                    .zip(&grads[1..])
                    .map(|(c, j)| c - j.iter().zip(d.iter()).map(|(a, b)| a * b).sum::<f64>()),
            )
            .collect();
        let step = self
            .space
            .model_step(model, &grads[0], &it.z, &self.linearized(&moved, grads))
            .step;
        Some(it.z.iter().zip(step.iter()).map(|(z, s)| z + s).collect())
    }
}
