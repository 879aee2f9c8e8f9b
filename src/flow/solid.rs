//! A solid in the flow (the fuselage) as an immersed body of vanishing permeability (Brinkman penalization in
//! its volume-fraction form, Kajishima et al. 2001): at each stage of a step, before the projection, a face's
//! velocity becomes the mean over its control volume of the solid's velocity on the share the solid covers and
//! the air's on the rest, so that the flow goes round the solid's true volume. What this takes out of the air is
//! the force on the solid.

use super::grid::{Field, Grid};

/// Sub-samples per direction of a face's control volume for the share of it inside the solid.
const SAMPLES: usize = 4;

/// A solid moving at `velocity`, the faces it covers and how much of each.
#[derive(Debug, Clone, Default)]
pub struct Solid {
    pub velocity: [f64; 3],
    /// Per velocity component: (index in the padded array, share of the face's control volume inside).
    faces: [Vec<(usize, f64)>; 3],
    /// Momentum per unit density the penalization has taken out of the air since the last `take_impulse`
    /// [m⁴/s]: ρ times it is the impulse the air has given the solid.
    impulse: [f64; 3],
}

impl Solid {
    /// An ellipsoid of semi-axes `semi_axes` along x, y, z about `centre` [m].
    pub fn ellipsoid(
        grid: &Grid,
        centre: [f64; 3],
        semi_axes: [f64; 3],
        velocity: [f64; 3],
    ) -> Solid {
        let inside = |p: [f64; 3]| {
            (0..3)
                .map(|d| ((p[d] - centre[d]) / semi_axes[d]).powi(2))
                .sum::<f64>()
                <= 1.0
        };
        let h = grid.h;
        let padded = grid.padded();
        let cell_range = |d: usize| {
            let lo = ((centre[d] - semi_axes[d] - grid.origin[d]) / h).floor() as i64;
            let hi = ((centre[d] + semi_axes[d] - grid.origin[d]) / h).ceil() as i64 + 1;
            lo.max(1) as usize..=(hi.min(grid.n[d] as i64)).max(0) as usize
        };
        let mut faces: [Vec<(usize, f64)>; 3] = Default::default();
        for (c, list) in faces.iter_mut().enumerate() {
            for k in cell_range(2) {
                for j in cell_range(1) {
                    for i in cell_range(0) {
                        let f = grid.face(c, i, j, k);
                        let mut hits = 0;
                        for s in 0..SAMPLES.pow(3) {
                            let offset = [s % SAMPLES, (s / SAMPLES) % SAMPLES, s / SAMPLES.pow(2)]
                                .map(|q| ((q as f64 + 0.5) / SAMPLES as f64 - 0.5) * h);
                            if inside([f[0] + offset[0], f[1] + offset[1], f[2] + offset[2]]) {
                                hits += 1;
                            }
                        }
                        if hits > 0 {
                            let index = i + padded[0] * (j + padded[1] * k);
                            list.push((index, hits as f64 / SAMPLES.pow(3) as f64));
                        }
                    }
                }
            }
        }
        Solid {
            velocity,
            faces,
            impulse: [0.0; 3],
        }
    }

    /// The volume of the solid as the grid sees it [m³] (the x faces' shares).
    pub fn volume(&self, grid: &Grid) -> f64 {
        self.faces[0].iter().map(|(_, s)| s).sum::<f64>() * grid.h.powi(3)
    }

    /// Sets component `c` of the velocity on the faces the solid covers to its share of the solid's velocity
    /// and the rest of the air's (one stage).
    pub(super) fn penalize(&mut self, c: usize, u: &mut Field, cell_volume: f64) {
        let target = self.velocity[c];
        let mut taken = 0.0;
        for &(index, share) in &self.faces[c] {
            let before = u.data[index];
            let after = share * target + (1.0 - share) * before;
            u.data[index] = after;
            taken += before - after;
        }
        self.impulse[c] += taken * cell_volume;
    }

    /// The momentum per unit density taken out of the air since the last call [m⁴/s], and starts again.
    pub fn take_impulse(&mut self) -> [f64; 3] {
        std::mem::take(&mut self.impulse)
    }
}
