//! The pressure Poisson equation on the cell centres, solved directly, as CaNS does: along x and y the
//! second-difference operator with its boundary conditions is diagonalized, one direction at a time
//! (`transform.rs`: fast transforms on equal cells, the operator's eigenvectors on stretched ones), which leaves
//! for each pair of wavenumbers one tridiagonal system along z, solved by elimination on any spacing (or, for a
//! periodic z, one more transform and a division). Every line is independent, so the threads take layers; the
//! result does not depend on their number.
use super::grid::Grid;
use super::transform::{Diagonals, End, Ends, Scratch, Transform, columns, rows, tridiagonal};
use rayon::prelude::*;

/// The z direction: a tridiagonal system per wavenumber pair, or one more transform if it is periodic.
enum Vertical {
    /// The operator's three diagonals, per cell from the bottom.
    Tridiagonal {
        diagonals: Diagonals,
        /// The cell heights, which weigh the mean of a closed box's constant mode.
        heights: Vec<f64>,
        /// Zero gradient at both ends: the operator's constant mode is singular.
        closed: bool,
    },
    Transform(Transform),
}

/// A direct Poisson solver for a grid's cells.
pub struct Poisson {
    n: [usize; 3],
    x: Transform,
    y: Transform,
    z: Vertical,
    a: Vec<f64>,
    b: Vec<f64>,
    /// A thread's work space, sized for these transforms: each task of a solve starts from a copy.
    work: Scratch,
}

impl Poisson {
    /// The solver for `grid` with `ends`; a periodic direction must have equal cells.
    pub fn new(grid: &Grid, ends: [Ends; 3]) -> Poisson {
        let n = grid.n;
        let cells = n.iter().product();
        let line = grid.line(2);
        let z = match ends[2] {
            Ends::Periodic => Vertical::Transform(Transform::for_line(line, ends[2])),
            Ends::Bounded(low, high) => Vertical::Tridiagonal {
                diagonals: tridiagonal(line, low, high),
                heights: line.widths()[1..=n[2]].to_vec(),
                closed: low == End::Neumann && high == End::Neumann,
            },
        };
        let (x, y) = (
            Transform::for_line(grid.line(0), ends[0]),
            Transform::for_line(grid.line(1), ends[1]),
        );
        let z_transform = match &z {
            Vertical::Transform(t) => Some(t),
            Vertical::Tridiagonal { .. } => None,
        };
        let work = Scratch::for_transforms(&x, &y, z_transform, n);
        Poisson {
            n,
            x,
            y,
            z,
            a: vec![0.0; cells],
            b: vec![0.0; cells],
            work,
        }
    }

    /// The right-hand side, x fastest, to be filled before `solve`.
    pub fn rhs_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// Solves ∇²p = rhs in place; the solution is then in `solution`. Where the operator is singular (no
    /// Dirichlet end anywhere), the solution's mean is set to zero: the pressure is defined up to a constant and
    /// the right-hand side of a divergence sums to zero.
    pub fn solve(&mut self) {
        let [nx, ny, nz] = self.n;
        let (x, y) = (&self.x, &self.y);
        let work = &self.work;
        let scratch = || work.clone();
        // Along x and y, layer by layer; then along z, in blocks of x and z, one per y-wavenumber.
        self.a
            .par_chunks_mut(nx * ny)
            .for_each_init(scratch, |s, layer| {
                rows(layer, nx, x, true, s);
                columns(layer, nx, y, true, s);
            });
        swap_slow_axes(&self.a, &mut self.b, nx, ny, nz);
        // Along z.
        let singular = x.has_constant_mode() && y.has_constant_mode();
        match &self.z {
            Vertical::Tridiagonal {
                diagonals,
                heights,
                closed,
            } => {
                let work = || (vec![0.0; nz * nx], vec![0.0; nx]);
                self.b.par_chunks_mut(nz * nx).enumerate().for_each_init(
                    work,
                    |(w, shift), (j, block)| {
                        for (s, lx) in shift.iter_mut().zip(&x.values) {
                            *s = lx + y.values[j];
                        }
                        let pin = j == 0 && singular && *closed;
                        eliminate(block, w, shift, diagonals, pin.then_some(heights));
                    },
                );
            }
            Vertical::Transform(z) => {
                let scale = 1e-12
                    * (x.values.iter().chain(&y.values).chain(&z.values))
                        .fold(0.0f64, |m, v| m.max(v.abs()));
                self.b.par_chunks_mut(nz * nx).enumerate().for_each_init(
                    scratch,
                    |s, (j, block)| {
                        columns(block, nx, z, true, s);
                        for (k, row) in block.chunks_mut(nx).enumerate() {
                            for (v, lx) in row.iter_mut().zip(&x.values) {
                                let lambda = lx + y.values[j] + z.values[k];
                                *v = if lambda.abs() > scale {
                                    *v / lambda
                                } else {
                                    0.0
                                };
                            }
                        }
                        columns(block, nx, z, false, s);
                        let norm = 1.0 / z.norm;
                        block.iter_mut().for_each(|v| *v *= norm);
                    },
                );
            }
        }
        swap_slow_axes(&self.b, &mut self.a, nx, nz, ny);
        let norm = 1.0 / (x.norm * y.norm);
        self.a
            .par_chunks_mut(nx * ny)
            .for_each_init(scratch, |s, layer| {
                columns(layer, nx, y, false, s);
                rows(layer, nx, x, false, s);
                layer.iter_mut().for_each(|v| *v *= norm);
            });
    }

