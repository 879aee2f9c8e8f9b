//! The momentum equation's right-hand side on the staggered grid, the inner loop of a time step: the advection
//! −∇·(u u_c) and the divergence of the viscous stress ν_eff (∂u_c/∂x_d + ∂u_d/∂x_c), each flux difference over
//! the face's control volume, plus the body force. The spacings come in as inverse widths and gaps per
//! direction: along a row (x) they vary from face to face, across it (y, z) they are one value per row, so that
//! each direction's loop is monomorphized and vectorizes.

use super::grid::{Field, Grid};
use rayon::prelude::*;

/// One direction's inverse cell widths and centre gaps, padded as the grid's lines are (the gaps one longer, so
/// both have n + 2 values).
pub(super) struct Spacings {
    pub(super) width: Vec<f64>,
    pub(super) gap: Vec<f64>,
    /// The widths to the power 2/3: their product over the directions is the square of the filter width Δ.
    pub(super) width_two_thirds: Vec<f64>,
}

impl Spacings {
    pub(super) fn of(grid: &Grid, d: usize) -> Spacings {
        let line = grid.line(d);
        let mut gap: Vec<f64> = line.gaps().iter().map(|g| 1.0 / g).collect();
        gap.push(gap[gap.len() - 1]);
        Spacings {
            width: line.widths().iter().map(|w| 1.0 / w).collect(),
            gap,
            width_two_thirds: line.widths().iter().map(|w| w.powf(2.0 / 3.0)).collect(),
        }
    }
}

/// What the right-hand side of a momentum component is made of.
pub(super) struct Terms<'a> {
    pub grid: &'a Grid,
    /// The velocity components on their faces [m/s].
    pub u: &'a [Field; 3],
    /// The body force on the component's faces [m/s²].
    pub force: &'a Field,
    /// The eddy viscosity at the cell centres [m²/s].
    pub eddy: &'a Field,
    pub spacings: &'a [Spacings; 3],
    /// The molecular viscosity [m²/s].
    pub viscosity: f64,
    /// The first layer of cells (k) whose faces are computed: those below are inside a solid, which sets them.
    pub from_layer: usize,
}

