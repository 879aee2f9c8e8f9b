//! The pressure Poisson equation on the cell centres, solved directly: the second-difference operator of each
//! direction (with its boundary conditions: periodic, zero gradient at a wall, zero pressure at an outflow) is
//! diagonalized once, so a solve is three transforms, a division by the eigenvalues, and three transforms back.
//! Each transform is one matrix product over the whole grid (the layout makes every one of them a plain
//! column-major product, with no transposes), split over the threads.

use nalgebra::{DMatrix, DMatrixView, DMatrixViewMut, SymmetricEigen};
use rayon::prelude::*;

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

/// One direction's operator, diagonalized: L = E diag(λ) Eᵀ.
struct Diagonalized {
    vectors: DMatrix<f64>,
    vectors_t: DMatrix<f64>,
    values: Vec<f64>,
}

impl Diagonalized {
    fn new(n: usize, h: f64, ends: Ends) -> Diagonalized {
        let mut l = DMatrix::<f64>::zeros(n, n);
        let c = 1.0 / (h * h);
        for i in 0..n {
            l[(i, i)] = -2.0 * c;
            if i > 0 {
                l[(i, i - 1)] = c;
            }
            if i + 1 < n {
                l[(i, i + 1)] = c;
            }
        }
        match ends {
            Ends::Periodic => {
                // With one cell the cell is its own neighbour both ways: no variation along this direction.
                l[(0, n - 1)] += c;
                l[(n - 1, 0)] += c;
            }
            Ends::Bounded(low, high) => {
                // The ghost cell mirrors the first cell (p' = 0) or its opposite (p = 0 on the face).
                let end = |e: End| match e {
                    End::Neumann => c,
                    End::Dirichlet => -c,
                };
                l[(0, 0)] += end(low);
                l[(n - 1, n - 1)] += end(high);
            }
        }
        let eig = SymmetricEigen::new(l);
        Diagonalized {
            vectors_t: eig.eigenvectors.transpose(),
            vectors: eig.eigenvectors,
            values: eig.eigenvalues.iter().copied().collect(),
        }
    }
}

/// A direct Poisson solver for a grid of `n` cells of size `h`.
pub struct Poisson {
    n: [usize; 3],
    axes: [Diagonalized; 3],
    a: Vec<f64>,
    b: Vec<f64>,
}

/// Products are split into this many column blocks, for the threads.
const BLOCKS: usize = 8;

impl Poisson {
    pub fn new(n: [usize; 3], h: f64, ends: [Ends; 3]) -> Poisson {
        let cells = n.iter().product();
        Poisson {
            n,
            axes: [0, 1, 2].map(|d| Diagonalized::new(n[d], h, ends[d])),
            a: vec![0.0; cells],
            b: vec![0.0; cells],
        }
    }

    /// The right-hand side, x fastest, to be filled before `solve`.
    pub fn rhs_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// Solves ∇²p = rhs in place; the solution is then in `solution`. Where the operator is singular (no
    /// Dirichlet end anywhere), the constant mode is set to zero: the pressure is defined up to a constant and
    /// the right-hand side of a divergence sums to zero.
    pub fn solve(&mut self) {
        let [nx, ny, nz] = self.n;
        let (ex, ey, ez) = (&self.axes[0], &self.axes[1], &self.axes[2]);
        // Forward: a ← Exᵀ a (along x), then each z-layer b_k ← a_k Ey (along y), then a ← b Ez (along z).
        left_multiply(&ex.vectors_t, &self.a, &mut self.b, nx, ny * nz);
        right_multiply_layers(&self.b, &ey.vectors, &mut self.a, nx, ny, nz);
        right_multiply_layers(&self.a, &ez.vectors, &mut self.b, nx * ny, nz, 1);
        let scale = 1e-12
            * (ex.values.iter().chain(&ey.values).chain(&ez.values))
                .fold(0.0f64, |m, v| m.max(v.abs()));
        self.b
            .par_chunks_mut(nx * ny)
            .enumerate()
            .for_each(|(k, layer)| {
                for j in 0..ny {
                    for i in 0..nx {
                        let lambda = ex.values[i] + ey.values[j] + ez.values[k];
                        let v = &mut layer[i + nx * j];
                        *v = if lambda.abs() > scale {
                            *v / lambda
                        } else {
                            0.0
                        };
                    }
                }
            });
        // Back: the same products with the transposed eigenvector matrices, in the opposite order.
        right_multiply_layers(&self.b, &ez.vectors_t, &mut self.a, nx * ny, nz, 1);
        right_multiply_layers(&self.a, &ey.vectors_t, &mut self.b, nx, ny, nz);
        left_multiply(&ex.vectors, &self.b, &mut self.a, nx, ny * nz);
    }

    pub fn solution(&self) -> &[f64] {
        &self.a
    }
}

/// out = m · a, with a and out column-major (rows × cols), in column blocks over the threads.
fn left_multiply(m: &DMatrix<f64>, a: &[f64], out: &mut [f64], rows: usize, cols: usize) {
    let per = cols.div_ceil(BLOCKS).max(1);
    out.par_chunks_mut(rows * per)
        .zip(a.par_chunks(rows * per))
        .for_each(|(o, a)| {
            let c = a.len() / rows;
            let av = DMatrixView::from_slice(a, rows, c);
            let mut ov = DMatrixViewMut::from_slice(o, rows, c);
            ov.gemm(1.0, m, &av, 0.0);
        });
}

/// For each of `layers` consecutive (rows × cols) column-major blocks: out_l = a_l · m (m is cols × cols).
fn right_multiply_layers(
    a: &[f64],
    m: &DMatrix<f64>,
    out: &mut [f64],
    rows: usize,
    cols: usize,
    layers: usize,
) {
    let size = rows * cols;
    if layers == 1 {
        // One block: the threads take column blocks of the product (out's columns are contiguous).
        let per = cols.div_ceil(BLOCKS).max(1);
        let av = DMatrixView::from_slice(a, rows, cols);
        out[..size]
            .par_chunks_mut(rows * per)
            .enumerate()
            .for_each(|(block, o)| {
                let c = o.len() / rows;
                let mut ov = DMatrixViewMut::from_slice(o, rows, c);
                ov.gemm(1.0, &av, &m.columns(block * per, c), 0.0);
            });
        return;
    }
    out.par_chunks_mut(size)
        .zip(a.par_chunks(size))
        .for_each(|(o, a)| {
            let av = DMatrixView::from_slice(a, rows, cols);
            let mut ov = DMatrixViewMut::from_slice(o, rows, cols);
            ov.gemm(1.0, &av, m, 0.0);
        });
}
