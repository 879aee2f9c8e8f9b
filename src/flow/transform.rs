//! One direction's second difference and its diagonalization, the pressure solve's building block: on equal
//! cells a fast transform (O(n log n) per line): the Hartley transform for periodic ends, the cosine or sine
//! transform of type II (the same condition at both ends) or of type IV (zero gradient at one end, zero pressure
//! at the other); on stretched cells the operator's own eigenvectors, applied to a whole layer's lines at once as
//! one matrix product (GEMM). And the operator's three diagonals, for the direction solved by elimination.

use super::grid::Line;
use nalgebra::{DMatrix, SymmetricEigen};
use rustdct::rustfft::{Fft, FftPlanner, num_complex::Complex};
use rustdct::{DctPlanner, TransformType2And3, TransformType4};
use std::f64::consts::PI;
use std::sync::Arc;

/// The pressure condition at one end of a direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// Zero normal gradient (walls, inflow).
    Neumann,
    /// Zero pressure on the boundary face (outflow).
    Dirichlet,
}

/// The pressure conditions of one direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ends {
    Periodic,
    Bounded(End, End),
}

/// A fast transform onto the eigenvectors of one direction's second difference.
pub(super) enum Kind {
    /// cas(2π k n / N): its own inverse up to N; computed from a complex FFT.
    Hartley(Arc<dyn Fft<f64>>),
    /// Zero gradient at both ends: DCT-II forward, DCT-III back.
    Cosine(Arc<dyn TransformType2And3<f64>>),
    /// Zero pressure at both ends: DST-II forward, DST-III back.
    Sine(Arc<dyn TransformType2And3<f64>>),
    /// Zero gradient low, zero pressure high: DCT-IV both ways.
    QuarterCosine(Arc<dyn TransformType4<f64>>),
    /// Zero pressure low, zero gradient high: DST-IV both ways.
    QuarterSine(Arc<dyn TransformType4<f64>>),
    /// Stretched cells: the operator's eigenvectors, forward and back, each stored by columns (column m at
    /// m n..(m + 1) n); a layer's lines go through them at once, as one matrix product.
    Dense { forward: Vec<f64>, back: Vec<f64> },
}

/// One direction's transform and the operator's eigenvalues in its order.
pub(super) struct Transform {
    kind: Kind,
    pub values: Vec<f64>,
    /// Forward then back multiplies by this.
    pub norm: f64,
    /// The scratch it needs, in its own numbers (complex for the Hartley transform, real for the others).
    scratch: usize,
}

impl Transform {
    fn new(n: usize, h: f64, ends: Ends) -> Transform {
        let c = 1.0 / (h * h);
        let eigen = |angle: &dyn Fn(usize) -> f64| -> Vec<f64> {
            (0..n).map(|k| -4.0 * c * angle(k).sin().powi(2)).collect()
        };
        let nf = n as f64;
        let mut dct = DctPlanner::new();
        let (kind, values) = match ends {
            Ends::Periodic => {
                let fft = FftPlanner::new().plan_fft_forward(n);
                (Kind::Hartley(fft), eigen(&|k| PI * k as f64 / nf))
            }
            Ends::Bounded(End::Neumann, End::Neumann) => (
                Kind::Cosine(dct.plan_dct2(n)),
                eigen(&|k| PI * k as f64 / (2.0 * nf)),
            ),
            Ends::Bounded(End::Dirichlet, End::Dirichlet) => (
                Kind::Sine(dct.plan_dct2(n)),
                eigen(&|k| PI * (k + 1) as f64 / (2.0 * nf)),
            ),
            Ends::Bounded(End::Neumann, End::Dirichlet) => (
                Kind::QuarterCosine(dct.plan_dct4(n)),
                eigen(&|k| PI * (2 * k + 1) as f64 / (4.0 * nf)),
            ),
            Ends::Bounded(End::Dirichlet, End::Neumann) => (
                Kind::QuarterSine(dct.plan_dct4(n)),
                eigen(&|k| PI * (2 * k + 1) as f64 / (4.0 * nf)),
            ),
        };
        let scratch = match &kind {
            Kind::Hartley(fft) => n + fft.get_inplace_scratch_len(),
            Kind::Cosine(t) | Kind::Sine(t) => t.get_scratch_len(),
            Kind::QuarterCosine(t) | Kind::QuarterSine(t) => t.get_scratch_len(),
            Kind::Dense { .. } => n,
        };
        let norm = match kind {
            Kind::Hartley(_) => nf,
            _ => 0.5 * nf,
        };
        Transform {
            kind,
            values,
            norm,
            scratch,
        }
    }

    /// The transform of a line of cells for its `ends`: fast where the cells are equal, dense where they are
    /// stretched (a periodic line must have equal cells).
    pub(super) fn for_line(line: &Line, ends: Ends) -> Transform {
        match (line.uniform_size(), ends) {
            (Some(h), _) => Transform::new(line.cells(), h, ends),
            (None, Ends::Bounded(low, high)) => Transform::dense(line, low, high),
            (None, Ends::Periodic) => unreachable!("the flow checks that periodic cells are equal"),
        }
    }

