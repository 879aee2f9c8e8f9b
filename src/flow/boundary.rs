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
    /// An open face to air moving outside with this velocity [m/s] (the relative wind; zero for still air):
    /// where the flow leaves, its velocity's normal gradient and its pressure are zero on the face; where it
    /// enters, it comes with the outside air's velocity along the face and the outside air's total pressure
    /// ([`OutflowPressure`]).
    Outflow([f64; 3]),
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
            Boundary::Outflow(_) => End::Dirichlet,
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
        let outflow = |side: usize| matches!(self.0[c][side], Boundary::Outflow(_));
        (
            if outflow(0) { 0 } else { first },
            if outflow(1) { grid.n[c] } else { last },
        )
    }

    /// Fills the ghost values (and boundary-face values) of velocity component `c`. `shear` (one value per
    /// padded z layer, or empty) is added to the normal velocity of an inflow face normal to x: a wind profile.
    pub fn fill_velocity(&self, grid: &Grid, c: usize, u: &mut [Field; 3], shear: &[f64]) {
        for d in 0..3 {
            let n = grid.n[d];
            for side in 0..2 {
                let b = self.0[d][side];
                let f = &mut u[c];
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
                        Boundary::Outflow(_) => copy_layer(f, d, inner, face, 1.0, 0.0),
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
                        Boundary::Slip => copy_layer(f, d, inner, ghost, 1.0, 0.0),
                        Boundary::Outflow(outside) => {
                            fill_tangential_outflow(u, c, d, side, n, outside[c])
                        }
                    }
                }
            }
        }
    }

    /// The pressure on each outflow face from the normal velocity `u` there (see [`OutflowPressure`]).
    pub fn outflow_pressure(&self, grid: &Grid, u: &[Field; 3]) -> OutflowPressure {
        let mut faces: [[Vec<f64>; 2]; 3] = Default::default();
        for (d, sides) in faces.iter_mut().enumerate() {
            for (side, face) in sides.iter_mut().enumerate() {
                let Boundary::Outflow(outside) = self.0[d][side] else {
                    continue;
                };
                let f = &u[d];
                let index = if side == 0 { 0 } else { grid.n[d] };
                // Outward is down the axis at the low face, up it at the high one.
                let outward = if side == 0 { -1.0 } else { 1.0 };
                // The outside air's speed into the box through the face: where it moves out (the face downstream),
                // what a wake's eddy draws back in comes from air at rest across the face.
                let coming_in = (-outward * outside[d]).max(0.0);
                let mut values = vec![0.0; layer_len(f, d)];
                for (n, at) in layer(f.dims, d, index) {
                    if outward * f.data[n] < 0.0 {
                        values[at] = 0.5 * (coming_in.powi(2) - f.data[n].powi(2));
                    }
                }
                *face = values;
            }
        }
        OutflowPressure { faces }
    }

    /// Fills the ghost cells of the pressure: mirrored at walls and inflow, copied across periodic faces, and
    /// at an outflow such that the face has the pressure `outflow`.
    pub fn fill_pressure(&self, grid: &Grid, p: &mut Field, outflow: &OutflowPressure) {
        for d in 0..3 {
            let n = grid.n[d];
            for (side, ghost, inner) in [(0, 0, 1), (1, n + 1, n)] {
                match self.0[d][side] {
                    Boundary::Periodic => {
                        let from = if side == 0 { n } else { 1 };
                        copy_layer(p, d, from, ghost, 1.0, 0.0)
                    }
                    Boundary::Outflow(_) => {
                        let face = &outflow.faces[d][side];
                        let shift = (ghost as isize - inner as isize) * p.stride(d) as isize;
                        for (n, at) in layer(p.dims, d, ghost) {
                            let src = (n as isize - shift) as usize;
                            p.data[n] = 2.0 * face.get(at).copied().unwrap_or(0.0) - p.data[src];
                        }
                    }
                    _ => copy_layer(p, d, inner, ghost, 1.0, 0.0),
                }
            }
        }
    }

    /// Fills the ghost cells of a cell-centred quantity that is mirrored at every non-periodic face (the eddy
    /// viscosity).
    pub fn fill_mirrored(&self, grid: &Grid, f: &mut Field) {
        for d in 0..3 {
            let n = grid.n[d];
            for (side, ghost, inner) in [(0, 0, 1), (1, n + 1, n)] {
                let from = match self.0[d][side] {
                    Boundary::Periodic if side == 0 => n,
                    Boundary::Periodic => 1,
                    _ => inner,
                };
                copy_layer(f, d, from, ghost, 1.0, 0.0);
            }
        }
    }
}

