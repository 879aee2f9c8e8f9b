//! Forward mode: a value carried with its derivatives in a fixed number of parameters.

use super::Real;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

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

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Dual::combine(self.re + o.re, 1.0, &self, 1.0, &o)
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Dual::combine(self.re - o.re, 1.0, &self, -1.0, &o)
    }
}
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Dual::combine(self.re * o.re, o.re, &self, self.re, &o)
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        Dual::combine(q, 1.0 / o.re, &self, -q / o.re, &o)
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.chain(-self.re, -1.0)
    }
}
impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: f64) -> Self {
        Dual {
            re: self.re + o,
            du: self.du,
        }
    }
}
impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: f64) -> Self {
        Dual {
            re: self.re - o,
            du: self.du,
        }
    }
}
impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        self.chain(self.re * o, o)
    }
}
impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        self.chain(self.re / o, 1.0 / o)
    }
}
impl<const N: usize> AddAssign for Dual<N> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<const N: usize> SubAssign for Dual<N> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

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
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        self.chain(r, 0.5 / r)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline(always)]
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        self.chain(t, 1.0 - t * t)
    }
    #[inline(always)]
    fn ln(self) -> Self {
        self.chain(self.re.ln(), 1.0 / self.re)
    }
    #[inline(always)]
    fn powi(self, n: i32) -> Self {
        self.chain(self.re.powi(n), f64::from(n) * self.re.powi(n - 1))
    }
    #[inline(always)]
    fn powf(self, n: f64) -> Self {
        let p = self.re.powf(n);
        self.chain(p, n * p / self.re)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        let r2 = self.re * self.re + x.re * x.re;
        Dual::combine(self.re.atan2(x.re), x.re / r2, &self, -self.re / r2, &x)
    }
    #[inline(always)]
    fn hypot(self, o: Self) -> Self {
        let h = self.re.hypot(o.re);
        if h == 0.0 {
            return Dual::from(0.0);
        }
        Dual::combine(h, self.re / h, &self, o.re / h, &o)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.du.iter().all(|d| d.is_finite())
    }
}
