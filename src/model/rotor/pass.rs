//! One pass over the disc: every blade element's velocities, angle of attack and forces from the section
//! (in batches along the span), summed over azimuth and radius into the hub loads and the first-harmonic flap
//! moment, with their slopes in the flap harmonics for the flap solve's Newton step. In dual numbers the elements
//! are computed in local numbers and each azimuth's sums carried to the parameters once.

use super::{Azimuth, BetRotor, DiscVelocity, RotorCondition, Station};
use crate::model::section::{BATCH, Batch};
use crate::real::Real;

impl BetRotor {
    /// One integration pass over the disc at given flap harmonics, in the processor's widest vectors that
    /// give the same bits: AVX2 where it has it (four elements to an instruction where the batch loops
    /// vectorize), SSE2 otherwise. Both run the same additions, multiplications, divisions and square roots in
    /// the same order, each rounded as IEEE 754 says; no fused multiply-add is switched on (it rounds once
    /// where the others round twice), so a flight's numbers do not depend on the machine
    /// (`tests::the_avx2_pass_gives_the_baseline_bits`).
    pub(super) fn pass<T: Real>(
        &self,
        c: &RotorCondition<T>,
        d: &DiscVelocity<T>,
        v_disc: T,
        flap: [T; 2],
    ) -> Pass<T> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, all `pass_avx2` needs.
            return unsafe { self.pass_avx2(c, d, v_disc, flap) };
        }
        self.pass_baseline(c, d, v_disc, flap)
    }

    /// The pass in the target's baseline instructions (SSE2 on x86-64), and inlined into `pass_avx2` in AVX2.
    #[inline(always)]
    fn pass_baseline<T: Real>(
        &self,
        c: &RotorCondition<T>,
        d: &DiscVelocity<T>,
        v_disc: T,
        flap: [T; 2],
    ) -> Pass<T> {
        let stations = (&self.azimuth[..], &self.stations[..]);
        self.pass_over(c, d, v_disc, flap, stations, |_, _, _| {})
    }

    /// The pass compiled for AVX2 (the baseline's code and all it calls are inlined into it).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn pass_avx2<T: Real>(
        &self,
        c: &RotorCondition<T>,
        d: &DiscVelocity<T>,
        v_disc: T,
        flap: [T; 2],
    ) -> Pass<T> {
        self.pass_baseline(c, d, v_disc, flap)
    }

    /// A pass over the given azimuth (sin ψ, cos ψ) and radial (r, weight, lifting) stations; `visit` sees every
    /// element as (azimuth index, station index, element).
    #[inline(always)]
    pub(super) fn pass_over<T: Real>(
        &self,
        c: &RotorCondition<T>,
        d: &DiscVelocity<T>,
        v_disc: T,
        [a1, b1]: [T; 2],
        (azimuth, stations): (&[Azimuth], &[Station]),
        mut visit: impl FnMut(usize, usize, &Element),
    ) -> Pass<T> {
        let section = self.section();
        let omega = c.omega;
        let theta = c.collective;
        let mut p = Pass::default();
        let mut batch = Batch::default();
        for (i, &(s_psi, c_psi)) in azimuth.iter().enumerate() {
            let beta = -(a1 * c_psi) - b1 * s_psi;
            let beta_rate = a1 * s_psi - b1 * c_psi; // dβ/dψ
            // A turning hub moves the element at r, (−r cos ψ, −r sin ψ) from it, up through the disc at
            // (ω × r)_z = r (q cos ψ − p sin ψ): as a flap rate of (q cos ψ − p sin ψ) / Ω.
            let beta_rate = match d.rates {
                Some([p, q]) => beta_rate + (q * c_psi - p * s_psi) / omega,
                None => beta_rate,
            };
            let (s_b, c_b) = beta.sin_cos();
            let up_base = (d.w + v_disc) * c_b + d.u * s_b * c_psi;
            let ut_base = d.u * s_psi;
            // ∂U_P/∂β, then ∂U_P/∂(a₁, b₁) = ∂U_P/∂β ∂β/∂(a₁, b₁) + r Ω ∂β'/∂(a₁, b₁).
            let dup_dbeta = -(d.w + v_disc) * s_b + d.u * c_b * c_psi;
            let dbeta = [-c_psi, -s_psi];
            let dbeta_rate = [s_psi, -c_psi];
            // Sums over the span of the normal and retarding forces and their moments, and of their slopes in
            // U_P times 1, r and r²: the flap derivatives follow from these (∂U_P/∂(a₁, b₁) is linear in r).
            // The slopes are values only (`section::Section::slopes`).
            // The elements are computed in values, with their partial derivatives in (θ, U_T, U_P) in a flight
            // in dual numbers, and each sum's derivatives in the parameters are made once per azimuth from its
            // slopes in the five numbers the elements' pitch and velocities come from: θ, Ω, U_T's base, U_P's
            // base and β'.
            let (omega_value, beta_rate_value) = (omega.re(), beta_rate.re());
            let mut sums = [0.0; 4]; // Σ F_n w, Σ F_ret w, Σ F_ret w r, Σ F_n w r
            // For F_n and F_ret: Σ w ∂F/∂(θ, U_T, U_P) times 1, r and r².
            let mut local = [[[0.0; 4]; 3]; 2];
            let (mut n0, mut n1, mut n2, mut t0, mut t1, mut t2) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for (first, span) in stations.chunks(BATCH).enumerate() {
                batch.len = span.len();
                for (k, &(r, _, lifting)) in span.iter().enumerate() {
                    batch.ut[k] = omega_value * r + ut_base.re();
                    batch.up[k] = up_base.re() + omega_value * r * beta_rate_value;
                    batch.lifting[k] = lifting;
                }
                section.forces_batch(theta.re(), &mut batch, T::DERIVATIVES > 0);
                for (k, &(r, w, _)) in span.iter().enumerate() {
                    let (f_n, f_ret) = (batch.normal[k], batch.retarding[k]);
                    visit(
                        i,
                        first * BATCH + k,
                        &Element {
                            alpha: batch.alpha[k],
                            up: batch.up[k],
                            normal_force: f_n,
                        },
                    );
                    let (wr, wn, wt) = (
                        w * r,
                        batch.normal_slope[k] * w,
                        batch.retarding_slope[k] * w,
                    );
                    sums[0] += f_n * w;
                    sums[1] += f_ret * w;
                    sums[2] += f_ret * wr;
                    sums[3] += f_n * wr;
                    if T::DERIVATIVES > 0 {
                        for ([plain, by_r, by_r2], d) in local.iter_mut().zip(&batch.partials[k]) {
                            for q in 0..4 {
                                plain[q] += w * d[q];
                                by_r[q] += wr * d[q];
                                by_r2[q] += wr * r * d[q];
                            }
                        }
                    }
                    n0 += wn;
                    n1 += wn * r;
                    n2 += wn * r * r;
                    t0 += wt;
                    t1 += wt * r;
                    t2 += wt * r * r;
                }
            }
            // U_T = Ω r + U_T base and U_P = U_P base + Ω r β': the slopes of a sum weighted by r^k in (θ, Ω,
            // U_T base, U_P base, β') from the local sums weighted by r^k and r^(k+1).
            let sources = [theta, omega, ut_base, up_base, beta_rate];
            let slopes = |[plain, by_r]: [[f64; 4]; 2]| {
                [
                    plain[0],
                    by_r[1] + beta_rate_value * by_r[2],
                    plain[1],
                    plain[2],
                    omega_value * by_r[2],
                ]
            };
            let [[n_1, n_r, n_r2], [ret_1, ret_r, ret_r2]] = local;
            let sum_slopes = [
                slopes([n_1, n_r]),
                slopes([ret_1, ret_r]),
                slopes([ret_r, ret_r2]),
                slopes([n_r, n_r2]),
            ];
            // Written out: `array::map`'s closure is not inlined into the AVX2 pass.
            let chained = |q: usize| T::chained(sums[q], &sum_slopes[q], &sources);
            let (fn_sum, fret_sum, q_sum, m_sum) = (chained(0), chained(1), chained(2), chained(3));
            // Σ g ∂U_P/∂(a₁, b₁) for a sum Σ g of slopes times 1 (g0) and r (g1).
            let dup_dbeta_value = dup_dbeta.re();
            let along = |g0: f64, g1: f64, k: usize| {
                dup_dbeta_value * dbeta[k] * g0 + omega_value * dbeta_rate[k] * g1
            };
            let fn_d = [along(n0, n1, 0), along(n0, n1, 1)];
            let fret_d = [along(t0, t1, 0), along(t0, t1, 1)];
            let q_d = [along(t1, t2, 0), along(t1, t2, 1)];
            let m_d = [along(n1, n2, 0), along(n1, n2, 1)];
            p.loads[0] += fn_sum * c_b;
            p.loads[1] += fn_sum * s_b * c_psi - fret_sum * s_psi;
            p.loads[2] += fn_sum * s_b * s_psi + fret_sum * c_psi;
            p.loads[3] -= q_sum * c_b;
            p.flap_moment[0] += m_sum * c_psi;
            p.flap_moment[1] += m_sum * s_psi;
            let (s_b, c_b, fn_sum, q_sum) = (s_b.re(), c_b.re(), fn_sum.re(), q_sum.re());
            for k in 0..2 {
                // d(cos β) = -sin β dβ, d(sin β) = cos β dβ.
                let (dc_b, ds_b) = (-(s_b * dbeta[k]), c_b * dbeta[k]);
                p.slopes[0][k] += fn_d[k] * c_b + fn_sum * dc_b;
                p.slopes[1][k] += (fn_d[k] * s_b + fn_sum * ds_b) * c_psi - fret_d[k] * s_psi;
                p.slopes[2][k] += (fn_d[k] * s_b + fn_sum * ds_b) * s_psi + fret_d[k] * c_psi;
                p.slopes[3][k] -= q_d[k] * c_b + q_sum * dc_b;
                p.jacobian[0][k] += m_d[k] * c_psi;
                p.jacobian[1][k] += m_d[k] * s_psi;
            }
        }
        p
    }
}

