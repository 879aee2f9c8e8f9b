//! The inflow angle of a blade element, φ = atan2(U_P, U_T), computed inline where blade elements almost always
//! are (air meeting the blade from ahead, |U_P| ≤ 0.66 U_T): Cephes' rational approximation of atan, accurate to
//! about 2e-16 relative, with no call and no branch inside, so that the elements of a pass overlap in the
//! processor. Elsewhere (reverse flow, steep inflow) the library's atan2.

use crate::real::Real;

/// Cephes `atan`: atan(x) = x + x z P(z) / Q(z), z = x², for |x| ≤ 0.66.
const P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136e2,
    -6.485_021_904_942_025e1,
];
const Q: [f64; 5] = [
    2.485_846_490_142_306e1,
    1.650_270_098_316_988e2,
    4.328_810_604_912_903e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];

/// atan2(up, ut) [rad].
#[inline(always)]
pub fn inflow_angle<T: Real>(up: T, ut: T) -> T {
    if in_kernel_range(up.re(), ut.re()) {
        inflow_angle_kernel(up, ut)
    } else {
        up.atan2(ut)
    }
}

/// Whether (up, ut) lies where [`inflow_angle_kernel`] holds: air from ahead, |up| ≤ 0.66 ut.
#[inline(always)]
pub fn in_kernel_range(up: f64, ut: f64) -> bool {
    ut > 0.0 && up.abs() <= 0.66 * ut
}

/// atan2(up, ut) by the rational approximation alone, valid where [`in_kernel_range`] says (elsewhere a number
/// without meaning, possibly not finite): a batch of elements computes it for all, then corrects the few outside.
#[inline(always)]
pub fn inflow_angle_kernel<T: Real>(up: T, ut: T) -> T {
    let x = up / ut;
    let z = x * x;
    let p = (((z * P[0] + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    x + x * (z * p / q)
}

#[cfg(test)]
mod tests {
    use super::inflow_angle;

    #[test]
    fn agrees_with_the_library_everywhere() {
        let mut worst: f64 = 0.0;
        for i in 0..20_001 {
            let phi = -std::f64::consts::PI + i as f64 * std::f64::consts::TAU / 20_000.0;
            for speed in [1e-3, 1.0, 250.0] {
                let (up, ut) = (speed * phi.sin(), speed * phi.cos());
                let exact = up.atan2(ut);
                worst = worst.max((inflow_angle(up, ut) - exact).abs() / exact.abs().max(1e-300));
            }
        }
        // Relative error, within a few units in the last place.
        assert!(worst < 1e-15, "worst relative error {worst:e}");
    }
}
