//! The 6-DOF aircraft's modes of motion about a level trim ([`super::level_flight`]), stick fixed: the state's
//! rates linearized by central differences in twelve coordinates — the body velocities u, v, w, roll and pitch,
//! the body rates, the rotor speed, its inflow and the two teeter angles — and the eigenvalues of that matrix,
//! each named by the coordinates its eigenvector moves (Houston's and Padfield's names for the gyroplane's modes).
//!
//! Position and heading are left out: in still air out of ground effect nothing depends on them (their modes
//! are the four zero eigenvalues of a free flight).

use super::level_flight::{HandsOff, LevelFlight};
use crate::model::vector::{Attitude, Vec3};
use crate::real::{Dual, Real};
use crate::sim::State;
use crate::sim::state::{ATTITUDE, INFLOW, OMEGA, RATES, TEETER, VX, VY, VZ};
use nalgebra::{Complex, DMatrix, DVector, Schur};

/// The coordinates of the linear model, in this order.
pub const COORDINATES: [&str; 12] = [
    "u",
    "v",
    "w",
    "roll",
    "pitch",
    "p",
    "q",
    "r",
    "rotor speed",
    "inflow",
    "teeter long",
    "teeter lat",
];
pub const N: usize = COORDINATES.len();

/// One mode: an eigenvalue (its conjugate is not listed) and the name of its motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub name: &'static str,
    pub eigenvalue: Complex<f64>,
}

impl Mode {
    /// Undamped natural frequency |λ| [rad/s].
    pub fn frequency(&self) -> f64 {
        self.eigenvalue.norm()
    }
    /// Damping ratio −Re λ / |λ| (1 for a real root that decays, −1 for one that grows).
    pub fn damping(&self) -> f64 {
        -self.eigenvalue.re / self.frequency().max(f64::MIN_POSITIVE)
    }
    /// Period of the oscillation 2π / Im λ [s]; none for a real root.
    pub fn period(&self) -> Option<f64> {
        (self.eigenvalue.im > 0.0).then(|| 2.0 * std::f64::consts::PI / self.eigenvalue.im)
    }
}

/// The linear model's coordinates of state `s`: the centre of gravity's velocity in body axes, roll and pitch,
/// the body rates and the rotor's states.
pub fn coordinates<T: Real>(s: &State<T>) -> [T; N] {
    let attitude = Attitude([0, 1, 2, 3].map(|i| s[ATTITUDE + i])).normalized();
    let velocity: Vec3<T> = attitude.to_body([s[VX], s[VY], s[VZ]]);
    let [roll, pitch, _] = attitude.euler();
    [
        velocity[0],
        velocity[1],
        velocity[2],
        roll,
        pitch,
        s[RATES],
        s[RATES + 1],
        s[RATES + 2],
        s[OMEGA],
        s[INFLOW],
        s[TEETER],
        s[TEETER + 1],
    ]
}

/// The trim state with its coordinates moved to `z` (the heading kept).
pub fn state_of(trim: &State, z: &[f64; N]) -> State {
    let [_, _, yaw] = Attitude([0, 1, 2, 3].map(|i| trim[ATTITUDE + i])).euler();
    let attitude = Attitude::from_euler(z[3], z[4], yaw);
    let velocity = attitude.to_runway([z[0], z[1], z[2]]);
    let mut s = *trim;
    s[ATTITUDE..ATTITUDE + 4].copy_from_slice(&attitude.0);
    (s[VX], s[VY], s[VZ]) = (velocity[0], velocity[1], velocity[2]);
    s[RATES..RATES + 3].copy_from_slice(&z[5..8]);
    (s[OMEGA], s[INFLOW], s[TEETER], s[TEETER + 1]) = (z[8], z[9], z[10], z[11]);
    s
}

/// The coordinates' rates at `z`: the state's rates carried through the coordinates' definition exactly, by a
/// dual number along them.
fn coordinate_rates(model: &HandsOff, trim: &LevelFlight, z: &[f64; N]) -> [f64; N] {
    let s = state_of(&trim.state, z);
    let d = model.rates(&s, trim.prop_pitch);
    let moving: State<Dual<1>> = std::array::from_fn(|i| Dual {
        re: s[i],
        du: [d[i]],
    });
    coordinates(&moving).map(|c| c.du[0])
}

