//! The correction of a cheap model to an expensive one: the least curved quadratic through the discrepancy
//! (expensive − cheap) at the points both were evaluated at, for the objective and each state constraint.

use nalgebra::{DMatrix, DVector};

/// A point with its values in the minimized sense: the objective (negated when maximizing), then each state
/// constraint's scaled violation -margin / scale (≤ 0 holds).
pub(super) type Point = Vec<f64>;

/// A fine point with the discrepancy fine - coarse there.
pub(super) struct Seen {
    pub z: Vec<f64>,
    pub discrepancy: Point,
}

/// The correction, for each entry e of a point: c_e(z) = d_e + g_eᵀs + ½ sᵀM_e s, s = z - base.
pub(super) struct Correction {
    base: Vec<f64>,
    value: Point,
    slopes: Vec<DVector<f64>>,
    curvatures: Vec<DMatrix<f64>>,
}

impl Correction {
    /// The least curved quadratic (min ‖M_e‖_F) through the discrepancy at every point `seen`: with the start
    /// and its n differences, the discrepancy's linear interpolant (its one-sided differences, M = 0); every
    /// later point adds the curvature it shows. Where the points leave a direction undetermined, the
    /// least-norm solution keeps the coarse model's slope there (a zero slope of the discrepancy).
    pub fn interpolating(seen: &[Seen], base: &[f64]) -> Correction {
        let n = base.len();
        let entries = seen[0].discrepancy.len();
        let m = seen.len();
        let steps: Vec<DVector<f64>> = seen.iter().map(|p| difference(&p.z, base)).collect();
        // The steps in units of the longest, so that the system's blocks are of one size.
        let unit = steps
            .iter()
            .map(|s| s.norm())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let scaled: Vec<DVector<f64>> = steps.iter().map(|s| s / unit).collect();
        // The interpolation conditions' KKT system [A X; Xᵀ 0] [λ; c; g] = [d; 0], A_ij = ½ (s_iᵀs_j)², row j
        // of X = [1, s_jᵀ]; the curvature is then M = Σ λ_j s_j s_jᵀ.
        let size = m + n + 1;
        let mut kkt = DMatrix::zeros(size, size);
        for (i, si) in scaled.iter().enumerate() {
            for (j, sj) in scaled.iter().enumerate() {
                kkt[(i, j)] = 0.5 * si.dot(sj).powi(2);
            }
            kkt[(i, m)] = 1.0;
            kkt[(m, i)] = 1.0;
            for k in 0..n {
                kkt[(i, m + 1 + k)] = si[k];
                kkt[(m + 1 + k, i)] = si[k];
            }
        }
        let mut rhs = DMatrix::zeros(size, entries);
        for (j, p) in seen.iter().enumerate() {
            for e in 0..entries {
                rhs[(j, e)] = p.discrepancy[e];
            }
        }
        let svd = kkt.svd(true, true);
        let tolerance = 1e-12 * svd.singular_values.max();
        let solution = svd
            .solve(&rhs, tolerance)
            .unwrap_or_else(|_| DMatrix::zeros(size, entries));
        let mut correction = Correction {
            base: base.to_vec(),
            value: Vec::with_capacity(entries),
            slopes: Vec::with_capacity(entries),
            curvatures: Vec::with_capacity(entries),
        };
        for e in 0..entries {
            let column = solution.column(e);
            let mut curvature = DMatrix::zeros(n, n);
            for (j, s) in scaled.iter().enumerate() {
                curvature += s * s.transpose() * column[j];
            }
            correction.value.push(column[m]);
            correction.slopes.push(DVector::from_iterator(
                n,
                (0..n).map(|k| column[m + 1 + k] / unit),
            ));
            correction.curvatures.push(curvature / (unit * unit));
        }
        correction
    }

    pub fn at(&self, z: &[f64]) -> Point {
        let s = difference(z, &self.base);
        (0..self.value.len())
            .map(|e| {
                self.value[e] + self.slopes[e].dot(&s) + 0.5 * s.dot(&(&self.curvatures[e] * &s))
            })
            .collect()
    }
}

/// a - b.
pub(super) fn difference(a: &[f64], b: &[f64]) -> DVector<f64> {
    DVector::from_iterator(a.len(), a.iter().zip(b).map(|(a, b)| a - b))
}
