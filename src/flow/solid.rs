//! A solid in the flow (the fuselage) as an immersed body of vanishing permeability (Brinkman penalization in
//! its volume-fraction form, Kajishima et al. 2001): at each stage of a step, before the projection, a face's
//! velocity becomes the mean over its control volume of the solid's velocity on the share the solid covers and
//! the air's on the rest, so that the flow goes round the solid's true volume. What this takes out of the air is
//! the force on the solid.

use super::grid::{Field, Grid};

/// Sub-samples per direction of a face's control volume for the share of it inside the solid.
const SAMPLES: usize = 4;

/// A face the solid covers.
#[derive(Debug, Clone, Copy)]
struct Covered {
    /// Index in the padded array.
    index: usize,
    /// Share of the face's control volume inside the solid.
    share: f64,
    /// The control volume [m³].
    volume: f64,
}

/// A solid moving at `velocity`, the faces it covers and how much of each.
#[derive(Debug, Clone, Default)]
pub struct Solid {
    pub velocity: [f64; 3],
    /// Per velocity component: the faces it covers.
    faces: [Vec<Covered>; 3],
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
        let padded = grid.padded();
        // The cells within one of the solid's bounding box (a face's control volume reaches half a cell over).
        let cell_range = |d: usize| {
            let line = grid.line(d);
            let lo = line
                .cell_of(centre[d] - semi_axes[d])
                .saturating_sub(1)
                .max(1);
            let hi = (line.cell_of(centre[d] + semi_axes[d]) + 1).min(grid.n[d]);
            lo..=hi
        };
        let mut faces: [Vec<Covered>; 3] = Default::default();
        for (c, list) in faces.iter_mut().enumerate() {
            for k in cell_range(2) {
                for j in cell_range(1) {
                    for i in cell_range(0) {
                        let f = grid.face(c, i, j, k);
                        // The control volume: the gap between the centres along c, the cell across.
                        let ijk = [i, j, k];
                        let size = [0, 1, 2].map(|d| {
                            let line = grid.line(d);
                            if d == c {
                                line.gap(ijk[d])
                            } else {
                                line.width(ijk[d])
                            }
                        });
                        let mut hits = 0;
                        for s in 0..SAMPLES.pow(3) {
                            let q = [s % SAMPLES, (s / SAMPLES) % SAMPLES, s / SAMPLES.pow(2)];
                            let p = [0, 1, 2].map(|d| {
                                f[d] + ((q[d] as f64 + 0.5) / SAMPLES as f64 - 0.5) * size[d]
                            });
                            if inside(p) {
                                hits += 1;
                            }
                        }
                        if hits > 0 {
                            list.push(Covered {
                                index: i + padded[0] * (j + padded[1] * k),
                                share: hits as f64 / SAMPLES.pow(3) as f64,
                                volume: size.iter().product(),
                            });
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
    pub fn volume(&self) -> f64 {
        self.faces[0].iter().map(|f| f.share * f.volume).sum()
    }

    /// Sets component `c` of the velocity on the faces the solid covers to its share of the solid's velocity
    /// and the rest of the air's (one stage).
    pub(super) fn penalize(&mut self, c: usize, u: &mut Field) {
        let target = self.velocity[c];
        let mut taken = 0.0;
        for f in &self.faces[c] {
            let before = u.data[f.index];
            let after = f.share * target + (1.0 - f.share) * before;
            u.data[f.index] = after;
            taken += (before - after) * f.volume;
        }
        self.impulse[c] += taken;
    }

    /// The momentum per unit density taken out of the air since the last call [m⁴/s], and starts again.
    pub fn take_impulse(&mut self) -> [f64; 3] {
        std::mem::take(&mut self.impulse)
    }
}
