//! The number the flight model computes with: `f64`, or a dual number that carries the derivatives of every
//! quantity with respect to the procedure's parameters alongside its value (forward-mode automatic
//! differentiation). A flight flown in dual numbers returns H(X) and its gradient (the derivative of the very
//! arithmetic the plain flight does, but for the Newton slopes that size the flap solve's steps, which are
//! carried as values: `section::Section::slopes`) in one pass, where finite differences need a flight per
//! parameter and a step chosen against the noise.
//!
//! Generic code writes a constant on the right of an operator (`x * 2.0`, not `2.0 * x`): Rust cannot promise
//! `f64: Mul<T>` for a generic `T`. Decisions (branches, table lookups, comparisons) look at the value alone,
//! `re()`, so a dual flight takes exactly the plain flight's path.

/// The arithmetic of a number that carries derivatives, by the chain rule, from its value `re`, its
/// `chain(value, slope)` (a function of it) and `Self::combine(value, a, &x, b, &y)` (a function of two): written
/// once for the dual numbers and the tape. A constant added or taken away leaves the derivatives as they are.
macro_rules! chain_rule_arithmetic {
    ([$($generics:tt)*] $number:ty) => {
        impl<$($generics)*> std::ops::Add for $number {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                Self::combine(self.re + o.re, 1.0, &self, 1.0, &o)
            }
        }
        impl<$($generics)*> std::ops::Sub for $number {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                Self::combine(self.re - o.re, 1.0, &self, -1.0, &o)
            }
        }
        impl<$($generics)*> std::ops::Mul for $number {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                Self::combine(self.re * o.re, o.re, &self, self.re, &o)
            }
        }
        impl<$($generics)*> std::ops::Div for $number {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: Self) -> Self {
                let q = self.re / o.re;
                Self::combine(q, 1.0 / o.re, &self, -q / o.re, &o)
            }
        }
        impl<$($generics)*> std::ops::Neg for $number {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                self.chain(-self.re, -1.0)
            }
        }
        impl<$($generics)*> std::ops::Add<f64> for $number {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: f64) -> Self {
                Self {
                    re: self.re + o,
                    ..self
                }
            }
        }
        impl<$($generics)*> std::ops::Sub<f64> for $number {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: f64) -> Self {
                Self {
                    re: self.re - o,
                    ..self
                }
            }
        }
        impl<$($generics)*> std::ops::Mul<f64> for $number {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: f64) -> Self {
                self.chain(self.re * o, o)
            }
        }
        impl<$($generics)*> std::ops::Div<f64> for $number {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: f64) -> Self {
                self.chain(self.re / o, 1.0 / o)
            }
        }
        impl<$($generics)*> std::ops::AddAssign for $number {
            #[inline(always)]
            fn add_assign(&mut self, o: Self) {
                *self = *self + o;
            }
        }
        impl<$($generics)*> std::ops::SubAssign for $number {
            #[inline(always)]
            fn sub_assign(&mut self, o: Self) {
                *self = *self - o;
            }
        }
    };
}

/// The elementary functions of [`Real`] for a number with `re`, `chain` and `combine` (as
/// `chain_rule_arithmetic!`), inside its `impl Real`.
macro_rules! chain_rule_functions {
    () => {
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
            Self::combine(self.re.atan2(x.re), x.re / r2, &self, -self.re / r2, &x)
        }
        #[inline(always)]
        fn hypot(self, o: Self) -> Self {
            let h = self.re.hypot(o.re);
            if h == 0.0 {
                return Self::from(0.0);
            }
            Self::combine(h, self.re / h, &self, o.re / h, &o)
        }
    };
}

mod dual;
pub mod tape;

