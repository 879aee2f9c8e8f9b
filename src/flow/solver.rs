//! The incompressible Navier–Stokes equations on the staggered grid: second-order central differences in
//! divergence form over each face's control volume (they conserve momentum and, with the projection, kinetic
//! energy up to the time integration, on equal and on stretched cells alike), the viscous stress of a constant viscosity plus the Smagorinsky eddy viscosity, a body force
//! per unit mass (the rotor's momentum sources), Wray's low-storage third-order Runge–Kutta, and an exact
//! projection onto divergence-free fields at each stage. One file because it is one algorithm, a time step:
//! the momentum stencil, the eddy viscosity and the projection that the step runs in turn.

use super::boundary::{Boundaries, Boundary, OutflowPressure, across};
use super::grid::{Field, Grid};
use super::momentum::{Spacings, Terms};
use super::pressure::Poisson;
use super::solid::Solid;
use rayon::prelude::*;

/// Wray's RK3: stage weights of the new and the previous right-hand side.
const GAMMA: [f64; 3] = [8.0 / 15.0, 5.0 / 12.0, 3.0 / 4.0];
const RHO: [f64; 3] = [0.0, -17.0 / 60.0, -5.0 / 12.0];

/// The flow in a box.
pub struct Flow {
    grid: Grid,
    boundaries: Boundaries,
    /// Kinematic viscosity [m²/s].
    viscosity: f64,
    /// The Smagorinsky constant C_s (the eddy viscosity is (C_s h)² |S|), or none for a laminar flow.
    smagorinsky: Option<f64>,
    /// Velocity components on their faces [m/s].
    u: [Field; 3],
    /// Kinematic pressure p/ρ at the cell centres [m²/s²].
    p: Field,
    /// Body force per unit mass on the faces [m/s²], added to every stage (zero unless a caller sets it).
    pub(super) force: [Field; 3],
    /// The solids the flow goes round (an airframe, the ground).
    solids: Vec<Solid>,
    /// Added to the normal velocity of an inflow face normal to x, per padded z layer (empty: none).
    inflow_shear: Vec<f64>,
    time: f64,
    rhs: [Field; 3],
    previous: [Field; 3],
    eddy: Field,
    poisson: Poisson,
    /// The inverse widths and gaps of each direction's cells, which the stencils multiply by.
    inverse: [Spacings; 3],
}

/// The box and the time, not the millions of values.
impl std::fmt::Debug for Flow {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Flow")
            .field("grid", &self.grid)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

/// Most cells of a box.
pub const MAX_CELLS: usize = 1 << 24;
/// Memory a cell takes: fourteen arrays of f64 (velocity, force, right-hand sides and their previous stage, the
/// pressure, the eddy viscosity) and the pressure solve's two work arrays [bytes].
const BYTES_PER_CELL: usize = 16 * 8;

impl Flow {
    /// Checks, before anything is allocated, that a box of `grid` fits the solver's limits; the error says how
    /// much memory it would take.
    pub fn check_size(grid: &Grid) -> Result<(), String> {
        let cells = grid
            .n
            .iter()
            .try_fold(1usize, |c, &n| c.checked_mul(n))
            .unwrap_or(usize::MAX);
        if cells <= MAX_CELLS {
            return Ok(());
        }
        let gib = |c: usize| c as f64 * BYTES_PER_CELL as f64 / (1u64 << 30) as f64;
        Err(format!(
            "the flow's box would have {} × {} × {} = {cells} cells (about {:.1} GiB); the solver takes at most \
             {MAX_CELLS} cells ({:.1} GiB)",
            grid.n[0],
            grid.n[1],
            grid.n[2],
            gib(cells),
            gib(MAX_CELLS)
        ))
    }

