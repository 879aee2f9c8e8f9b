//! The state constraints in the iteration: each evaluation is a vector p whose first entry is the minimized
//! objective and whose others are the constraints' violations c_j = -margin_j / scale_j (≤ 0 holds).
//!
//! - A step's subproblem holds each linearization c_j + ∇c_j·d ≤ s_j with an elastic slack s_j ≥ 0 at price ρ
//!   (Fletcher's Sℓ1QP), ρ raised while the step leaves most of the violation in place (a steering rule), so a
//!   linearization that the polytope leaves no room for is met as nearly as it can be.
//! - A step is judged by the exact ℓ1 penalty φ = p₀ + Σ w_j max(c_j, 0) with one weight per constraint,
//!   following twice its multiplier as Powell's rule does (w_j ← max(2λ_j, (w_j + 2λ_j) / 2), after Kraft's
//!   SLSQP): above every multiplier a minimizer of φ is a constrained minimizer, and no higher than needed, so
//!   that steps along a curved constraint are not priced out.

use super::{Problem, Sense, Value};
use nalgebra::DVector;

/// Values as the iteration takes them: points p = (the minimized objective, each scaled violation), and back.
#[derive(Debug, Clone)]
pub struct Points {
    /// 1 to minimize, -1 to maximize.
    pub sign: f64,
    /// Each state constraint's margin scale.
    pub scales: Vec<f64>,
}

impl Points {
    pub fn new(problem: &Problem) -> Points {
        Points {
            sign: match problem.sense {
                Sense::Minimize => 1.0,
                Sense::Maximize => -1.0,
            },
            scales: problem.state.iter().map(|c| c.scale).collect(),
        }
    }

    /// The point of a value.
    pub fn of(&self, v: &Value) -> Vec<f64> {
        std::iter::once(self.sign * v.objective)
            .chain(v.margins.iter().zip(&self.scales).map(|(m, s)| -m / s))
            .collect()
    }

    /// The gradients of a value's point in scaled coordinates z = x / width (the minimized objective's, then
    /// each violation's), where the value carries its gradients and they have the problem's shape.
    pub fn gradients_of(&self, v: &Value, width: &[f64]) -> Option<Vec<Vec<f64>>> {
        let rows = v.gradient.as_ref()?;
        if rows.len() != 1 + self.scales.len() || rows.iter().any(|r| r.len() != width.len()) {
            return None;
        }
        let factors = std::iter::once(self.sign).chain(self.scales.iter().map(|s| -1.0 / s));
        let scaled: Vec<Vec<f64>> = rows
            .iter()
            .zip(factors)
            .map(|(row, f)| row.iter().zip(width).map(|(g, w)| f * g * w).collect())
            .collect();
        scaled
            .iter()
            .flatten()
            .all(|g| g.is_finite())
            .then_some(scaled)
    }

    /// The margins in the caller's units of a point.
    pub fn margins(&self, p: &[f64]) -> Vec<f64> {
        p[1..]
            .iter()
            .zip(&self.scales)
            .map(|(c, s)| -c * s)
            .collect()
    }

    /// The value of a point, in the caller's sense and units.
    pub fn value(&self, p: &[f64]) -> Value {
        Value {
            objective: self.sign * p[0],
            margins: self.margins(p),
            gradient: None,
        }
    }

    /// An evaluation as the iteration takes it: a finite objective and one finite margin per state constraint.
    pub fn checked(&self, value: Result<Value, String>) -> Result<Value, String> {
        let v = value?;
        if !v.objective.is_finite() {
            return Err(format!("the objective is {}", v.objective));
        }
        if v.margins.len() != self.scales.len() {
            return Err(format!(
                "{} margins for {} state constraints",
                v.margins.len(),
                self.scales.len()
            ));
        }
        if let Some(m) = v.margins.iter().find(|m| !m.is_finite()) {
            return Err(format!("a state constraint's margin is {m}"));
        }
        Ok(v)
    }
}

/// What the step's subproblem knows of the state constraints at the iterate: their violations, gradients
/// (scaled coordinates) and the slacks' price.
pub struct Linearized<'a> {
    pub violation: &'a [f64],
    pub jacobian: &'a [Vec<f64>],
    pub price: f64,
}

impl<'a> Linearized<'a> {
    /// The constraints of a point `p` with gradients `grads` (each of p's entries), slacks at `price`.
    pub fn at(p: &'a [f64], grads: &'a [Vec<f64>], price: f64) -> Linearized<'a> {
        Linearized {
            violation: &p[1..],
            jacobian: &grads[1..],
            price,
        }
    }

    /// Each max(c_j + J_j d, 0): what the linearization predicts of the violations after step d.
    pub fn after(&self, d: &DVector<f64>) -> Vec<f64> {
        self.violation
            .iter()
            .zip(self.jacobian)
            .map(|(c, j)| (c + j.iter().zip(d.iter()).map(|(a, b)| a * b).sum::<f64>()).max(0.0))
            .collect()
    }
}

/// Total violation Σ max(c_j, 0) of a point.
pub fn violation(p: &[f64]) -> f64 {
    p[1..].iter().map(|c| c.max(0.0)).sum()
}

/// The ℓ1 merit of a point under `weights`.
pub fn merit(p: &[f64], weights: &[f64]) -> f64 {
    p[1..]
        .iter()
        .zip(weights)
        .fold(p[0], |m, (c, w)| m + w * c.max(0.0))
}

/// The merit's first-order change along step d: gᵀd plus the change the linearization predicts in the
/// penalty. Negative for the subproblem's solution wherever the point is not first-order stationary and every
/// weight is at least its multiplier.
pub fn predicted_change(p: &[f64], grads: &[Vec<f64>], d: &DVector<f64>, weights: &[f64]) -> f64 {
    let slope = d.dot(&DVector::from_column_slice(&grads[0]));
    let after = Linearized::at(p, grads, 0.0).after(d);
    p[1..]
        .iter()
        .zip(after)
        .zip(weights)
        .fold(slope, |s, ((c, a), w)| s + w * (a - c.max(0.0)))
}

/// How far above its multiplier a weight is held: at the multiplier itself the merit is flat along the way
/// back from an infeasible point, and the line search stalls there.
pub const WEIGHT_OVER_MULTIPLIER: f64 = 2.0;

/// Powell's update of the merit's weights from the step's multipliers.
pub fn follow(weights: &mut [f64], multipliers: &[f64]) {
    for (w, l) in weights.iter_mut().zip(multipliers) {
        let target = WEIGHT_OVER_MULTIPLIER * l;
        *w = target.max(0.5 * (*w + target));
    }
}

/// ∇f + Σ λ_j ∇c_j: the gradient of the Lagrangian, whose changes the curvature model learns (the linear
/// rows' gradients are constant and drop out of the differences).
pub fn lagrangian_gradient(grads: &[Vec<f64>], multipliers: &[f64]) -> Vec<f64> {
    let mut g = grads[0].clone();
    for (row, lambda) in grads[1..].iter().zip(multipliers) {
        for (g, r) in g.iter_mut().zip(row) {
            *g += lambda * r;
        }
    }
    g
}
