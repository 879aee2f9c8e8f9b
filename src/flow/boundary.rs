//! Boundary conditions of the box: what each of its six faces is, and the ghost values that make the interior
//! stencils see it.

use super::grid::{Field, Grid};
use super::transform::{End, Ends};

/// One face of the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Boundary {
    /// Joined to the opposite face.
    Periodic,
    /// A no-slip wall moving in its own plane with this velocity [m/s] (a cavity's lid, the ground under a grid
    /// that travels with the aircraft).
    Wall([f64; 3]),
    /// No flow through the face and no shear along it (a symmetry plane, a far side of the domain).
    Slip,
    /// Flow entering with this velocity [m/s].
    Inflow([f64; 3]),
    /// Flow leaving: the velocity's normal gradient and the pressure are zero on the face.
    Outflow,
}

/// The faces of the box: `[direction][low, high]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundaries(pub [[Boundary; 2]; 3]);

impl Boundaries {
    /// Periodic faces come in pairs.
    pub fn check(&self) -> Result<(), String> {
        for (d, [lo, hi]) in self.0.iter().enumerate() {
            if (*lo == Boundary::Periodic) != (*hi == Boundary::Periodic) {
                return Err(format!(
                    "direction {d}: a periodic face needs a periodic opposite face"
                ));
            }
        }
        Ok(())
    }

    pub fn is_periodic(&self, d: usize) -> bool {
        self.0[d][0] == Boundary::Periodic
    }

    /// The pressure conditions for the Poisson solver.
    pub fn pressure_ends(&self) -> [Ends; 3] {
        let end = |b: Boundary| match b {
            Boundary::Outflow => End::Dirichlet,
            _ => End::Neumann,
        };
        [0, 1, 2].map(|d| match self.0[d] {
            [Boundary::Periodic, _] => Ends::Periodic,
            [lo, hi] => Ends::Bounded(end(lo), end(hi)),
        })
    }

    /// The faces of component `c` along its own direction where its momentum equation is solved: indices
    /// `first..=last` (the boundary faces take their values from the conditions).
    pub fn interior_faces(&self, grid: &Grid, c: usize) -> (usize, usize) {
        let n = grid.n[c];
        if self.is_periodic(c) {
            (1, n)
        } else {
            (1, n - 1)
        }
    }

    /// The faces of component `c` that the projection corrects: the interior ones, and an outflow's, where the
    /// pressure is set rather than the velocity.
    pub fn projected_faces(&self, grid: &Grid, c: usize) -> (usize, usize) {
        let (first, last) = self.interior_faces(grid, c);
        if self.is_periodic(c) {
            return (first, last);
        }
        let outflow = |side: usize| self.0[c][side] == Boundary::Outflow;
        (
            if outflow(0) { 0 } else { first },
            if outflow(1) { grid.n[c] } else { last },
        )
    }

    /// Fills the ghost values (and boundary-face values) of velocity component `c`. `shear` (one value per
    /// padded z layer, or empty) is added to the normal velocity of an inflow face normal to x: a wind profile.
    pub fn fill_velocity(&self, grid: &Grid, c: usize, f: &mut Field, shear: &[f64]) {
        for d in 0..3 {
            let n = grid.n[d];
            for side in 0..2 {
                let b = self.0[d][side];
                // (layer set, layer read, sign or value rule)
                if d == c {
                    let (face, inner) = if side == 0 { (0, 1) } else { (n, n - 1) };
                    match b {
                        Boundary::Periodic => {
                            if side == 0 {
                                copy_layer(f, d, n, 0, 1.0, 0.0);
                            } else {
                                copy_layer(f, d, 1, n + 1, 1.0, 0.0);
                            }
                        }
                        Boundary::Inflow(v) if d == 0 && !shear.is_empty() => {
                            for_layer(f, d, face, |f, n| {
                                let k = n / f.stride(2);
                                f.data[n] = v[c] + shear.get(k).copied().unwrap_or(0.0);
                            })
                        }
                        Boundary::Wall(v) | Boundary::Inflow(v) => set_layer(f, d, face, v[c]),
                        Boundary::Slip => set_layer(f, d, face, 0.0),
                        Boundary::Outflow => copy_layer(f, d, inner, face, 1.0, 0.0),
                    }
                    if side == 1 && b != Boundary::Periodic {
                        copy_layer(f, d, n, n + 1, 1.0, 0.0);
                    }
                } else {
                    let (ghost, inner) = if side == 0 { (0, 1) } else { (n + 1, n) };
                    match b {
                        Boundary::Periodic => {
                            let from = if side == 0 { n } else { 1 };
                            copy_layer(f, d, from, ghost, 1.0, 0.0);
                        }
                        Boundary::Wall(v) | Boundary::Inflow(v) => {
                            copy_layer(f, d, inner, ghost, -1.0, 2.0 * v[c])
                        }
                        Boundary::Slip | Boundary::Outflow => {
                            copy_layer(f, d, inner, ghost, 1.0, 0.0)
                        }
                    }
                }
            }
        }
    }

    /// Fills the ghost cells of the pressure: mirrored at walls and inflow, opposite at an outflow (zero on the
    /// face), copied across periodic faces.
    pub fn fill_pressure(&self, grid: &Grid, p: &mut Field) {
        self.fill_centred(grid, p, -1.0);
    }

    /// Fills the ghost cells of a cell-centred quantity that is mirrored at every non-periodic face (the eddy
    /// viscosity).
    pub fn fill_mirrored(&self, grid: &Grid, f: &mut Field) {
        self.fill_centred(grid, f, 1.0);
    }

    /// Ghost cells copied across periodic faces, mirrored elsewhere, times `outflow` at an outflow.
    fn fill_centred(&self, grid: &Grid, p: &mut Field, outflow: f64) {
        for d in 0..3 {
            let n = grid.n[d];
            for (side, ghost, inner) in [(0, 0, 1), (1, n + 1, n)] {
                match self.0[d][side] {
                    Boundary::Periodic => {
                        let from = if side == 0 { n } else { 1 };
                        copy_layer(p, d, from, ghost, 1.0, 0.0)
                    }
                    Boundary::Outflow => copy_layer(p, d, inner, ghost, outflow, 0.0),
                    _ => copy_layer(p, d, inner, ghost, 1.0, 0.0),
                }
            }
        }
    }
}

/// Sets the whole layer `index` along `d` to `value`.
fn set_layer(f: &mut Field, d: usize, index: usize, value: f64) {
    for_layer(f, d, index, |f, n| f.data[n] = value);
}

/// Layer `to` along `d` ← `scale` · layer `from` + `offset`.
fn copy_layer(f: &mut Field, d: usize, from: usize, to: usize, scale: f64, offset: f64) {
    let shift = (to as isize - from as isize) * f.stride(d) as isize;
    for_layer(f, d, to, |f, n| {
        let src = (n as isize - shift) as usize;
        f.data[n] = scale * f.data[src] + offset;
    });
}

/// Calls `action(field, index)` for every point of layer `index` along `d` (ghosts of the other directions
/// included).
fn for_layer(f: &mut Field, d: usize, index: usize, mut action: impl FnMut(&mut Field, usize)) {
    let dims = f.dims;
    let (a, b) = match d {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    for q in 0..dims[b] {
        for r in 0..dims[a] {
            let mut ijk = [0; 3];
            ijk[d] = index;
            ijk[a] = r;
            ijk[b] = q;
            let n = f.index(ijk[0], ijk[1], ijk[2]);
            action(f, n);
        }
    }
}
