//! Planes out of the flow: the speed on the symmetry plane and on the horizontal plane through the hub (the
//! paper's velocity-magnitude figures).

use super::solver::Flow;

/// A plane through the hub.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// y = 0: the vertical plane along the flight direction.
    Symmetry,
    /// z = 0: the horizontal plane through the hub.
    Horizontal,
}

/// The speed on a plane, one value per cell, as rows from the top (largest z, or largest y) down, x increasing
/// to the right [m/s].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneField {
    pub plane: Plane,
    pub width: usize,
    pub height: usize,
    pub speeds: Vec<f64>,
    /// The cells' size [m].
    pub cell_m: f64,
    /// Where the point the plane was taken through lies on it, in cells from the top-left corner (right, down):
    /// what a picture of the plane is drawn around.
    pub through: [f64; 2],
    /// Lines to draw over the picture (the bodies in the flow, as whoever put them there sees them), each a
    /// polyline in the same cells from the top-left corner.
    pub outline: Vec<Vec<[f64; 2]>>,
}

impl PlaneField {
    /// A point of the plane [m, from the point it was taken through: right, up] in cells from the top-left.
    pub fn cells_at(&self, [right, up]: [f64; 2]) -> [f64; 2] {
        [
            self.through[0] + right / self.cell_m,
            self.through[1] - up / self.cell_m,
        ]
    }
}

/// The speed |u| on `plane` through the point `hub` [m]. Where the plane falls between two layers of cells,
/// their speeds are averaged.
pub fn speed_on(flow: &Flow, plane: Plane, hub: [f64; 3]) -> PlaneField {
    let g = flow.grid();
    let (normal, across) = match plane {
        Plane::Symmetry => (1, 2),
        Plane::Horizontal => (2, 1),
    };
    // The hub's coordinate in cells from the grid's low face: on a face, the two cells either side; else its
    // cell.
    let s = (hub[normal] - g.origin[normal]) / g.h;
    let n = g.n[normal];
    let (below, above) = if (s - s.round()).abs() < 1e-9 {
        let m = s.round() as usize;
        (m.clamp(1, n), (m + 1).clamp(1, n))
    } else {
        let m = (s.floor() as usize + 1).clamp(1, n);
        (m, m)
    };
    let (width, height) = (g.n[0], g.n[across]);
    let mut values = Vec::with_capacity(width * height);
    for row in (1..=height).rev() {
        for i in 1..=width {
            let speed = |layer: usize| {
                let mut ijk = [i, 0, 0];
                ijk[normal] = layer;
                ijk[across] = row;
                let v = flow.centre_velocity(ijk[0], ijk[1], ijk[2]);
                (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
            };
            values.push(0.5 * (speed(below) + speed(above)));
        }
    }
    PlaneField {
        plane,
        width,
        height,
        speeds: values,
        cell_m: g.h,
        through: [
            (hub[0] - g.origin[0]) / g.h,
            height as f64 - (hub[across] - g.origin[across]) / g.h,
        ],
        outline: Vec::new(),
    }
}

/// The speed on both planes through `hub`.
pub fn speed_planes(flow: &Flow, hub: [f64; 3]) -> [PlaneField; 2] {
    [
        speed_on(flow, Plane::Symmetry, hub),
        speed_on(flow, Plane::Horizontal, hub),
    ]
}