impl Terms<'_> {
    /// The right-hand side of the momentum equation of component `c` at its unknown faces `first..=last` along
    /// its own direction, into `out`: −∇·(u u_c), the
    /// divergence of the viscous stress ν_eff (∂u_c/∂x_d + ∂u_d/∂x_c), and the body force, each flux difference
    /// over the face's control volume.
    /// `TURBULENT` adds the eddy viscosity (a constant, so that the laminar loop does not test it).
    /// Each row of faces is summed in one pass per direction: simple loops that the compiler vectorizes. Along a
    /// row (x) the spacings of x vary; those of y and z are one value per row.
    pub(super) fn rhs<const TURBULENT: bool>(
        &self,
        c: usize,
        (first, last): (usize, usize),
        out: &mut Field,
    ) {
        let g = self.grid;
        let (u, force, eddy) = (self.u, self.force, self.eddy);
        let inverse = self.spacings;
        let stencil = Stencil::<TURBULENT> {
            nu: self.viscosity,
            eddy: &eddy.data,
        };
        let fc = &u[c];
        let dims = fc.dims;
        let sc = fc.stride(c);
        assert!(first >= 1 && last <= g.n[c]);
        assert!(u.iter().chain([force, eddy]).all(|f| f.dims == g.padded()));
        assert!(
            inverse
                .iter()
                .zip(g.padded())
                .all(|(v, n)| v.width.len() == n && v.gap.len() == n)
        );
        let range = |d: usize| {
            let all = if d == c {
                first..last + 1
            } else {
                1..g.n[d] + 1
            };
            if d == 2 {
                all.start.max(self.from_layer)..all.end
            } else {
                all
            }
        };
        out.data
            .par_chunks_mut(dims[0] * dims[1])
            .enumerate()
            .for_each(|(k, layer)| {
                if !range(2).contains(&k) {
                    return;
                }
                let columns = range(0);
                let i0 = columns.start;
                for j in range(1) {
                    let start = fc.index(i0, j, k);
                    let row = &mut layer[dims[0] * j..][columns.clone()];
                    row.copy_from_slice(&force.data[start..start + row.len()]);
                    let at = [i0, j, k];
                    // One direction's spacings at the row's faces: varying along x, else one value.
                    // SAFETY (for every stencil call below): the row's faces are interior (checked above: `first`
                    // >= 1, `last` <= n), and every read is at most one stride from them along each direction,
                    // inside the padded arrays, which all have the grid's padded dimensions; the spacings are read
                    // at the row's padded indices, at most one either way, inside the n + 2 values of each.
                    unsafe {
                        for (d, fd) in u.iter().enumerate() {
                            let v = &inverse[d];
                            if d == c {
                                if d == 0 {
                                    let along = Along {
                                        gap: Varying(&v.gap[i0..]),
                                        width_above: Varying(&v.width[i0 + 1..]),
                                        width: Varying(&v.width[i0..]),
                                    };
                                    stencil.add_along(row, &fc.data, start, sc, along);
                                } else {
                                    let along = Along {
                                        gap: Even(v.gap[at[d]]),
                                        width_above: Even(v.width[at[d] + 1]),
                                        width: Even(v.width[at[d]]),
                                    };
                                    stencil.add_along(row, &fc.data, start, sc, along);
                                }
                            } else {
                                let strides = (sc, fd.stride(d));
                                let vc = &inverse[c];
                                if d == 0 {
                                    let across = Across {
                                        width: Varying(&v.width[i0..]),
                                        gap_above: Varying(&v.gap[i0..]),
                                        gap_below: Varying(&v.gap[i0 - 1..]),
                                        gap_along: Even(vc.gap[at[c]]),
                                    };
                                    stencil.add_across(
                                        row, &fc.data, &fd.data, start, strides, across,
                                    );
                                } else if c == 0 {
                                    let across = Across {
                                        width: Even(v.width[at[d]]),
                                        gap_above: Even(v.gap[at[d]]),
                                        gap_below: Even(v.gap[at[d] - 1]),
                                        gap_along: Varying(&vc.gap[i0..]),
                                    };
                                    stencil.add_across(
                                        row, &fc.data, &fd.data, start, strides, across,
                                    );
                                } else {
                                    let across = Across {
                                        width: Even(v.width[at[d]]),
                                        gap_above: Even(v.gap[at[d]]),
                                        gap_below: Even(v.gap[at[d] - 1]),
                                        gap_along: Even(vc.gap[at[c]]),
                                    };
                                    stencil.add_across(
                                        row, &fc.data, &fd.data, start, strides, across,
                                    );
                                }
                            }
                        }
                    }
                }
            });
    }
}

/// An inverse spacing at the faces of a row, by the face's place in it.
trait Spacing: Copy {
    /// # Safety
    /// `i` is within the values given.
    unsafe fn at(self, i: usize) -> f64;
}

/// One spacing for the whole row (y and z do not change along it).
#[derive(Clone, Copy)]
struct Even(f64);

impl Spacing for Even {
    #[inline(always)]
    unsafe fn at(self, _: usize) -> f64 {
        self.0
    }
}

/// A spacing per face of the row (x changes along it), from the row's first face on.
#[derive(Clone, Copy)]
struct Varying<'a>(&'a [f64]);

impl Spacing for Varying<'_> {
    #[inline(always)]
    unsafe fn at(self, i: usize) -> f64 {
        // SAFETY: the caller's contract.
        unsafe { at(self.0, i) }
    }
}

/// The inverse spacings of a face's own direction: its control volume's width (the gap between the centres
/// either side) and the widths of the cells above and below it.
#[derive(Clone, Copy)]
struct Along<S> {
    gap: S,
    width_above: S,
    width: S,
}

/// The inverse spacings across direction d: the control volume's width along d (a cell's), the gaps to the
/// neighbours above and below along d, and the gap along the face's own direction (between the two u_d that
/// meet at each edge).
#[derive(Clone, Copy)]
struct Across<D, C> {
    width: D,
    gap_above: D,
    gap_below: D,
    gap_along: C,
}

