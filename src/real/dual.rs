//! Forward mode: a value carried with its derivatives in a fixed number of parameters.

use super::Real;

/// A value and its derivatives with respect to `N` parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    pub re: f64,
    pub du: [f64; N],
}

impl<const N: usize> Default for Dual<N> {
    fn default() -> Self {
        Dual::from(0.0)
    }
}

impl<const N: usize> From<f64> for Dual<N> {
    #[inline(always)]
    fn from(re: f64) -> Self {
        Dual { re, du: [0.0; N] }
    }
}

impl<const N: usize> Dual<N> {
    /// `value` as the `k`-th of a function's independent inputs (past the number's N: a constant).
    pub fn input(value: f64, k: usize) -> Self {
        let mut du = [0.0; N];
        if let Some(d) = du.get_mut(k) {
            *d = 1.0;
        }
        Dual { re: value, du }
    }

    /// `value` with derivatives not known (NaN): whatever is computed from it shows that it depends on it.
    pub fn unknown(value: f64) -> Self {
        Dual {
            re: value,
            du: [f64::NAN; N],
        }
    }

    /// f(self) given f's value and slope there: the chain rule.
    #[inline(always)]
    fn chain(self, value: f64, slope: f64) -> Self {
        Dual {
            re: value,
            du: self.du.map(|d| d * slope),
        }
    }

    /// a · self' + b · other', the derivatives of any function of two arguments.
    #[inline(always)]
    fn combine(value: f64, a: f64, x: &Self, b: f64, y: &Self) -> Self {
        let mut du = [0.0; N];
        for ((d, dx), dy) in du.iter_mut().zip(&x.du).zip(&y.du) {
            *d = a * dx + b * dy;
        }
        Dual { re: value, du }
    }
}

chain_rule_arithmetic!([const N: usize] Dual<N>);

impl<const N: usize> Real for Dual<N> {
    const DERIVATIVES: usize = N;
    #[inline(always)]
    fn chained(value: f64, slopes: &[f64], inputs: &[Self]) -> Self {
        let mut du = [0.0; N];
        for (&slope, x) in slopes.iter().zip(inputs) {
            for (d, dx) in du.iter_mut().zip(&x.du) {
                *d += slope * dx;
            }
        }
        Dual { re: value, du }
    }
    chain_rule_functions!();
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.du.iter().all(|d| d.is_finite())
    }
}