/// The kinematic pressure on the outflow faces [m²/s²], per face a value at each point of its layer (x fastest
/// of the two directions across it, ghosts included): zero where the flow leaves and ½ (V_in² − u_n²) where it
/// enters, V_in the outside air's velocity into the box through the face (zero where the outside air moves
/// out). That is the outside air's total pressure over a static zero, less the dynamic pressure of what enters
/// with the outside air's velocity along the face (OpenFOAM's `totalPressure` with
/// `pressureInletOutletVelocity`): a face can only draw air in by the pressure drop that accelerates it, so
/// what enters brings no more energy than the outside air has. At a fixed zero pressure, a vortex at the face
/// draws ever more in: a hover wake reaching the box's bottom blew up that way on fine grids.
#[derive(Debug, Default)]
pub struct OutflowPressure {
    /// `[direction][low, high]`, empty where the face is no outflow.
    faces: [[Vec<f64>; 2]; 3],
}

impl OutflowPressure {
    /// The outflow faces with data, each as (direction, side, values).
    pub fn faces(&self) -> impl Iterator<Item = (usize, usize, &[f64])> {
        self.faces.iter().enumerate().flat_map(|(d, sides)| {
            sides
                .iter()
                .enumerate()
                .filter(|(_, v)| !v.is_empty())
                .map(move |(side, v)| (d, side, v.as_slice()))
        })
    }
}

/// The two directions across `d`, the faster first.
pub(super) fn across(d: usize) -> (usize, usize) {
    match d {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// The points of a layer across `d`.
fn layer_len(f: &Field, d: usize) -> usize {
    let (a, b) = across(d);
    f.dims[a] * f.dims[b]
}

/// The ghosts of tangential component `c` at the outflow face `side` of direction `d` (with `n` cells): where the
/// face lets air out, the component does not change across it; where it draws air in (the normal velocity on the
/// face beside the ghost, summed over the two faces it lies between, points inwards), the air brings the outside
/// air's velocity `outside` along the face: the face value is that, the ghost its reflection of the inner value.
/// Left to change freely there, as where it leaves, the inflow's tangential velocity is set by nothing and grows.
fn fill_tangential_outflow(
    u: &mut [Field; 3],
    c: usize,
    d: usize,
    side: usize,
    n: usize,
    outside: f64,
) {
    let (ghost, inner, face) = if side == 0 { (0, 1, 0) } else { (n + 1, n, n) };
    let outward = if side == 0 { -1.0 } else { 1.0 };
    // The normal component read, the tangential one written in place (its ghost layer, from its inner layer).
    let (normal, f) = if d < c {
        let (low, high) = u.split_at_mut(c);
        (&low[d], &mut high[0])
    } else {
        let (low, high) = u.split_at_mut(d);
        (&high[0], &mut low[c])
    };
    let stride = f.stride(d) as isize;
    let along = normal.stride(c);
    let last = normal.data.len() - 1;
    for (at, _) in layer(f.dims, d, ghost) {
        let from = (at as isize + (inner as isize - ghost as isize) * stride) as usize;
        let on_face = (at as isize + (face as isize - ghost as isize) * stride) as usize;
        let normal_here = normal.data[on_face] + normal.data[(on_face + along).min(last)];
        let entering = outward * normal_here < 0.0;
        let inner_value = f.data[from];
        f.data[at] = if entering {
            2.0 * outside - inner_value
        } else {
            inner_value
        };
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
    for (n, _) in layer(f.dims, d, index) {
        action(f, n);
    }
}

/// The points of layer `index` along `d` in a field of `dims` (ghosts of the other directions included): each
/// as its index in the field and its place in the layer (the faster direction across `d` fastest).
fn layer(dims: [usize; 3], d: usize, index: usize) -> impl Iterator<Item = (usize, usize)> {
    let (a, b) = across(d);
    (0..dims[b]).flat_map(move |q| {
        (0..dims[a]).map(move |r| {
            let mut ijk = [0; 3];
            ijk[d] = index;
            ijk[a] = r;
            ijk[b] = q;
            (
                ijk[0] + dims[0] * (ijk[1] + dims[1] * ijk[2]),
                r + dims[a] * q,
            )
        })
    })
}