/// One blade element during a pass, in values.
#[derive(Debug, Clone, Copy)]
pub(super) struct Element {
    /// Angle of attack [rad].
    pub(super) alpha: f64,
    /// Velocity through the disc, down positive [m/s] (U_P).
    pub(super) up: f64,
    /// Force per unit span normal to the disc, up positive [N/m].
    pub(super) normal_force: f64,
}

/// Sums of one pass over the disc (already multiplied by N_b / N_ψ).
#[derive(Debug, Default)]
pub(super) struct Pass<T> {
    /// Thrust, forward force (in the disc plane), side force and aerodynamic torque, in the disc frame.
    pub(super) loads: [T; 4],
    /// Their derivatives in (a₁, b₁).
    pub(super) slopes: [[f64; 2]; 4],
    /// First-harmonic flap moment (cos ψ, sin ψ components), and its Jacobian in (a₁, b₁).
    pub(super) flap_moment: [T; 2],
    pub(super) jacobian: [[f64; 2]; 2],
}

#[cfg(test)]
mod tests {
    use super::super::{BetRotor, RotorCondition, RotorSpec};
    use super::Pass;
    use crate::model::airfoil::Airfoil;
    use crate::model::atmosphere::Air;
    use crate::real::Dual;

    /// A rotor with the default aircraft's geometry and section (its numbers written out: the test compares
    /// two compilations of one pass, which any rotor serves).
    fn rotor() -> BetRotor {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/airfoils");
        let polars: Vec<_> = [
            "re3.0e5_m0.06",
            "re6.0e5_m0.13",
            "re1.0e6_m0.21",
            "re1.5e6_m0.32",
            "re2.0e6_m0.43",
            "re2.5e6_m0.54",
        ]
        .map(|re| dir.join(format!("naca8h12_{re}.pol")))
        .into();
        let spec = RotorSpec {
            blades: 2,
            radius_m: 4.3,
            chord_m: 0.2,
            root_cutout_m: 0.65,
            tip_loss_factor: 0.97,
            inertia_kgm2: 260.0,
            hub_height_m: 2.3,
            polars: Vec::new(),
            airfoil: "NACA 8-H-12".into(),
        };
        let airfoil = Airfoil::load("NACA 8-H-12", &polars, (4.3 - 0.65) / 0.2).unwrap();
        BetRotor::new(spec, airfoil, Air::default())
    }