    /// The eigenvectors of L = W⁻¹ S, W the cell widths and S the symmetric flux differences: those of the
    /// symmetric W^-1/2 S W^-1/2 = Q Λ Qᵀ, so that forward is Qᵀ W^1/2 and back W^-1/2 Q, ordered from the
    /// largest eigenvalue (zero for zero gradient at both ends, set exactly so) down.
    fn dense(line: &Line, low: End, high: End) -> Transform {
        let n = line.cells();
        let s = tridiagonal(line, low, high);
        let root: Vec<f64> = (1..=n).map(|i| line.width(i).sqrt()).collect();
        let m = DMatrix::from_fn(n, n, |a, b| {
            let value = if a == b {
                s.diagonal[a]
            } else if b == a + 1 {
                s.upper[a]
            } else if a == b + 1 {
                s.lower[a]
            } else {
                0.0
            };
            // S is L times the widths; M = W^1/2 L W^-1/2 is symmetric.
            value * root[a] / root[b]
        });
        let m = 0.5 * (&m + m.transpose());
        let eigen = SymmetricEigen::new(m);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
        let mut values: Vec<f64> = order.iter().map(|&m| eigen.eigenvalues[m]).collect();
        if low == End::Neumann && high == End::Neumann {
            values[0] = 0.0;
        }
        let (mut forward, mut back) = (vec![0.0; n * n], vec![0.0; n * n]);
        for (mode, &m) in order.iter().enumerate() {
            for i in 0..n {
                let q = eigen.eigenvectors[(i, m)];
                // forward[mode][i] as column i, row mode; back[i][mode] as column mode, row i.
                forward[i * n + mode] = q * root[i];
                back[mode * n + i] = q / root[i];
            }
        }
        Transform {
            kind: Kind::Dense { forward, back },
            values,
            norm: 1.0,
            scratch: n,
        }
    }

    /// Transforms `line` in place, onto the eigenvectors (`forward`) or back from them.
    pub(super) fn apply(&self, line: &mut [f64], forward: bool, scratch: &mut Scratch) {
        let s = &mut scratch.real;
        match &self.kind {
            Kind::Dense { .. } => {
                let n = line.len();
                dense_in_place(self, line, [n, 1, n], forward, Along::Columns, scratch);
            }
            Kind::Hartley(fft) => {
                let (buffer, work) = scratch.complex[..self.scratch].split_at_mut(line.len());
                for (b, &v) in buffer.iter_mut().zip(line.iter()) {
                    *b = Complex::new(v, 0.0);
                }
                fft.process_with_scratch(buffer, &mut work[..fft.get_inplace_scratch_len()]);
                for (v, b) in line.iter_mut().zip(buffer.iter()) {
                    *v = b.re - b.im;
                }
            }
            Kind::Cosine(t) if forward => t.process_dct2_with_scratch(line, &mut s[..self.scratch]),
            Kind::Cosine(t) => t.process_dct3_with_scratch(line, &mut s[..self.scratch]),
            Kind::Sine(t) if forward => t.process_dst2_with_scratch(line, &mut s[..self.scratch]),
            Kind::Sine(t) => t.process_dst3_with_scratch(line, &mut s[..self.scratch]),
            Kind::QuarterCosine(t) => t.process_dct4_with_scratch(line, &mut s[..self.scratch]),
            Kind::QuarterSine(t) => t.process_dst4_with_scratch(line, &mut s[..self.scratch]),
        }
    }

    /// The dense transform of `block` (`lines` rows of `nx`, x fastest) into `out`, its lines `n` long: along the
    /// rows (each row a line, n = nx) or along the columns (each column a line, n = lines).
    fn multiply(
        &self,
        block: &[f64],
        [lines, nx, n]: [usize; 3],
        forward: bool,
        out: &mut [f64],
        along: Along,
    ) {
        let Kind::Dense {
            forward: f,
            back: b,
        } = &self.kind
        else {
            unreachable!("a dense transform");
        };
        let m = if forward { f } else { b };
        let rows = match along {
            Along::Rows => lines,
            Along::Columns => n,
        };
        assert!(m.len() == n * n && block.len() >= rows * nx && out.len() >= rows * nx);
        assert!(matches!(along, Along::Columns) || n == nx);
        // The matrix M: M[mode][i] at i n + mode (row stride 1, column stride n).
        // SAFETY: every pointer spans the sizes given (checked above): `block` and `out` hold `lines` rows of `nx`
        // (rows, n = nx) or `n` rows of `nx` (columns), `m` is n × n.
        unsafe {
            match along {
                // out[j][mode] = Σ_i block[j][i] M[mode][i]: block · Mᵀ, Mᵀ row-major.
                Along::Rows => matrixmultiply::dgemm(
                    lines,
                    n,
                    n,
                    1.0,
                    block.as_ptr(),
                    nx as isize,
                    1,
                    m.as_ptr(),
                    n as isize,
                    1,
                    0.0,
                    out.as_mut_ptr(),
                    nx as isize,
                    1,
                ),
                // out[mode][i] = Σ_j M[mode][j] block[j][i]: M · block.
                Along::Columns => matrixmultiply::dgemm(
                    n,
                    n,
                    nx,
                    1.0,
                    m.as_ptr(),
                    1,
                    n as isize,
                    block.as_ptr(),
                    nx as isize,
                    1,
                    0.0,
                    out.as_mut_ptr(),
                    nx as isize,
                    1,
                ),
            }
        }
    }