    pub fn new(grid: Grid, boundaries: Boundaries, viscosity: f64) -> Result<Flow, String> {
        Flow::check_size(&grid)?;
        boundaries.check()?;
        if grid.n.contains(&0) {
            return Err("every direction of the box needs at least one cell".into());
        }
        if grid
            .n
            .iter()
            .enumerate()
            .any(|(d, &n)| n < 2 && !boundaries.is_periodic(d))
        {
            return Err("a bounded direction needs at least 2 cells".into());
        }
        if (0..3).any(|d| boundaries.is_periodic(d) && grid.line(d).uniform_size().is_none()) {
            return Err("a periodic direction needs equal cells".into());
        }
        let zeros = || [0, 1, 2].map(|_| Field::zeros(&grid));
        let (u, force, rhs, previous) = (zeros(), zeros(), zeros(), zeros());
        Ok(Flow {
            poisson: Poisson::new(&grid, boundaries.pressure_ends()),
            inverse: [0, 1, 2].map(|d| Spacings::of(&grid, d)),
            p: Field::zeros(&grid),
            eddy: Field::zeros(&grid),
            grid,
            boundaries,
            viscosity,
            smagorinsky: None,
            u,
            force,
            solids: Vec::new(),
            inflow_shear: Vec::new(),
            time: 0.0,
            rhs,
            previous,
        })
    }

    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The flow's time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the clock (a flow spun up before a flight starts at a negative time) [s].
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    /// Velocity component `c` on its faces [m/s].
    pub fn velocity(&self, c: usize) -> &Field {
        &self.u[c]
    }

    /// Kinematic pressure at the cell centres [m²/s²].
    pub fn pressure(&self) -> &Field {
        &self.p
    }

    /// Models the unresolved turbulence with Smagorinsky's eddy viscosity of constant `cs` (none: laminar).
    pub fn set_smagorinsky(&mut self, cs: Option<f64>) {
        self.smagorinsky = cs;
    }

    /// Sets face `side` (0 low, 1 high) of direction `d` (a face that travels with a moving aircraft changes
    /// from step to step). The pressure solver's ends stay those the box was made with.
    pub fn set_boundary(&mut self, d: usize, side: usize, boundary: Boundary) {
        self.boundaries.0[d][side] = boundary;
    }

    /// Makes the inflow through a face normal to x vary with height: `shear(z)` added to its normal velocity,
    /// z the height of each layer of cells [m] (a wind's profile over the ground).
    pub fn set_inflow_shear(&mut self, shear: impl Fn(f64) -> f64) {
        let line = self.grid.line(2);
        self.inflow_shear = (0..line.cells() + 2)
            .map(|k| shear(line.centre(k)))
            .collect();
    }

    /// Puts `solids` in the flow, in place of those there were.
    pub fn set_solids(&mut self, solids: Vec<Solid>) {
        self.solids = solids;
    }

    pub fn solids_mut(&mut self) -> &mut [Solid] {
        &mut self.solids
    }

    /// Sets every face value of component `c` from `velocity(position)`, then applies the boundary conditions.
    pub fn set_velocity(&mut self, c: usize, velocity: impl Fn([f64; 3]) -> f64) {
        let g = &self.grid;
        let f = &mut self.u[c];
        for k in 0..f.dims[2] {
            for j in 0..f.dims[1] {
                for i in 0..f.dims[0] {
                    let x = g.face(c, i, j, k);
                    f.set(i, j, k, velocity(x));
                }
            }
        }
        self.boundaries
            .fill_velocity(g, c, &mut self.u, &self.inflow_shear);
    }

    /// Sets the body force to zero (before the zones add theirs for a step).
    pub fn clear_force(&mut self) {
        for f in &mut self.force {
            f.data.fill(0.0);
        }
    }

    /// Sets the body force along `c` to `acceleration` everywhere [m/s²] (in a box that accelerates, the air
    /// feels the opposite of the box's acceleration).
    pub fn set_uniform_force(&mut self, c: usize, acceleration: f64) {
        self.force[c].data.fill(acceleration);
    }

