//! The feasible set in scaled coordinates z = (x - offset) / width: bounded parameters map to [0, 1], every bound
//! and linear constraint becomes a unit-norm row a · z ≤ b.

use super::merit::Linearized;
use super::qp::{self, QpSolution};
use super::{OptimError, Problem};
use nalgebra::{DMatrix, DVector};

/// Slack below which a row counts as active, and violation below which a point still counts as feasible.
pub const ACTIVE_TOLERANCE: f64 = 1e-9;

#[derive(Debug, Clone)]
pub struct Space {
    offset: Vec<f64>,
    width: Vec<f64>,
    /// Every parameter has both bounds.
    boxed: bool,
    names: Vec<String>,
    /// Rows a · z ≤ b with |a| = 1.
    a: DMatrix<f64>,
    b: DVector<f64>,
    /// |a| of each row in the caller's units: converts multipliers back.
    norm: Vec<f64>,
}

impl Space {
    pub fn new(p: &Problem) -> Result<Space, OptimError> {
        let n = p.names.len();
        if n == 0 || p.lower.len() != n || p.upper.len() != n {
            return Err(OptimError::Invalid(format!(
                "{n} parameters but {} lower and {} upper bounds",
                p.lower.len(),
                p.upper.len()
            )));
        }
        let mut offset = vec![0.0; n];
        let mut width = vec![1.0; n];
        for i in 0..n {
            let (lo, hi) = (p.lower[i], p.upper[i]);
            if lo.is_nan()
                || hi.is_nan()
                || lo >= hi
                || lo == f64::INFINITY
                || hi == f64::NEG_INFINITY
            {
                return Err(OptimError::Invalid(format!(
                    "{}: empty or reversed bounds [{lo}, {hi}]",
                    p.names[i]
                )));
            }
            if lo.is_finite() && hi.is_finite() {
                offset[i] = lo;
                width[i] = hi - lo;
            }
        }
        let rows = p.rows();
        for c in &rows {
            if c.coefficients.len() != n || !c.bound.is_finite() {
                return Err(OptimError::Invalid(format!(
                    "constraint {}: needs {n} finite coefficients and a finite bound",
                    c.name
                )));
            }
        }
        let m = rows.len();
        let mut a = DMatrix::zeros(m, n);
        let mut b = DVector::zeros(m);
        let mut names = Vec::with_capacity(m);
        let mut norm = Vec::with_capacity(m);
        for (r, c) in rows.into_iter().enumerate() {
            let (ax, bx) = (&c.coefficients, c.bound);
            // a_x · x ≤ b_x  ⇔  (a_x ∘ width) · z ≤ b_x - a_x · offset.
            let az: Vec<f64> = (0..n).map(|i| ax[i] * width[i]).collect();
            let bz = bx - (0..n).map(|i| ax[i] * offset[i]).sum::<f64>();
            let len = az.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(len > 0.0 && len.is_finite()) {
                return Err(OptimError::Invalid(format!(
                    "constraint {}: all coefficients are zero or not finite",
                    c.name
                )));
            }
            for i in 0..n {
                a[(r, i)] = az[i] / len;
            }
            b[r] = bz / len;
            names.push(c.name);
            norm.push(len);
        }
        Ok(Space {
            boxed: p.lower.iter().chain(&p.upper).all(|v| v.is_finite()),
            offset,
            width,
            names,
            a,
            b,
            norm,
        })
    }

    pub fn dim(&self) -> usize {
        self.offset.len()
    }

    pub fn width(&self) -> &[f64] {
        &self.width
    }

    /// How many rows the polytope has (bounds and linear constraints).
    pub fn rows(&self) -> usize {
        self.a.nrows()
    }

    pub fn is_boxed(&self) -> bool {
        self.boxed
    }

    pub fn to_x(&self, z: &[f64]) -> Vec<f64> {
        (0..self.dim())
            .map(|i| self.offset[i] + self.width[i] * z[i])
            .collect()
    }