    /// Every number of a pass, as bits: values and derivatives.
    fn bits<T: Copy + Into<Dual<2>>>(p: &Pass<T>) -> Vec<u64> {
        let mut out = Vec::new();
        for &v in p.loads.iter().chain(&p.flap_moment) {
            let v: Dual<2> = v.into();
            out.push(v.re.to_bits());
            out.extend(v.du.map(f64::to_bits));
        }
        out.extend(p.slopes.iter().flatten().map(|v| v.to_bits()));
        out.extend(p.jacobian.iter().flatten().map(|v| v.to_bits()));
        out
    }

    /// Conditions over the takeoff's range and beyond it: rotor speeds from a slow prerotation to an overspeed,
    /// collective from negative to the stop, the shaft level to 24° back, hovering to 45 m/s and climbing or
    /// sinking, inflow and flap from none to large (stalled and reversed elements included).
    fn conditions() -> Vec<(RotorCondition, [f64; 2], f64)> {
        let mut out = Vec::new();
        for (i, rpm) in [120.0, 260.0, 380.0, 520.0].into_iter().enumerate() {
            for (j, collective) in [-2.0f64, 1.5, 4.0, 12.0].into_iter().enumerate() {
                for (k, speed) in [0.0, 9.0, 22.0, 45.0].into_iter().enumerate() {
                    let shaft = 6.0 * (i + j) as f64 % 24.0;
                    let climb = [-3.0, 0.0, 2.0, 5.0][(j + k) % 4];
                    out.push((
                        RotorCondition {
                            omega: rpm * std::f64::consts::PI / 30.0,
                            collective: collective.to_radians(),
                            shaft_tilt: shaft.to_radians(),
                            velocity: [speed, climb],
                            height: 2.3 + 3.0 * k as f64,
                        },
                        [0.02 * (k as f64 - 1.5), 0.015 * (j as f64 - 1.5)],
                        [0.0, 1.0, 3.0, 8.0][(i + k) % 4],
                    ));
                }
            }
        }
        out
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_avx2_pass_gives_the_baseline_bits() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("this processor has no AVX2: the baseline pass is the only one");
            return;
        }
        let rotor = rotor();
        for (c, flap, v_disc) in conditions() {
            let d = BetRotor::disc_velocity(&c);
            let base = rotor.pass_baseline(&c, &d, v_disc, flap);
            // SAFETY: the processor has AVX2 (checked above).
            let wide = unsafe { rotor.pass_avx2(&c, &d, v_disc, flap) };
            assert_eq!(
                bits(&base),
                bits(&wide),
                "at {c:?}, flap {flap:?}, inflow {v_disc}"
            );
            // The same in dual numbers, the derivatives in the rotor speed and the collective.
            let seed = |v: f64, k: usize| {
                let mut x = Dual::<2>::from(v);
                x.du[k] = 1.0;
                x
            };
            let cd = RotorCondition {
                omega: seed(c.omega, 0),
                collective: seed(c.collective, 1),
                shaft_tilt: c.shaft_tilt.into(),
                velocity: c.velocity.map(Dual::from),
                height: c.height.into(),
            };
            let (dd, flap_d) = (BetRotor::disc_velocity(&cd), flap.map(Dual::from));
            let base = rotor.pass_baseline(&cd, &dd, v_disc.into(), flap_d);
            // SAFETY: as above.
            let wide = unsafe { rotor.pass_avx2(&cd, &dd, v_disc.into(), flap_d) };
            assert_eq!(bits(&base), bits(&wide), "dual numbers at {c:?}");
        }
    }

    /// The elements' partial derivatives in (θ, U_T, U_P), written out in `Section::forces_batch`, are those of
    /// the element in dual numbers to round-off: over pitches, speeds and inflows that reach stalled, reversed
    /// and non-lifting elements, Reynolds numbers below, inside and above the polars', and air at sea level and
    /// at 3000 m (its compressibility factor).
    #[test]
    fn the_partials_are_the_dual_numbers() {
        use crate::model::atmosphere::Atmosphere;
        use crate::model::section::{BATCH, Batch};
        let rotor = rotor();
        for air in [rotor.air, Atmosphere::standard_at(3000.0).air()] {
            let rotor = rotor.with_air(air);
            let section = rotor.section();
            for theta in [-2.0f64, 4.0, 12.0, 30.0].map(f64::to_radians) {
                for lifting in [true, false] {
                    let velocities: Vec<(f64, f64)> = [-20.0, 3.0, 60.0, 220.0]
                        .into_iter()
                        .flat_map(|ut| [-30.0, -2.0, 0.5, 15.0, 40.0].map(|up| (ut, up)))
                        .collect();
                    for chunk in velocities.chunks(BATCH) {
                        let mut batch = Batch {
                            len: chunk.len(),
                            ..Batch::default()
                        };
                        for (k, &(ut, up)) in chunk.iter().enumerate() {
                            (batch.ut[k], batch.up[k], batch.lifting[k]) = (ut, up, lifting);
                        }
                        section.forces_batch(theta, &mut batch, true);
                        for (k, &(ut, up)) in chunk.iter().enumerate() {
                            let e = section.forces(
                                Dual::<3>::input(theta, 0),
                                Dual::<3>::input(ut, 1),
                                Dual::<3>::input(up, 2),
                                lifting,
                            );
                            for (which, f) in [e.normal, e.retarding].into_iter().enumerate() {
                                let value = [batch.normal[k], batch.retarding[k]][which];
                                assert_eq!(value.to_bits(), f.re.to_bits(), "value at {ut}, {up}");
                                // Scale: the force's size per unit of each input (θ in radians).
                                let scale = f.du.iter().fold(f.re.abs(), |m, d| m.max(d.abs()));
                                for q in 0..3 {
                                    let got = batch.partials[k][which][q];
                                    assert!(
                                        (got - f.du[q]).abs() <= 1e-11 * scale.max(1.0),
                                        "∂F{which}/∂x{q} at θ {theta}, U_T {ut}, U_P {up}, \
                                         lifting {lifting}: {got} against {}",
                                        f.du[q]
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}
