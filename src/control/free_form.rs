//! Free-form procedures: φ_R(t) and θ₀(t) linear between their values at given times, held past the last. A
//! control history read from a file is one (its rows the knots), and so is the free-form optimum, whose design
//! parameters are the two curves' values at every knot. They are held to the paper's limits: the values to
//! φ_Rmax and θ₀max, the slopes between knots to λ₁ and λ₂, as linear constraints on the knots.

use super::Limits;
use crate::optim::LinearConstraint;
use std::sync::Arc;

/// Most knots a free-form procedure has (a control history's rows).
pub const MAX_KNOTS: usize = 100_000;
/// Most knots of each curve a free-form optimization moves (twice as many design parameters).
pub const MAX_FREE_KNOTS: usize = 256;

/// Whether a free-form optimization can move `count` knots of each curve: from 2 to [`MAX_FREE_KNOTS`].
pub fn check_knot_count(count: usize) -> Result<(), String> {
    if (2..=MAX_FREE_KNOTS).contains(&count) {
        Ok(())
    } else {
        Err(format!("--knots {count}: from 2 to {MAX_FREE_KNOTS}"))
    }
}

/// The times of a free-form procedure's knots [s]: strictly increasing, from one to [`MAX_KNOTS`].
#[derive(Debug, Clone, PartialEq)]
pub struct Knots(Arc<[f64]>);