    pub fn to_z(&self, x: &[f64]) -> Vec<f64> {
        (0..self.dim())
            .map(|i| (x[i] - self.offset[i]) / self.width[i])
            .collect()
    }

    /// b - a · z per row: non-negative where the row holds.
    fn room(&self, z: &[f64]) -> DVector<f64> {
        &self.b - &self.a * DVector::from_column_slice(z)
    }

    pub fn is_feasible(&self, z: &[f64]) -> bool {
        self.room(z).iter().all(|&r| r >= -ACTIVE_TOLERANCE)
    }

    /// The step d minimizing gᵀd + ½ dᵀB d with z + d feasible (z must be feasible) and each state constraint's
    /// linearization c_j + J_j d ≤ s_j, its elastic slack s_j ≥ 0 costing `price` s_j: a linearization that the
    /// polytope leaves no room for is met as nearly as the penalty pays for (Fletcher's Sℓ1QP). Multipliers:
    /// the rows', then the state constraints'.
    pub fn model_step(
        &self,
        hessian: &DMatrix<f64>,
        g: &[f64],
        z: &[f64],
        state: &Linearized,
    ) -> QpSolution {
        let room = self.room(z).map(|r| r.max(0.0));
        let g = DVector::from_column_slice(g);
        let m = state.violation.len();
        if m == 0 {
            return qp::solve(hessian, &g, &self.a, &room);
        }
        // Variables (d, σ) with s = s₀ + σ, s₀ = max(c, 0), so that (0, 0) is feasible as the QP needs:
        // J d - σ ≤ max(-c, 0) and -σ ≤ s₀. A tiny curvature on σ keeps the model positive definite.
        let (n, rows) = (self.dim(), self.a.nrows());
        let mut b = DMatrix::zeros(n + m, n + m);
        b.view_mut((0, 0), (n, n)).copy_from(hessian);
        let tiny = 1e-9 * (1.0 + hessian.diagonal().amax());
        let mut gs = DVector::zeros(n + m);
        gs.rows_mut(0, n).copy_from(&g);
        let mut a = DMatrix::zeros(rows + 2 * m, n + m);
        a.view_mut((0, 0), (rows, n)).copy_from(&self.a);
        let mut r = DVector::zeros(rows + 2 * m);
        r.rows_mut(0, rows).copy_from(&room);
        for (j, (&c, grad)) in state.violation.iter().zip(state.jacobian).enumerate() {
            b[(n + j, n + j)] = tiny;
            gs[n + j] = state.price;
            for (i, v) in grad.iter().enumerate() {
                a[(rows + j, i)] = *v;
            }
            a[(rows + j, n + j)] = -1.0;
            r[rows + j] = (-c).max(0.0);
            a[(rows + m + j, n + j)] = -1.0;
            r[rows + m + j] = c.max(0.0);
        }
        let solution = qp::solve(&b, &gs, &a, &r);
        QpSolution {
            step: solution.step.rows(0, n).into_owned(),
            multipliers: solution.multipliers[..rows + m].to_vec(),
        }
    }

    /// The projected-gradient step P(z - g) - z (onto the polytope and the state constraints' linearizations)
    /// and the multipliers that go with it.
    pub fn projected_gradient(&self, g: &[f64], z: &[f64], state: &Linearized) -> QpSolution {
        self.model_step(&DMatrix::identity(self.dim(), self.dim()), g, z, state)
    }

    /// Rows active at z with their multipliers (from a projected-gradient solution), in the caller's units.
    pub fn active(&self, z: &[f64], solution: &QpSolution) -> Vec<(String, f64)> {
        self.room(z)
            .iter()
            .enumerate()
            .filter(|&(_, &r)| r <= ACTIVE_TOLERANCE)
            .map(|(i, _)| {
                (
                    self.names[i].clone(),
                    solution.multipliers[i] / self.norm[i],
                )
            })
            .collect()
    }
}

/// z moved by h along coordinate i.
pub fn shifted(z: &[f64], i: usize, h: f64) -> Vec<f64> {
    let mut p = z.to_vec();
    p[i] += h;
    p
}
