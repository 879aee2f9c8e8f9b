//! The quadratic subproblem of a linearly constrained quasi-Newton step: a small dense convex QP
//!
//!   minimize ½ dᵀB d + gᵀd   subject to   A d ≤ r,   with r ≥ 0 (d = 0 is feasible),
//!
//! solved exactly by a primal active-set method (Nocedal & Wright, Numerical Optimization, Algorithm 16.3).
//! Every constraint added to the working set blocks a step that the working set allows, so it is linearly
//! independent of the set and the KKT matrix stays regular even when constraints are degenerate at d = 0.

use nalgebra::{DMatrix, DVector};

/// The minimizer and one Lagrange multiplier per row of A (zero for rows not in the final working set).
#[derive(Debug, Clone)]
pub struct QpSolution {
    pub step: DVector<f64>,
    pub multipliers: Vec<f64>,
}

/// Solves the QP. `b` must be symmetric positive definite.
pub fn solve(b: &DMatrix<f64>, g: &DVector<f64>, a: &DMatrix<f64>, r: &DVector<f64>) -> QpSolution {
    let n = g.len();
    let m = a.nrows();
    let mut d = DVector::zeros(n);
    let mut working: Vec<usize> = Vec::new();
    let mut multipliers = vec![0.0; m];
    let scale = 1.0 + g.amax();
    // Each pass either adds a constraint, drops one, or finishes; degenerate cycling is cut off by the cap.
    for _ in 0..10 * (n + m + 1) {
        let k = working.len();
        let mut kkt = DMatrix::zeros(n + k, n + k);
        kkt.view_mut((0, 0), (n, n)).copy_from(b);
        for (j, &i) in working.iter().enumerate() {
            for c in 0..n {
                kkt[(n + j, c)] = a[(i, c)];
                kkt[(c, n + j)] = a[(i, c)];
            }
        }
        let mut rhs = DVector::zeros(n + k);
        rhs.rows_mut(0, n).copy_from(&-(b * &d + g));
        let Some(solution) = kkt.lu().solve(&rhs) else {
            break;
        };
        let p = solution.rows(0, n).into_owned();
        let lambda = solution.rows(n, k);
        if p.amax() <= 1e-13 * (1.0 + d.amax()) {
            // Stationary on the working set: done if every multiplier is non-negative, else release the
            // constraint whose multiplier says the objective falls fastest by leaving it.
            let most_negative = (0..k).min_by(|&x, &y| lambda[x].total_cmp(&lambda[y]));
            match most_negative {
                Some(j) if lambda[j] < -1e-12 * scale => {
                    working.remove(j);
                }
                _ => {
                    multipliers.fill(0.0);
                    for (j, &i) in working.iter().enumerate() {
                        multipliers[i] = lambda[j].max(0.0);
                    }
                    return QpSolution {
                        step: d,
                        multipliers,
                    };
                }
            }
            continue;
        }
        let mut alpha = 1.0;
        let mut blocking = None;
        for i in (0..m).filter(|i| !working.contains(i)) {
            let ap = a.row(i).transpose().dot(&p);
            if ap > 1e-14 * p.amax() * a.row(i).amax() {
                let room = (r[i] - a.row(i).transpose().dot(&d)).max(0.0);
                if room / ap < alpha {
                    alpha = room / ap;
                    blocking = Some(i);
                }
            }
        }
        d += alpha * p;
        if let Some(i) = blocking {
            working.push(i);
        }
    }
    QpSolution {
        step: d,
        multipliers,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qp(b: &[f64], g: &[f64], a: &[f64], r: &[f64]) -> QpSolution {
        let n = g.len();
        solve(
            &DMatrix::from_row_slice(n, n, b),
            &DVector::from_column_slice(g),
            &DMatrix::from_row_slice(r.len(), n, a),
            &DVector::from_column_slice(r),
        )
    }

    #[test]
    fn unconstrained_step_is_the_newton_step() {
        let s = qp(&[2.0, 0.0, 0.0, 4.0], &[-2.0, 4.0], &[], &[]);
        assert!((s.step[0] - 1.0).abs() < 1e-14 && (s.step[1] + 1.0).abs() < 1e-14);
    }

    /// Nocedal & Wright Example 16.4: min (x1-1)² + (x2-2.5)² over a polygon, from x = (2, 0) where two
    /// constraints are active; the solution is (1.4, 1.7) with the first constraint active, multiplier 0.8.
    #[test]
    fn textbook_example_from_a_degenerate_start() {
        let x0 = [2.0, 0.0];
        let a = [-1.0, 2.0, 1.0, 2.0, 1.0, -2.0, -1.0, 0.0, 0.0, -1.0];
        let b = [2.0, 6.0, 2.0, 0.0, 0.0];
        let r: Vec<f64> = (0..5)
            .map(|i| b[i] - a[2 * i] * x0[0] - a[2 * i + 1] * x0[1])
            .collect();
        // f = (x-1)² + (y-2.5)²: B = 2I, g at x0 = (2, -5).
        let s = qp(&[2.0, 0.0, 0.0, 2.0], &[2.0, -5.0], &a, &r);
        assert!((x0[0] + s.step[0] - 1.4).abs() < 1e-12);
        assert!((x0[1] + s.step[1] - 1.7).abs() < 1e-12);
        assert!((s.multipliers[0] - 0.8).abs() < 1e-12);
        assert!(s.multipliers[1..].iter().all(|&l| l == 0.0));
    }
}