    /// Whether its lowest mode is a constant (eigenvalue zero).
    pub(super) fn has_constant_mode(&self) -> bool {
        matches!(self.kind, Kind::Hartley(_) | Kind::Cosine(_))
            || matches!(self.kind, Kind::Dense { .. }) && self.values[0] == 0.0
    }
}

/// Which way a block's lines run.
#[derive(Clone, Copy)]
pub(super) enum Along {
    Rows,
    Columns,
}

/// A thread's work space: a line, a block for the dense products, and the transforms' scratch.
#[derive(Clone)]
pub(super) struct Scratch {
    line: Vec<f64>,
    block: Vec<f64>,
    real: Vec<f64>,
    complex: Vec<Complex<f64>>,
}

impl Scratch {
    /// Room for a line of the longest direction of `n` and for the largest scratch of the transforms (z's, when
    /// it is one).
    pub(super) fn for_transforms(
        x: &Transform,
        y: &Transform,
        z: Option<&Transform>,
        n: [usize; 3],
    ) -> Scratch {
        let (mut real, mut complex) = (0, 0);
        for t in [x, y].into_iter().chain(z) {
            match t.kind {
                Kind::Hartley(_) => complex = complex.max(t.scratch),
                _ => real = real.max(t.scratch),
            }
        }
        Scratch {
            line: vec![0.0; n.iter().copied().max().unwrap_or(0)],
            block: vec![0.0; n[0] * n[1]],
            real: vec![0.0; real],
            complex: vec![Complex::default(); complex],
        }
    }
}

/// The three diagonals of one direction's second difference, per cell from the low end: the flux differences
/// divided by the cell's width, the ghost cell mirroring the end cell (p' = 0) or its opposite (p = 0 on the
/// face).
pub(super) struct Diagonals {
    pub lower: Vec<f64>,
    pub diagonal: Vec<f64>,
    pub upper: Vec<f64>,
}

pub(super) fn tridiagonal(line: &Line, low: End, high: End) -> Diagonals {
    let n = line.cells();
    // Padded cell i + 1 is cell i from the low end; its fluxes cross the gaps i (below) and i + 1 (above).
    let below = |i: usize| 1.0 / (line.gap(i) * line.width(i + 1));
    let above = |i: usize| 1.0 / (line.gap(i + 1) * line.width(i + 1));
    let mut lower: Vec<f64> = (0..n).map(below).collect();
    let mut upper: Vec<f64> = (0..n).map(above).collect();
    let mut diagonal: Vec<f64> = (0..n).map(|i| -(below(i) + above(i))).collect();
    let end = |e: End| match e {
        End::Neumann => 1.0,
        End::Dirichlet => -1.0,
    };
    diagonal[0] += end(low) * lower[0];
    lower[0] = 0.0;
    diagonal[n - 1] += end(high) * upper[n - 1];
    upper[n - 1] = 0.0;
    Diagonals {
        lower,
        diagonal,
        upper,
    }
}

/// Transforms each row (the contiguous lines of `nx` values) of `block`.
pub(super) fn rows(block: &mut [f64], nx: usize, t: &Transform, forward: bool, s: &mut Scratch) {
    if matches!(t.kind, Kind::Dense { .. }) {
        let lines = block.len() / nx;
        return dense_in_place(t, block, [lines, nx, nx], forward, Along::Rows, s);
    }
    for row in block.chunks_mut(nx) {
        t.apply(row, forward, s);
    }
}

/// Transforms each column (stride `nx`) of `block`, through the scratch line.
pub(super) fn columns(block: &mut [f64], nx: usize, t: &Transform, forward: bool, s: &mut Scratch) {
    let m = block.len() / nx;
    if matches!(t.kind, Kind::Dense { .. }) {
        return dense_in_place(t, block, [m, nx, m], forward, Along::Columns, s);
    }
    let mut line = std::mem::take(&mut s.line);
    for i in 0..nx {
        for (v, row) in line[..m].iter_mut().zip(block.chunks(nx)) {
            *v = row[i];
        }
        t.apply(&mut line[..m], forward, s);
        for (v, row) in line[..m].iter().zip(block.chunks_mut(nx)) {
            row[i] = *v;
        }
    }
    s.line = line;
}

/// The dense transform of `block` (`[lines, nx, n]` as `Transform::multiply` takes them) in place, through the
/// scratch block.
fn dense_in_place(
    t: &Transform,
    block: &mut [f64],
    sizes: [usize; 3],
    forward: bool,
    along: Along,
    s: &mut Scratch,
) {
    let mut out = std::mem::take(&mut s.block);
    out.resize(block.len(), 0.0);
    t.multiply(block, sizes, forward, &mut out[..block.len()], along);
    block.copy_from_slice(&out[..block.len()]);
    s.block = out;
}