/// The momentum stencil's constants.
struct Stencil<'a, const TURBULENT: bool> {
    /// The molecular viscosity [m²/s].
    nu: f64,
    /// The eddy viscosity at the cell centres (read only when `TURBULENT`).
    eddy: &'a [f64],
}

impl<const TURBULENT: bool> Stencil<'_, TURBULENT> {
    /// The effective viscosity at cell centre `m`.
    #[inline(always)]
    unsafe fn nu_cell(&self, m: usize) -> f64 {
        if TURBULENT {
            // SAFETY: the caller's contract.
            self.nu + unsafe { at(self.eddy, m) }
        } else {
            self.nu
        }
    }

    /// Adds to each face of `row` (the c-faces from index `start` on) the advection and the viscous stress along
    /// its own direction, whose stride is `sc`.
    ///
    /// # Safety
    /// Every face of the row, one stride `sc` either way, is inside `fc` and the eddy viscosity; the spacings
    /// hold a value for every face of the row.
    #[inline(always)]
    unsafe fn add_along<S: Spacing>(
        &self,
        row: &mut [f64],
        fc: &[f64],
        start: usize,
        sc: usize,
        s: Along<S>,
    ) {
        for (i, total) in row.iter_mut().enumerate() {
            let n = start + i;
            // SAFETY: the caller's contract.
            unsafe {
                let (minus, centre, plus) = (at(fc, n - sc), at(fc, n), at(fc, n + sc));
                let centre_plus = 0.5 * (plus + centre);
                let centre_minus = 0.5 * (centre + minus);
                let advection = centre_plus * centre_plus - centre_minus * centre_minus;
                let stress = 2.0
                    * (self.nu_cell(n + sc) * (plus - centre) * s.width_above.at(i)
                        - self.nu_cell(n) * (centre - minus) * s.width.at(i));
                *total += (stress - advection) * s.gap.at(i);
            }
        }
    }

    /// Adds to each face of `row` the advection of u_c by u_d and the shear stress across direction d (strides
    /// `sc`, `sd`), the stress on the edges between the c-face and its neighbours along d.
    ///
    /// # Safety
    /// Every face of the row, one stride `sc` and one `sd` either way, is inside `fc`, `fd` and the eddy
    /// viscosity; the spacings hold a value for every face of the row.
    #[inline(always)]
    unsafe fn add_across<D: Spacing, C: Spacing>(
        &self,
        row: &mut [f64],
        fc: &[f64],
        fd: &[f64],
        start: usize,
        (sc, sd): (usize, usize),
        s: Across<D, C>,
    ) {
        // The viscosity on the edge whose four cells start at centre m.
        // SAFETY: the caller's contract.
        let edge = |m: usize| unsafe {
            if TURBULENT {
                0.25 * (self.nu_cell(m)
                    + self.nu_cell(m + sc)
                    + self.nu_cell(m + sd)
                    + self.nu_cell(m + sc + sd))
            } else {
                self.nu
            }
        };
        for (i, total) in row.iter_mut().enumerate() {
            let n = start + i;
            // SAFETY: the caller's contract.
            unsafe {
                let (uc, uc_up, uc_down) = (at(fc, n), at(fc, n + sd), at(fc, n - sd));
                let (ud, ud_next) = (at(fd, n), at(fd, n + sc));
                let (ud_down, ud_down_next) = (at(fd, n - sd), at(fd, n - sd + sc));
                let advection = 0.25
                    * ((ud + ud_next) * (uc + uc_up) - (ud_down + ud_down_next) * (uc + uc_down));
                let along = s.gap_along.at(i);
                let stress = edge(n) * ((uc_up - uc) * s.gap_above.at(i) + (ud_next - ud) * along)
                    - edge(n - sd)
                        * ((uc - uc_down) * s.gap_below.at(i) + (ud_down_next - ud_down) * along);
                *total += (stress - advection) * s.width.at(i);
            }
        }
    }
}

/// `data[m]` without the bounds check, in the momentum loop that reads each face's neighbours.
///
/// # Safety
/// `m < data.len()`.
#[inline(always)]
unsafe fn at(data: &[f64], m: usize) -> f64 {
    debug_assert!(m < data.len());
    // SAFETY: the caller's contract.
    unsafe { *data.get_unchecked(m) }
}
