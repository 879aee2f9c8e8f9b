//! A solid in the flow (an airframe, the ground) as an immersed body of vanishing permeability (Brinkman penalization in
//! its volume-fraction form, Kajishima et al. 2001): at each stage of a step, before the projection, a face's
//! velocity becomes the mean over its control volume of the solid's velocity on the share the solid covers and
//! the air's on the rest, so that the flow goes round the solid's true volume. What this takes out of the air is
//! the force on the solid.

use super::grid::{Field, Grid};

/// Sub-samples per direction of a face's control volume for the share of it inside the solid.
const SAMPLES: usize = 4;

/// The share of the control volume of component `c`'s face at `ijk` that `inside` holds, sampled at
/// `SAMPLES`³ points, and the control volume [m³].
fn covered(
    grid: &Grid,
    c: usize,
    ijk: [usize; 3],
    inside: &impl Fn([f64; 3]) -> bool,
) -> (f64, f64) {
    let f = grid.face(c, ijk[0], ijk[1], ijk[2]);
    // The control volume: the gap between the centres along c, the cell across.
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
        let p = [0, 1, 2].map(|d| f[d] + ((q[d] as f64 + 0.5) / SAMPLES as f64 - 0.5) * size[d]);
        if inside(p) {
            hits += 1;
        }
    }
    (hits as f64 / SAMPLES.pow(3) as f64, size.iter().product())
}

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
        Solid::ellipsoids(grid, &[(centre, semi_axes)], velocity)
    }

    /// The union of ellipsoids, each (centre, semi-axes along x, y, z) [m]: a body of several parts (a pod, a
    /// mast, a hub).
    pub fn ellipsoids(grid: &Grid, parts: &[([f64; 3], [f64; 3])], velocity: [f64; 3]) -> Solid {
        let inside = |p: [f64; 3]| {
            parts.iter().any(|(centre, semi_axes)| {
                (0..3)
                    .map(|d| ((p[d] - centre[d]) / semi_axes[d]).powi(2))
                    .sum::<f64>()
                    <= 1.0
            })
        };
        let padded = grid.padded();
        // The cells within one of the parts' bounding boxes (a face's control volume reaches half a cell over).
        let mut ranges: Vec<[std::ops::RangeInclusive<usize>; 3]> = parts
            .iter()
            .map(|(centre, semi_axes)| {
                [0, 1, 2].map(|d| {
                    let line = grid.line(d);
                    let lo = line
                        .cell_of(centre[d] - semi_axes[d])
                        .saturating_sub(1)
                        .max(1);
                    let hi = (line.cell_of(centre[d] + semi_axes[d]) + 1).min(grid.n[d]);
                    lo..=hi
                })
            })
            .collect();
        ranges.dedup();
        let mut faces: [Vec<Covered>; 3] = Default::default();
        for (c, list) in faces.iter_mut().enumerate() {
            let mut seen = std::collections::BTreeSet::new();
            for [ri, rj, rk] in &ranges {
                for k in rk.clone() {
                    for j in rj.clone() {
                        for i in ri.clone() {
                            let index = i + padded[0] * (j + padded[1] * k);
                            if !seen.insert(index) {
                                continue;
                            }
                            let (share, volume) = covered(grid, c, [i, j, k], &inside);
                            if share > 0.0 {
                                list.push(Covered {
                                    index,
                                    share,
                                    volume,
                                });
                            }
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

    /// The ground under a box: everything below `height` [m], moving at `velocity`. A face's share is the part
    /// of its control volume's height below the plane.
    pub fn below(grid: &Grid, height: f64, velocity: [f64; 3]) -> Solid {
        let padded = grid.padded();
        let z = grid.line(2);
        let mut faces: [Vec<Covered>; 3] = Default::default();
        for (c, list) in faces.iter_mut().enumerate() {
            for k in 1..=grid.n[2] {
                // The control volume's vertical extent: centre to centre for w, the cell for u and v.
                let (low, high) = if c == 2 {
                    (z.centre(k), z.centre(k + 1))
                } else {
                    (z.face(k - 1), z.face(k))
                };
                let share = ((height - low) / (high - low)).clamp(0.0, 1.0);
                if share <= 0.0 {
                    continue;
                }
                for j in 1..=grid.n[1] {
                    for i in 1..=grid.n[0] {
                        list.push(Covered {
                            index: i + padded[0] * (j + padded[1] * k),
                            share,
                            volume: grid.face_volume(c, i, j, k),
                        });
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