pub use dual::Dual;
pub use tape::Taped;

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A real number with the elementary functions the model uses.
pub trait Real:
    Copy
    + Debug
    + Default
    + Send
    + Sync
    + 'static
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
{
    /// How many derivatives the number carries (0 for `f64`): a solver that iterates to convergence on the
    /// values differentiates its solution once, by the implicit function theorem, only where there are any.
    const DERIVATIVES: usize;
    /// The value, without derivatives.
    fn re(self) -> f64;
    fn sqrt(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn cos(self) -> Self;
    fn tanh(self) -> Self;
    fn ln(self) -> Self;
    fn powi(self, n: i32) -> Self;
    fn powf(self, n: f64) -> Self;
    /// atan2(self, x).
    fn atan2(self, x: Self) -> Self;
    fn hypot(self, other: Self) -> Self;
    /// The larger by value (the other where one is NaN, as `f64::max`).
    fn max(self, other: Self) -> Self {
        if self.re() >= other.re() || other.re().is_nan() {
            self
        } else {
            other
        }
    }
    fn min(self, other: Self) -> Self {
        if self.re() <= other.re() || other.re().is_nan() {
            self
        } else {
            other
        }
    }
    /// Held inside [lo, hi] by value; a held value is a constant (its derivatives vanish).
    fn clamp(self, lo: f64, hi: f64) -> Self {
        if self.re() < lo {
            Self::from(lo)
        } else if self.re() > hi {
            Self::from(hi)
        } else {
            self
        }
    }
    fn to_radians(self) -> Self {
        self * (std::f64::consts::PI / 180.0)
    }
    fn to_degrees(self) -> Self {
        self * (180.0 / std::f64::consts::PI)
    }
    fn is_finite(self) -> bool;
    /// The number `value` whose derivatives are Σ slopes_k · inputs_k′: the chain rule through a function whose
    /// slopes in its inputs were found otherwise (a blade element's, in values). A plain number: `value`.
    fn chained(value: f64, slopes: &[f64], inputs: &[Self]) -> Self;
    /// The derivatives alone, with a zero value: how a root found on the values takes its derivatives from the
    /// residual there, `root - residual.perturbation() / slope`, its value untouched.
    fn perturbation(self) -> Self {
        self - self.re()
    }
}

impl Real for f64 {
    const DERIVATIVES: usize = 0;
    #[inline(always)]
    fn chained(value: f64, _: &[f64], _: &[f64]) -> f64 {
        value
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn cos(self) -> f64 {
        f64::cos(self)
    }
    #[inline(always)]
    fn tanh(self) -> f64 {
        f64::tanh(self)
    }
    #[inline(always)]
    fn ln(self) -> f64 {
        f64::ln(self)
    }
    #[inline(always)]
    fn powi(self, n: i32) -> f64 {
        f64::powi(self, n)
    }
    #[inline(always)]
    fn powf(self, n: f64) -> f64 {
        f64::powf(self, n)
    }
    #[inline(always)]
    fn atan2(self, x: f64) -> f64 {
        f64::atan2(self, x)
    }
    #[inline(always)]
    fn hypot(self, other: f64) -> f64 {
        f64::hypot(self, other)
    }
    #[inline(always)]
    fn max(self, other: f64) -> f64 {
        f64::max(self, other)
    }
    #[inline(always)]
    fn min(self, other: f64) -> f64 {
        f64::min(self, other)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> f64 {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn to_radians(self) -> f64 {
        f64::to_radians(self)
    }
    #[inline(always)]
    fn to_degrees(self) -> f64 {
        f64::to_degrees(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A function of two variables written once for any `Real`.
    fn f<T: Real>(x: T, y: T) -> T {
        let (s, c) = x.sin_cos();
        (s * y + c.powi(3) / (y + 2.0)).sqrt() * y.powf(0.4) + x.atan2(y) - (x * y).tanh()
            + y.hypot(x).ln() * 0.5
            - (-x).max(y).clamp(-10.0, 10.0)
    }

    #[test]
    fn dual_derivatives_agree_with_central_differences() {
        let (x, y) = (0.7, 1.3);
        let d = f(Dual::<2>::input(x, 0), Dual::<2>::input(y, 1));
        assert_eq!(
            d.re,
            f(x, y),
            "the value is the plain arithmetic's, bit for bit"
        );
        let h = 1e-5;
        let dx = (f(x + h, y) - f(x - h, y)) / (2.0 * h);
        let dy = (f(x, y + h) - f(x, y - h)) / (2.0 * h);
        // Central differences err by O(h²) ≈ 1e-10 here, and round-off by ε / h ≈ 1e-11.
        assert!((d.du[0] - dx).abs() < 1e-8, "{} vs {dx}", d.du[0]);
        assert!((d.du[1] - dy).abs() < 1e-8, "{} vs {dy}", d.du[1]);
    }

    #[test]
    fn the_tape_gives_the_dual_numbers_derivatives() {
        let (x, y) = (0.7, 1.3);
        let d = f(Dual::<2>::input(x, 0), Dual::<2>::input(y, 1));
        let tape = tape::Recording::start().unwrap();
        assert!(
            tape::Recording::start().is_none(),
            "one recording per thread"
        );
        let inputs = [tape.input(x), tape.input(y)];
        let out = f(inputs[0], inputs[1]);
        assert_eq!(out.re(), d.re, "the same value, bit for bit");
        let grad = &tape.gradients(&[out, inputs[1]], &inputs).unwrap()[0];
        // The same slopes summed in another order: equal to round-off.
        for (g, du) in grad.iter().zip(d.du) {
            assert!((g - du).abs() <= 1e-14 * du.abs().max(1.0), "{g} vs {du}");
        }
        drop(tape);
        let again = tape::Recording::start().unwrap();
        assert_eq!(again.entries(), 0, "a dropped recording clears the tape");
    }
}