    /// The largest time step that keeps the explicit scheme stable: an advective Courant number `cfl` (RK3 is
    /// stable to about 1.7), the viscous limit, and no more than `cfl` cells travelled from rest under the
    /// body force (which sets the step while a rotor starts a still flow). The advective rate is the largest
    /// over the cells of Σ |u_c| / Δx_c, each component taken on the cell's high face.
    pub fn stable_step(&self, cfl: f64) -> f64 {
        let h = self.grid.smallest_cell();
        let (u, inverse) = (&self.u, &self.inverse);
        let dims = u[0].dims;
        let rate = (1..=self.grid.n[2])
            .into_par_iter()
            .map(|k| {
                let mut fastest = 0.0f64;
                for j in 1..=self.grid.n[1] {
                    let start = u[0].index(1, j, k);
                    let across = inverse[1].width[j].max(inverse[1].width[j + 1]);
                    let up = inverse[2].width[k].max(inverse[2].width[k + 1]);
                    for i in 0..dims[0] - 2 {
                        let n = start + i;
                        let along = inverse[0].width[i + 1].max(inverse[0].width[i + 2]);
                        let r = u[0].data[n].abs() * along
                            + u[1].data[n].abs() * across
                            + u[2].data[n].abs() * up;
                        fastest = fastest.max(r);
                    }
                }
                fastest
            })
            .reduce(|| 0.0, f64::max);
        let nu = self.viscosity + max_abs(&self.eddy.data);
        let push: f64 = (0..3).map(|c| max_abs(&self.force[c].data)).sum();
        let limit = |rate: f64, step: f64| if rate > 0.0 { step } else { f64::INFINITY };
        limit(rate, cfl / rate)
            .min(limit(nu, 0.2 * h * h / nu))
            .min(limit(push, (2.0 * cfl * h / push).sqrt()))
    }

    /// Advances the flow by `dt`. A flow that blows up (a value not finite) is an error naming the time.
    pub fn step(&mut self, dt: f64) -> Result<(), String> {
        // The eddy viscosity is held over the step's three stages.
        if let Some(cs) = self.smagorinsky {
            self.update_eddy_viscosity(cs);
        }
        for stage in 0..3 {
            // The outflow faces' pressure from the velocity the stage starts from: in a steady flow the one it
            // ends with (the predicted velocity, which has not felt the pressure, would be off by its gradient).
            let outflow = self.boundaries.outflow_pressure(&self.grid, &self.u);
            for c in 0..3 {
                if self.smagorinsky.is_some() {
                    self.momentum_rhs::<true>(c);
                } else {
                    self.momentum_rhs::<false>(c);
                }
            }
            let alpha = GAMMA[stage] + RHO[stage];
            for c in 0..3 {
                let (gamma, rho) = (GAMMA[stage] * dt, RHO[stage] * dt);
                let (u, rhs, previous) = (&mut self.u[c], &self.rhs[c], &mut self.previous[c]);
                u.data
                    .par_iter_mut()
                    .zip(rhs.data.par_iter())
                    .zip(previous.data.par_iter_mut())
                    .for_each(|((u, r), prev)| {
                        *u += gamma * r + rho * *prev;
                        *prev = *r;
                    });
                for solid in &mut self.solids {
                    solid.penalize(c, &mut self.u[c]);
                }
                self.boundaries
                    .fill_velocity(&self.grid, c, &mut self.u, &self.inflow_shear);
            }
            self.project(alpha * dt, &outflow);
            self.time += alpha * dt;
        }
        if !self
            .u
            .iter()
            .all(|f| f.data.par_iter().all(|v| v.is_finite()))
        {
            return Err(format!(
                "the flow diverged at t = {:.4} s: reduce the time step or refine the grid",
                self.time
            ));
        }
        Ok(())
    }

    /// The largest |∇·u| over the cells [1/s].
    pub fn max_divergence(&self) -> f64 {
        self.grid
            .interior()
            .map(|(i, j, k)| self.divergence(i, j, k).abs())
            .fold(0.0, f64::max)
    }