impl Knots {
    pub fn new(times: Vec<f64>) -> Result<Knots, String> {
        if times.is_empty() || times.len() > MAX_KNOTS {
            return Err(format!("{} knots: from 1 to {MAX_KNOTS}", times.len()));
        }
        if let Some(t) = times.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
            return Err(format!("a knot at {t} s: the times are from 0 s on"));
        }
        if let Some(w) = times.windows(2).find(|w| w[1] <= w[0]) {
            return Err(format!(
                "the times must increase ({} s then {} s)",
                w[0], w[1]
            ));
        }
        Ok(Knots(times.into()))
    }

    pub fn times(&self) -> &[f64] {
        &self.0
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The design parameters' names: φ_R at every knot, then θ₀ at every knot.
    pub fn parameter_names(&self) -> Vec<String> {
        let n = self.len();
        (0..n)
            .map(|k| format!("phi_r_{k}"))
            .chain((0..n).map(|k| format!("theta0_{k}")))
            .collect()
    }

    /// The two curves, φ_R then θ₀, each with its name, its rate limit's name, where its values start in the
    /// parameter vector, its rate limit (λ₁, λ₂) and its cap (φ_Rmax, θ₀max).
    fn curves<'a>(
        &'a self,
        limits: &'a Limits,
    ) -> impl Iterator<Item = (&'static str, &'static str, usize, f64, f64)> + 'a {
        [
            (
                "phi_r",
                "lambda1",
                0,
                limits.phi_r_rate_deg_s,
                limits.phi_r_max_deg,
            ),
            (
                "theta0",
                "lambda2",
                self.len(),
                limits.theta0_rate_deg_s,
                limits.theta0_max_deg,
            ),
        ]
        .into_iter()
    }

    /// The rate limits λ₁ (on φ_R) and λ₂ (on θ₀) between every two knots, both ways, as linear constraints on
    /// the parameter vector (φ_R's values, then θ₀'s); the caps on the values are their boxes.
    pub fn rate_constraints(&self, limits: &Limits) -> Vec<LinearConstraint> {
        let n = self.len();
        let times = self.times();
        let mut out = Vec::with_capacity(4 * n.saturating_sub(1));
        for (curve, lambda, offset, rate, _) in self.curves(limits) {
            for k in 1..n {
                let bound = rate * (times[k] - times[k - 1]);
                for (sign, which) in [(1.0, "rise"), (-1.0, "fall")] {
                    let mut a = vec![0.0; 2 * n];
                    a[offset + k] = sign;
                    a[offset + k - 1] = -sign;
                    out.push(LinearConstraint {
                        name: format!("{curve} {which} <= {lambda} (knots {}-{k})", k - 1),
                        coefficients: a,
                        bound,
                    });
                }
            }
        }
        out
    }

    /// The worst slack (a·x − b, ≤ 0 holds) of each limit over the procedure with `values`: its rates both ways
    /// and its caps, a line each however many knots it has.
    pub fn limit_slack(&self, values: &[f64], limits: &Limits) -> Vec<(String, f64)> {
        let times = self.times();
        let mut out = Vec::new();
        for (curve, lambda, offset, rate, cap) in self.curves(limits) {
            let v = &values[offset..offset + self.len()];
            let (mut rise, mut fall) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
            for k in 1..v.len() {
                let bound = rate * (times[k] - times[k - 1]);
                rise = rise.max(v[k] - v[k - 1] - bound);
                fall = fall.max(v[k - 1] - v[k] - bound);
            }
            if v.len() > 1 {
                out.push((format!("{curve} rise <= {lambda}"), rise));
                out.push((format!("{curve} fall <= {lambda}"), fall));
            }
            let highest = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            out.push((format!("{curve} <= {curve}_max"), highest - cap));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_curve_is_linear_between_knots_and_held_beyond() {
        let knots = Knots::new(vec![1.0, 2.0, 4.0]).unwrap();
        let v = [3.0, 5.0, 1.0];
        let at = |t: f64| crate::control::polyline(knots.times(), &v, t);
        assert_eq!(at(0.0), 3.0);
        assert_eq!(at(1.5), 4.0);
        assert_eq!(at(3.0), 3.0);
        assert_eq!(at(9.0), 1.0);
        assert_eq!(at(2.0), 5.0);
    }

    #[test]
    fn knots_must_increase() {
        assert!(Knots::new(vec![]).is_err());
        assert!(Knots::new(vec![0.0, 0.0]).is_err());
        assert!(Knots::new(vec![0.0, f64::NAN]).is_err());
        assert!(Knots::new(vec![-1.0, 0.0]).is_err());
    }

    #[test]
    fn rate_limits_bind_exactly_at_lambda() {
        let limits = Limits {
            phi_r_rate_deg_s: 10.0,
            theta0_rate_deg_s: 5.0,
            phi_r_max_deg: 20.0,
            theta0_max_deg: 10.0,
        };
        let knots = Knots::new(vec![0.0, 1.0, 2.0]).unwrap();
        let c = knots.rate_constraints(&limits);
        assert_eq!(c.len(), 8);
        // φ_R rising 10° in the first second is λ₁ exactly; θ₀ falling 5.1° in one exceeds λ₂.
        let at = |x: &[f64]| c.iter().map(|c| c.slack(x)).fold(f64::MIN, f64::max);
        assert!(at(&[0.0, 10.0, 10.0, 3.0, 3.0, 3.0]).abs() < 1e-12);
        assert!(at(&[0.0, 10.0, 10.0, 8.1, 3.0, 3.0]) > 0.0);
        // The same, worst over the knots, a line per limit.
        let worst = |x: &[f64]| knots.limit_slack(x, &limits);
        let rates = |x: &[f64]| {
            worst(x)
                .iter()
                .filter(|l| l.0.contains("lambda"))
                .map(|l| l.1)
                .fold(f64::MIN, f64::max)
        };
        assert!(rates(&[0.0, 10.0, 10.0, 3.0, 3.0, 3.0]).abs() < 1e-12);
        assert!((rates(&[0.0, 10.0, 10.0, 8.1, 3.0, 3.0]) - 0.1).abs() < 1e-12);
        assert_eq!(worst(&[0.0; 6]).len(), 6);
        assert_eq!(
            worst(&[0.0, 21.0, 0.0, 0.0, 0.0, 0.0])[2],
            ("phi_r <= phi_r_max".into(), 1.0)
        );
    }
}