    pub fn solution(&self) -> &[f64] {
        &self.a
    }
}

/// Swaps the two slower axes: from `from`, x fastest, then y (`ny`), then z (`nz`), to `to`, x fastest, then z,
/// then y. With `ny` and `nz` exchanged it is its own inverse.
fn swap_slow_axes(from: &[f64], to: &mut [f64], nx: usize, ny: usize, nz: usize) {
    to.par_chunks_mut(nz * nx)
        .enumerate()
        .for_each(|(j, block)| {
            for (k, row) in block.chunks_mut(nx).enumerate() {
                let start = (k * ny + j) * nx;
                row.copy_from_slice(&from[start..start + nx]);
            }
        });
}

/// Solves, for each column i of `block` (nz rows of nx), the tridiagonal system (L + shift_i) p = rhs in place by
/// Thomas elimination, all columns at once so that the inner loops run along the rows. `w` keeps the eliminated
/// upper diagonal.
///
/// `pin`: column 0 is the constant mode of a closed box, with these cell heights. Its last equation is the
/// weighted sum of the others, so its elimination ends in 0/0: its top value is pinned to zero instead, and its
/// height-weighted mean removed after, which sets the volume-weighted mean of the whole solution to zero.
fn eliminate(block: &mut [f64], w: &mut [f64], shift: &[f64], d: &Diagonals, pin: Option<&[f64]>) {
    let (lower, diagonal, upper) = (&d.lower, &d.diagonal, &d.upper);
    let nx = shift.len();
    let nz = diagonal.len();
    for i in 0..nx {
        let inv = 1.0 / (diagonal[0] + shift[i]);
        w[i] = upper[0] * inv;
        block[i] *= inv;
    }
    for k in 1..nz {
        let (done, rest) = block.split_at_mut(k * nx);
        let (previous, row) = (&done[(k - 1) * nx..], &mut rest[..nx]);
        let (w_done, w_rest) = w.split_at_mut(k * nx);
        let (w_previous, w_row) = (&w_done[(k - 1) * nx..], &mut w_rest[..nx]);
        for i in 0..nx {
            let inv = 1.0 / (diagonal[k] + shift[i] - lower[k] * w_previous[i]);
            w_row[i] = upper[k] * inv;
            row[i] = (row[i] - lower[k] * previous[i]) * inv;
        }
    }
    if pin.is_some() {
        block[(nz - 1) * nx] = 0.0;
    }
    // Back substitution, p_k ← p_k − w_k p_{k+1}, from the top down.
    for k in (0..nz - 1).rev() {
        let (row, above) = block[k * nx..].split_at_mut(nx);
        for i in 0..nx {
            row[i] -= w[k * nx + i] * above[i];
        }
    }
    if let Some(heights) = pin {
        let total: f64 = heights.iter().sum();
        let mean = (0..nz).map(|k| block[k * nx] * heights[k]).sum::<f64>() / total;
        for k in 0..nz {
            block[k * nx] -= mean;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flow::grid::Line;
    use std::f64::consts::PI;

    /// The discrete operator with the ends' ghost cells, applied to p (x fastest): the flux differences over
    /// each direction's gaps, divided by the cell's width.
    fn laplacian(p: &[f64], grid: &Grid, ends: [Ends; 3]) -> Vec<f64> {
        let n = grid.n;
        let index = |i: usize, j: usize, k: usize| i + n[0] * (j + n[1] * k);
        let mut out = vec![0.0; p.len()];
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let at = [i, j, k];
                    let centre = p[index(i, j, k)];
                    let mut sum = 0.0;
                    for (d, &end) in ends.iter().enumerate() {
                        let line = grid.line(d);
                        let neighbour = |step: isize| -> f64 {
                            let m = at[d] as isize + step;
                            let mut q = at;
                            if m >= 0 && (m as usize) < n[d] {
                                q[d] = m as usize;
                                return p[index(q[0], q[1], q[2])];
                            }
                            match end {
                                Ends::Periodic => {
                                    q[d] = m.rem_euclid(n[d] as isize) as usize;
                                    p[index(q[0], q[1], q[2])]
                                }
                                Ends::Bounded(low, high) => match if m < 0 { low } else { high } {
                                    End::Neumann => centre,
                                    End::Dirichlet => -centre,
                                },
                            }
                        };
                        // Padded cell at[d] + 1, its gaps at[d] (below) and at[d] + 1 (above).
                        let c = at[d] + 1;
                        let up = (neighbour(1) - centre) / line.gap(c);
                        let down = (centre - neighbour(-1)) / line.gap(c - 1);
                        sum += (up - down) / line.width(c);
                    }
                    out[index(i, j, k)] = sum;
                }
            }
        }
        out
    }

    /// Cells that grow from 0.2 by 20 % each from the low end, n of them.
    fn growing(n: usize) -> Line {
        let mut faces = vec![0.0];
        let mut size = 0.2;
        for _ in 0..n {
            faces.push(faces[faces.len() - 1] + size);
            size *= 1.2;
        }
        Line::from_faces(faces).unwrap()
    }

    fn check_residual(grid: &Grid, ends: [Ends; 3]) {
        use End::Neumann as N;
        let cells = grid.cells();
        let mut rhs: Vec<f64> = (0..cells)
            .map(|m| ((m * 7919) % 101) as f64 / 50.0 - 1.0)
            .collect();
        let singular = ends
            .iter()
            .all(|e| matches!(e, Ends::Periodic | Ends::Bounded(N, N)));
        let volumes: Vec<f64> = grid
            .interior()
            .map(|(i, j, k)| grid.cell_volume(i, j, k))
            .collect();
        let total: f64 = volumes.iter().sum();
        let mean = |v: &[f64]| v.iter().zip(&volumes).map(|(a, w)| a * w).sum::<f64>() / total;
        if singular {
            let m = mean(&rhs);
            rhs.iter_mut().for_each(|v| *v -= m);
        }
        let mut poisson = Poisson::new(grid, ends);
        poisson.rhs_mut().copy_from_slice(&rhs);
        poisson.solve();
        let p = poisson.solution().to_vec();
        let residual = laplacian(&p, grid, ends)
            .iter()
            .zip(&rhs)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(residual < 1e-9, "{ends:?}: residual {residual:e}");
        if singular {
            assert!(mean(&p).abs() < 1e-12, "{ends:?}: mean {:e}", mean(&p));
        }
    }

    /// Every combination of ends, on a box with a different odd or even size each way: the solution satisfies the
    /// discrete equation to round-off, and has zero mean where the operator is singular; on equal cells (the
    /// fast transforms) and on cells that grow along every direction (the dense eigenvectors and the elimination
    /// on unequal heights).
    #[test]
    fn solves_the_discrete_equation_for_every_kind_of_end() {
        use End::{Dirichlet as D, Neumann as N};
        let kinds = [
            Ends::Periodic,
            Ends::Bounded(N, N),
            Ends::Bounded(D, D),
            Ends::Bounded(N, D),
            Ends::Bounded(D, N),
        ];
        let n = [6, 5, 7];
        let uniform = Grid::uniform(n, 0.3, [0.0; 3]);
        let stretched = Grid::new(n.map(growing));
        for &ex in &kinds {
            for &ey in &kinds {
                for &ez in &kinds {
                    let ends = [ex, ey, ez];
                    check_residual(&uniform, ends);
                    if !ends.contains(&Ends::Periodic) {
                        check_residual(&stretched, ends);
                    }
                }
            }
        }
    }

    /// Against a smooth exact solution (zero gradient at both ends of x and z, zero at the top of y), the error
    /// falls at the scheme's second order: the observed order between 8, 16 and 32 cells along each direction
    /// lies within 0.1 of 2, on equal cells, and within 0.15 of 2 on cells stretched by a smooth mapping (finer
    /// at the low end of each direction, 3 times from end to end).
    #[test]
    fn converges_at_second_order_to_a_smooth_solution() {
        let ends = [
            Ends::Bounded(End::Neumann, End::Neumann),
            Ends::Bounded(End::Neumann, End::Dirichlet),
            Ends::Bounded(End::Neumann, End::Neumann),
        ];
        let length = [2.0, 1.0, 1.5];
        let k = [PI / length[0], 0.5 * PI / length[1], 2.0 * PI / length[2]];
        let exact = |x: [f64; 3]| (k[0] * x[0]).cos() * (k[1] * x[1]).cos() * (k[2] * x[2]).cos();
        let laplacian = -(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
        let error = |m: usize, stretch: bool| {
            // The box's sides are 4, 2 and 3 times m/2 cells; stretched, the faces at L s (1 + s) / 2.
            let n = length.map(|l| (l * m as f64 / length[1]).round() as usize);
            let line = |d: usize| {
                let faces = (0..=n[d])
                    .map(|i| {
                        let s = i as f64 / n[d] as f64;
                        length[d] * if stretch { 0.5 * s * (1.0 + s) } else { s }
                    })
                    .collect();
                Line::from_faces(faces).unwrap()
            };
            let grid = Grid::new([0, 1, 2].map(line));
            let mut poisson = Poisson::new(&grid, ends);
            let cells: Vec<[f64; 3]> = grid
                .interior()
                .map(|(i, j, k)| grid.centre(i, j, k))
                .collect();
            for (v, x) in poisson.rhs_mut().iter_mut().zip(&cells) {
                *v = laplacian * exact(*x);
            }
            poisson.solve();
            poisson
                .solution()
                .iter()
                .zip(&cells)
                .fold(0.0f64, |m, (p, x)| m.max((p - exact(*x)).abs()))
        };
        for (stretch, band) in [(false, 0.1), (true, 0.15)] {
            let errors = [8, 16, 32].map(|m| error(m, stretch));
            eprintln!("Poisson, 8, 16, 32 cells per unit, stretched {stretch}: errors {errors:?}");
            for pair in errors.windows(2) {
                let order = (pair[0] / pair[1]).log2();
                assert!(
                    (order - 2.0).abs() < band,
                    "stretched {stretch}: errors {errors:?}: order {order}"
                );
            }
        }
    }

    /// A box one cell thick along a periodic direction (a two-dimensional flow) solves as the plane.
    #[test]
    fn one_periodic_cell_is_a_plane() {
        let ends = [
            Ends::Bounded(End::Neumann, End::Neumann),
            Ends::Bounded(End::Neumann, End::Dirichlet),
            Ends::Periodic,
        ];
        let grid = Grid::uniform([8, 6, 1], 0.1, [0.0; 3]);
        let rhs: Vec<f64> = (0..48).map(|m| (m as f64 * 0.37).sin()).collect();
        let mut poisson = Poisson::new(&grid, ends);
        poisson.rhs_mut().copy_from_slice(&rhs);
        poisson.solve();
        let residual = laplacian(poisson.solution(), &grid, ends)
            .iter()
            .zip(&rhs)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(residual < 1e-10, "residual {residual:e}");
    }
}