    /// Kinetic energy per unit mass summed over the cells, ½ Σ |u|² V (face values averaged to the centres)
    /// [m⁵/s²].
    pub fn kinetic_energy(&self) -> f64 {
        let e: f64 = self
            .grid
            .interior()
            .map(|(i, j, k)| {
                let v = self.centre_velocity(i, j, k);
                (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * self.grid.cell_volume(i, j, k)
            })
            .sum();
        0.5 * e
    }

    /// The velocity at the centre of cell (i, j, k), averaged from its faces [m/s].
    pub fn centre_velocity(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        [0, 1, 2].map(|c| {
            let f = &self.u[c];
            let n = f.index(i, j, k);
            0.5 * (f.data[n] + f.data[n - f.stride(c)])
        })
    }

    /// The velocity at point `p` [m], interpolated linearly between the cell centres (held at the outermost
    /// centres' values beyond them) [m/s].
    pub fn velocity_at(&self, p: [f64; 3]) -> [f64; 3] {
        let [(i, fi), (j, fj), (k, fk)] =
            [0, 1, 2].map(|d| self.grid.line(d).between_centres(p[d]));
        let mut v = [0.0; 3];
        for (dk, wk) in [(0, 1.0 - fk), (1, fk)] {
            for (dj, wj) in [(0, 1.0 - fj), (1, fj)] {
                for (di, wi) in [(0, 1.0 - fi), (1, fi)] {
                    let w = wi * wj * wk;
                    if w == 0.0 {
                        continue;
                    }
                    let c = self.centre_velocity(i + di, j + dj, k + dk);
                    for (v, c) in v.iter_mut().zip(c) {
                        *v += w * c;
                    }
                }
            }
        }
        v
    }

    /// The grid and the body force, for a zone to add its forces to.
    pub(super) fn grid_and_force(&mut self) -> (&Grid, &mut [Field; 3]) {
        (&self.grid, &mut self.force)
    }

    fn divergence(&self, i: usize, j: usize, k: usize) -> f64 {
        let n = self.u[0].index(i, j, k);
        let ijk = [i, j, k];
        (0..3)
            .map(|c| {
                (self.u[c].data[n] - self.u[c].data[n - self.u[c].stride(c)])
                    * self.inverse[c].width[ijk[c]]
            })
            .sum::<f64>()
    }

    /// Makes u divergence-free: ∇²φ = ∇·u / τ, u ← u − τ ∇φ, where τ = α dt of the stage; φ is the stage's
    /// pressure, `outflow` on the outflow faces.
    fn project(&mut self, tau: f64, outflow: &OutflowPressure) {
        let g = &self.grid;
        let [nx, ny, _] = g.n;
        let inverse = &self.inverse;
        {
            let u = &self.u;
            let scale = 1.0 / tau;
            let rhs = self.poisson.rhs_mut();
            rhs.par_chunks_mut(nx * ny)
                .enumerate()
                .for_each(|(k, layer)| {
                    let iz = inverse[2].width[k + 1];
                    for j in 0..ny {
                        let iy = inverse[1].width[j + 1];
                        let start = u[0].index(1, j + 1, k + 1);
                        let ix = &inverse[0].width[1..=nx];
                        let (sy, sz) = (u[1].stride(1), u[2].stride(2));
                        for (i, (out, ix)) in
                            layer[nx * j..nx * (j + 1)].iter_mut().zip(ix).enumerate()
                        {
                            let n = start + i;
                            let div = (u[0].data[n] - u[0].data[n - 1]) * ix
                                + (u[1].data[n] - u[1].data[n - sy]) * iy
                                + (u[2].data[n] - u[2].data[n - sz]) * iz;
                            *out = div * scale;
                        }
                    }
                });
        }
        // A face's pressure φ_f enters the end cell's second difference through its ghost, 2 φ_f − φ: the solver
        // takes φ_f = 0, so the rest moves to the right-hand side.
        let rhs = self.poisson.rhs_mut();
        for (d, side, face) in outflow.faces() {
            let cell = if side == 0 { 1 } else { g.n[d] };
            let weight =
                2.0 * inverse[d].width[cell] * inverse[d].gap[if side == 0 { 0 } else { g.n[d] }];
            let padded = self.p.dims;
            let (a, b) = across(d);
            for q in 1..=g.n[b] {
                for r in 1..=g.n[a] {
                    let mut ijk = [0; 3];
                    (ijk[d], ijk[a], ijk[b]) = (cell - 1, r - 1, q - 1);
                    rhs[ijk[0] + nx * (ijk[1] + ny * ijk[2])] -= weight * face[r + padded[a] * q];
                }
            }
        }
        self.poisson.solve();
        let solution = self.poisson.solution();
        let dims = self.p.dims;
        self.p
            .data
            .par_chunks_mut(dims[0] * dims[1])
            .skip(1)
            .zip(solution.par_chunks(nx * ny))
            .for_each(|(layer, solved)| {
                for (j, row) in solved.chunks(nx).enumerate() {
                    let start = 1 + dims[0] * (j + 1);
                    layer[start..start + nx].copy_from_slice(row);
                }
            });
        self.boundaries.fill_pressure(g, &mut self.p, outflow);
        for c in 0..3 {
            let (first, last) = self.boundaries.projected_faces(g, c);
            let gaps = &inverse[c].gap;
            let p = &self.p;
            let s = p.stride(c);
            let f = &mut self.u[c];
            let dims = f.dims;
            f.data
                .par_chunks_mut(dims[0] * dims[1])
                .enumerate()
                .for_each(|(k, layer)| {
                    let range = |d: usize| if d == c { first..=last } else { 1..=g.n[d] };
                    if !range(2).contains(&k) {
                        return;
                    }
                    for j in range(1) {
                        let row = dims[0] * j;
                        let base = p.index(0, j, k);
                        for i in range(0) {
                            let n = base + i;
                            let factor = tau * gaps[[i, j, k][c]];
                            layer[row + i] -= factor * (p.data[n + s] - p.data[n]);
                        }
                    }
                });
            self.boundaries
                .fill_velocity(g, c, &mut self.u, &self.inflow_shear);
        }
    }

    /// The Smagorinsky eddy viscosity (C_s Δ)² |S| at the cell centres, |S| = √(2 S_ij S_ij), Δ the cube root
    /// of the cell's volume.
    fn update_eddy_viscosity(&mut self, cs: f64) {
        let g = &self.grid;
        let u = &self.u;
        let inverse = &self.inverse;
        let dims = self.eddy.dims;
        self.eddy
            .data
            .par_chunks_mut(dims[0] * dims[1])
            .enumerate()
            .for_each(|(k, layer)| {
                if !(1..=g.n[2]).contains(&k) {
                    return;
                }
                for j in 1..=g.n[1] {
                    for i in 1..=g.n[0] {
                        let n = u[0].index(i, j, k);
                        let ijk = [i, j, k];
                        // ∂u_c/∂x_d at the centre: the face difference for c = d, else the average of the four
                        // edge differences around the centre.
                        let grad = |c: usize, d: usize| {
                            let f = &u[c].data;
                            let (sc, sd) = (u[c].stride(c), u[c].stride(d));
                            let at = ijk[d];
                            if c == d {
                                return (f[n] - f[n - sc]) * inverse[d].width[at];
                            }
                            let (up, down) = (inverse[d].gap[at], inverse[d].gap[at - 1]);
                            0.25 * ((f[n + sd] - f[n]) * up
                                + (f[n] - f[n - sd]) * down
                                + (f[n - sc + sd] - f[n - sc]) * up
                                + (f[n - sc] - f[n - sc - sd]) * down)
                        };
                        let shear = |c: usize, d: usize| 0.5 * (grad(c, d) + grad(d, c));
                        let (s00, s11, s22) = (grad(0, 0), grad(1, 1), grad(2, 2));
                        let (s01, s02, s12) = (shear(0, 1), shear(0, 2), shear(1, 2));
                        let s2 = s00 * s00
                            + s11 * s11
                            + s22 * s22
                            + 2.0 * (s01 * s01 + s02 * s02 + s12 * s12);
                        let delta2 = inverse[0].width_two_thirds[i]
                            * inverse[1].width_two_thirds[j]
                            * inverse[2].width_two_thirds[k];
                        layer[i + dims[0] * j] = cs * cs * delta2 * (2.0 * s2).sqrt();
                    }
                }
            });
        self.boundaries.fill_mirrored(g, &mut self.eddy);
    }

    /// The right-hand side of the momentum equation of component `c` at its unknown faces (`momentum.rs`).
    fn momentum_rhs<const TURBULENT: bool>(&mut self, c: usize) {
        let faces = self.boundaries.interior_faces(&self.grid, c);
        let terms = Terms {
            grid: &self.grid,
            u: &self.u,
            force: &self.force[c],
            eddy: &self.eddy,
            spacings: &self.inverse,
            viscosity: self.viscosity,
            from_layer: 1 + self
                .solids
                .iter()
                .map(Solid::inner_layers)
                .max()
                .unwrap_or(0),
        };
        terms.rhs::<TURBULENT>(c, faces, &mut self.rhs[c]);
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}
