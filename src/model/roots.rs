//! Scalar root finding for the inflow solves (rotor and propeller).

/// Widens `[a, b]` by doubling `b` (away from `a`) until `f` changes sign; returns both ends with their values,
/// or the last interval tried if no sign change appears within 60 doublings.
pub fn bracket(mut f: impl FnMut(f64) -> f64, a: f64, fa: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    let (mut lo, mut flo) = (a, fa);
    let (mut hi, mut fhi) = (b, f(b));
    for _ in 0..60 {
        if fhi.signum() != flo.signum() {
            break;
        }
        (lo, flo) = (hi, fhi);
        hi *= 2.0;
        fhi = f(hi);
    }
    ((lo, flo), (hi, fhi))
}

/// The root of a continuous `f` between `a` and `b` (values of opposite signs) by the Illinois variant of regula
/// falsi: superlinear, and it never leaves the bracket. Stops when the bracket is narrower than `tol`.
pub fn illinois(
    mut f: impl FnMut(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tol: f64,
) -> f64 {
    let mut side = 0;
    for _ in 0..100 {
        if (b - a).abs() < tol || fa == 0.0 || fb == 0.0 {
            break;
        }
        let m = (a * fb - b * fa) / (fb - fa);
        let fm = f(m);
        if fm.signum() == fb.signum() {
            (b, fb) = (m, fm);
            if side == -1 {
                fa /= 2.0;
            }
            side = -1;
        } else {
            (a, fa) = (m, fm);
            if side == 1 {
                fb /= 2.0;
            }
            side = 1;
        }
    }
    if fa.abs() < fb.abs() { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_roots_of_a_cubic_and_brackets_from_one_side() {
        let f = |x: f64| x * x * x - 2.0 * x - 5.0; // root 2.0945514815423265
        let ((a, fa), (b, fb)) = bracket(f, 0.0, f(0.0), 0.5);
        assert!(fa.signum() != fb.signum());
        let x = illinois(f, (a, fa), (b, fb), 1e-13);
        assert!((x - 2.094_551_481_542_326_5).abs() < 1e-12);
    }
}