/// The linear model's matrix A (ż = A z) about `trim`, by central differences with steps small beside each
/// coordinate's motion in a mode and large beside the rates' rounding.
pub fn linearize(model: &HandsOff, trim: &LevelFlight) -> DMatrix<f64> {
    let z0 = coordinates(&trim.state);
    let speed = model.airspeed_mps;
    let steps = [
        1e-4 * speed,
        1e-4 * speed,
        1e-4 * speed,
        1e-5,
        1e-5,
        1e-5,
        1e-5,
        1e-5,
        1e-5 * z0[8],
        1e-4,
        1e-6,
        1e-6,
    ];
    let mut a = DMatrix::zeros(N, N);
    for (j, h) in steps.iter().enumerate() {
        let (mut up, mut down) = (z0, z0);
        up[j] += h;
        down[j] -= h;
        let (fp, fm) = (
            coordinate_rates(model, trim, &up),
            coordinate_rates(model, trim, &down),
        );
        for i in 0..N {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    a
}

/// The modes of `a`, one per real root or conjugate pair, slowest first, each named after the root of the
/// decoupled longitudinal or lateral model nearest it (the textbook's identification: the coupling moves the
/// roots, it does not change which motion each is). An error where the eigenvalues cannot be found.
pub fn modes(a: &DMatrix<f64>, trim: &LevelFlight) -> Result<Vec<Mode>, String> {
    let mut named: Vec<(Complex<f64>, &'static str)> = Vec::new();
    for (block, namer) in [
        (&LONGITUDINAL[..], longitudinal_names as Namer),
        (&LATERAL[..], lateral_names),
    ] {
        let sub = DMatrix::from_fn(block.len(), block.len(), |i, j| a[(block[i], block[j])]);
        let roots = eigenvalues(&sub)?;
        let shares: Vec<Shares> = roots
            .iter()
            .map(|&l| Shares::of(&eigenvector(&sub, l), block, l, trim))
            .collect();
        let names = namer(&roots, &shares);
        named.extend(roots.into_iter().zip(names));
    }
    let mut modes: Vec<Mode> = nearest(&eigenvalues(a)?, &named)
        .into_iter()
        .filter(|m| m.eigenvalue.im >= 0.0)
        .collect();
    modes.sort_by(|x, y| x.frequency().total_cmp(&y.frequency()));
    Ok(modes)
}

/// Most QR iterations of the Schur decomposition: nalgebra's own default has no bound, and a matrix of a
/// strange aircraft must not run for ever.
const MAX_SCHUR_ITERATIONS: usize = 10_000;

/// The eigenvalues of `a`, by the real Schur form.
fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, String> {
    if !a.iter().all(|x| x.is_finite()) {
        return Err("the linearized rates are not finite".into());
    }
    Schur::try_new(a.clone(), f64::EPSILON, MAX_SCHUR_ITERATIONS)
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
        .ok_or_else(|| {
            format!("the eigenvalues did not converge in {MAX_SCHUR_ITERATIONS} iterations")
        })
}

type Namer = fn(&[Complex<f64>], &[Shares]) -> Vec<&'static str>;

/// The decoupled models' coordinates (indices into [`COORDINATES`]).
const LONGITUDINAL: [usize; 7] = [0, 2, 4, 6, 8, 9, 10];
const LATERAL: [usize; 5] = [1, 3, 5, 7, 11];

/// Each root of `coupled` with the name of the `named` root nearest it, the closest pairs matched first.
fn nearest(coupled: &[Complex<f64>], named: &[(Complex<f64>, &'static str)]) -> Vec<Mode> {
    let mut pairs: Vec<(f64, usize, usize)> = coupled
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            named
                .iter()
                .enumerate()
                .map(move |(j, (d, _))| ((c - d).norm(), i, j))
        })
        .collect();
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (mut used_c, mut used_n) = (vec![false; coupled.len()], vec![false; named.len()]);
    let mut modes = Vec::new();
    for (_, i, j) in pairs {
        if !used_c[i] && !used_n[j] {
            (used_c[i], used_n[j]) = (true, true);
            modes.push(Mode {
                name: named[j].1,
                eigenvalue: coupled[i],
            });
        }
    }
    modes
}

/// The eigenvector of `a` for its eigenvalue `l`, by one step of inverse iteration (the shift a hair off the
/// root, so the solve's matrix is regular and its solution the eigenvector, magnified).
fn eigenvector(a: &DMatrix<f64>, l: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let hair = 1e-9 * l.norm().max(1e-6);
    let shift = l + Complex::new(hair, hair);
    let m = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(a[(i, j)], 0.0)
            - if i == j {
                shift
            } else {
                Complex::new(0.0, 0.0)
            }
    });
    let b = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.0));
    let v = m.lu().solve(&b).unwrap_or(b);
    let norm = v.norm();
    v / Complex::new(norm.max(f64::MIN_POSITIVE), 0.0)
}

/// How much of a mode's motion is in the rotor speed, the inflow and the teeter: velocities as
/// the angles they turn the flight path through (over the airspeed), rates as the angles they turn the body
/// through in the mode (over |λ|), the rotor speed as its fraction of the trim's, the inflow over the airspeed.
#[derive(Debug, Clone, Copy)]
struct Shares {
    rotor_speed: f64,
    inflow: f64,
    teeter: f64,
}

