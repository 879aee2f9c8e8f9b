//! How noisy an objective is, and the forward-difference step that noise calls for.
//!
//! A simulation's objective is smooth only down to a noise floor (fixed-step integration, table lookups,
//! interpolated crossings). A difference step far below the floor turns the gradient into noise; far above it,
//! curvature biases it. Moré & Wild give both halves: ECnoise measures the noise level ε from a difference table
//! of values on a short stencil (SIAM J. Sci. Comput. 33(3), 2011), and the forward-difference step that balances
//! noise and curvature μ is h = 8^{1/4} √(ε/|μ|) (ACM TOMS 38(3), 2012).

/// What ECnoise concluded from one stencil.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoiseEstimate {
    /// The noise level (standard deviation of the noise).
    Level(f64),
    /// Half or more of the values are equal: widen the stencil.
    SpacingTooSmall,
    /// The differences never settle on a noise level: the stencil still sees smooth variation, shrink it.
    SpacingTooLarge,
}

/// ECnoise (Moré & Wild 2011, Algorithm 1) on values f(x + i h p), i = 0..m, equally spaced.
pub fn ecnoise(values: &[f64]) -> NoiseEstimate {
    let nf = values.len();
    assert!(nf >= 4, "ECnoise needs at least 4 values");
    let (fmin, fmax) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if (fmax - fmin) > 0.1 * fmax.abs().max(fmin.abs()) {
        return NoiseEstimate::SpacingTooLarge;
    }
    let mut table = values.to_vec();
    let mut level = vec![0.0; nf - 1];
    let mut sign_change = vec![false; nf - 1];
    let mut gamma = 1.0;
    for j in 1..nf {
        let len = nf - j;
        for i in 0..len {
            table[i] = table[i + 1] - table[i];
        }
        if j == 1 && 2 * table[..len].iter().filter(|&&d| d == 0.0).count() >= nf {
            return NoiseEstimate::SpacingTooSmall;
        }
        // γ_j = (j!)² / (2j)!, so that γ_j E[(Δʲ noise)²] = ε².
        gamma *= 0.5 * j as f64 / (2 * j - 1) as f64;
        let mean_square = table[..len].iter().map(|d| d * d).sum::<f64>() / len as f64;
        level[j - 1] = (gamma * mean_square).sqrt();
        let (lo, hi) = table[..len]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        sign_change[j - 1] = lo * hi < 0.0;
    }
    // The noise level is where three consecutive orders agree within a factor 4 and the differences change sign.
    for k in 0..nf.saturating_sub(3) {
        let window = &level[k..k + 3];
        let lo = window.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = window.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if hi <= 4.0 * lo && sign_change[k] {
            return NoiseEstimate::Level(level[k]);
        }
    }
    NoiseEstimate::SpacingTooLarge
}

/// The forward-difference step for noise level ε and curvature μ along the coordinate (Moré & Wild 2012).
pub fn forward_step(noise: f64, curvature: f64) -> f64 {
    8f64.powf(0.25) * (noise / curvature.abs()).sqrt()
}

/// Curvature from f(x), f(x + s), f(x + 2s), if the second difference stands clear of the noise
/// (|Δ²f| ≥ 100 ε, Moré & Wild 2012): `None` asks for a larger spacing.
pub fn curvature(f0: f64, f1: f64, f2: f64, spacing: f64, noise: f64) -> Option<f64> {
    let second = f2 - 2.0 * f1 + f0;
    (second.abs() >= 100.0 * noise).then(|| second / (spacing * spacing))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ecnoise_asks_for_a_smaller_spacing_when_it_sees_only_smooth_variation() {
        let values: Vec<f64> = (0..9).map(|i| (0.3 + 1e-2 * i as f64).exp()).collect();
        assert_eq!(ecnoise(&values), NoiseEstimate::SpacingTooLarge);
        let flat = [1.0; 9];
        assert_eq!(ecnoise(&flat), NoiseEstimate::SpacingTooSmall);
    }

    #[test]
    fn step_balances_truncation_and_noise() {
        // Forward-difference error bound |μ| h / 2 + 2 ε / h; its minimum over h is at h = 2 √(ε/|μ|), and the
        // Moré-Wild step (8^{1/4} ≈ 1.68 instead of 2) stays within 2 % of that minimum error.
        let (eps, mu) = (1e-6, 40.0);
        let err = |h: f64| mu * h / 2.0 + 2.0 * eps / h;
        let best = err(2.0 * (eps / mu).sqrt());
        assert!(err(forward_step(eps, mu)) < 1.02 * best);
        assert_eq!(curvature(1.0, 1.0, 1.0 + 1e-5, 0.1, 1e-6), None);
        let mu = curvature(0.0, 0.01, 0.04, 0.1, 1e-6).unwrap();
        assert!((mu - 2.0).abs() < 1e-12);
    }
}
