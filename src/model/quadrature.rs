//! Gauss-Legendre quadrature: exact for polynomials of degree 2n - 1, so a few radial stations integrate the
//! smooth blade loading accurately, and the sums stay smooth in every input (no station jumps in or out).

/// Nodes and weights of the n-point Gauss-Legendre rule mapped to [a, b].
pub fn gauss_legendre(n: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        // Newton iteration on P_n from the Chebyshev-like initial guess.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            // p1 = P_n(x), p0 = P_{n-1}(x)
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (b - a) * x + 0.5 * (a + b), 0.5 * (b - a) * w));
    }
    out.sort_by(|p, q| p.0.total_cmp(&q.0));
    out
}

#[cfg(test)]
mod tests {
    use super::gauss_legendre;

    #[test]
    fn integrates_polynomials_up_to_degree_2n_minus_1_exactly() {
        for n in 1..=12 {
            let rule = gauss_legendre(n, 0.3, 2.0);
            for deg in 0..(2 * n) as i32 {
                let sum: f64 = rule.iter().map(|&(x, w)| w * x.powi(deg)).sum();
                let exact = (2f64.powi(deg + 1) - 0.3f64.powi(deg + 1)) / (deg + 1) as f64;
                assert!(
                    (sum - exact).abs() < 1e-12 * exact.abs().max(1.0),
                    "n={n} deg={deg}"
                );
            }
        }
    }
}