impl Shares {
    /// The shares of eigenvector `v` of the decoupled model with coordinates `block`.
    fn of(
        v: &DVector<Complex<f64>>,
        block: &[usize],
        l: Complex<f64>,
        trim: &LevelFlight,
    ) -> Shares {
        let speed = trim.airspeed_mps;
        let rate = l.norm().max(1e-3);
        let scale = |k: usize| match k {
            0..=2 | 9 => 1.0 / speed,
            5..=7 => 1.0 / rate,
            8 => 1.0 / trim.state[OMEGA],
            _ => 1.0,
        };
        let e: Vec<f64> = block
            .iter()
            .enumerate()
            .map(|(i, &k)| (v[i].norm() * scale(k)).powi(2))
            .collect();
        let total = e.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        let sum = |of: &[usize]| {
            block
                .iter()
                .zip(&e)
                .filter(|(k, _)| of.contains(k))
                .map(|(_, x)| x)
                .sum::<f64>()
                / total
        };
        Shares {
            rotor_speed: sum(&[8]),
            inflow: sum(&[9]),
            teeter: sum(&[10, 11]),
        }
    }
}

/// The root with the largest share by `share` among those not yet named (a conjugate pair takes the name
/// together).
fn claim(
    names: &mut [&'static str],
    roots: &[Complex<f64>],
    shares: &[Shares],
    share: impl Fn(&Shares) -> f64,
    name: &'static str,
) {
    let best = (0..roots.len())
        .filter(|&i| names[i].is_empty())
        .max_by(|&i, &j| share(&shares[i]).total_cmp(&share(&shares[j])));
    if let Some(i) = best {
        name_with_conjugate(names, roots, i, name);
    }
}

fn name_with_conjugate(
    names: &mut [&'static str],
    roots: &[Complex<f64>],
    i: usize,
    name: &'static str,
) {
    names[i] = name;
    if roots[i].im != 0.0
        && let Some(j) = (0..roots.len()).find(|&j| {
            j != i
                && names[j].is_empty()
                && (roots[j] - roots[i].conj()).norm() < 1e-9 * (1.0 + roots[i].norm())
        })
    {
        names[j] = name;
    }
}

/// The unnamed roots, slowest first.
fn unnamed(names: &[&str], roots: &[Complex<f64>]) -> Vec<usize> {
    let mut left: Vec<usize> = (0..roots.len()).filter(|&i| names[i].is_empty()).collect();
    left.sort_by(|&i, &j| roots[i].norm().total_cmp(&roots[j].norm()));
    left
}

/// The longitudinal model's roots: the inflow's, the teeter's and the rotor speed's own modes are those each
/// state moves most; of the rigid body's, the slowest oscillation is the phugoid and the rest, an oscillation
/// or two real roots where it is overdamped, the short period.
fn longitudinal_names(roots: &[Complex<f64>], shares: &[Shares]) -> Vec<&'static str> {
    let mut names = vec![""; roots.len()];
    claim(&mut names, roots, shares, |s| s.inflow, "inflow");
    claim(&mut names, roots, shares, |s| s.teeter, "teeter_long");
    claim(&mut names, roots, shares, |s| s.rotor_speed, "rotor_speed");
    if let Some(&i) = unnamed(&names, roots).iter().find(|&&i| roots[i].im != 0.0) {
        name_with_conjugate(&mut names, roots, i, "phugoid");
    }
    for i in unnamed(&names, roots) {
        names[i] = "short_period";
    }
    names
}

/// The lateral model's roots: the teeter's own mode is the one it moves most (at low speed an oscillation with
/// the roll, Padfield's roll/flap mode); of the rigid body's, the oscillation is the Dutch roll, the fastest real
/// root the roll subsidence and the slowest the spiral (a lone real root is the spiral when slower than the
/// Dutch roll).
fn lateral_names(roots: &[Complex<f64>], shares: &[Shares]) -> Vec<&'static str> {
    let mut names = vec![""; roots.len()];
    claim(&mut names, roots, shares, |s| s.teeter, "teeter_lat");
    let dutch_roll = unnamed(&names, roots)
        .into_iter()
        .find(|&i| roots[i].im != 0.0);
    if let Some(i) = dutch_roll {
        name_with_conjugate(&mut names, roots, i, "dutch_roll");
    }
    let real = unnamed(&names, roots);
    match real[..] {
        [] => {}
        [i] => {
            let slow = dutch_roll.is_none_or(|d| roots[i].norm() < roots[d].norm());
            names[i] = if slow { "spiral" } else { "roll_subsidence" };
        }
        [first, .., last] => {
            names[first] = "spiral";
            names[last] = "roll_subsidence";
        }
    }
    for i in unnamed(&names, roots) {
        names[i] = "lateral";
    }
    names
}
