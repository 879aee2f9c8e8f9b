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

/// The speed on a plane, one value per pixel, as rows from the top (largest z, or largest y) down, x increasing
/// to the right [m/s].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneField {
    pub plane: Plane,
    pub width: usize,
    pub height: usize,
    pub speeds: Vec<f64>,
    /// The pixels' size [m].
    pub cell_m: f64,
    /// Where the point the plane was taken through lies on it, in pixels from the top-left corner (right, down):
    /// what a picture of the plane is drawn around.
    pub through: [f64; 2],
    /// Lines to draw over the picture (the bodies in the flow, as whoever put them there sees them), each a
    /// polyline in the same pixels from the top-left corner.
    pub outline: Vec<Vec<[f64; 2]>>,
    /// Where the plane enters the ground, in pixels from the top (below it the air is the ground's own motion,
    /// which a picture shades); none where the plane does not reach it.
    pub ground_row: Option<f64>,
}

impl PlaneField {
    /// Whether pixel row `row` (from the top, a fraction within a pixel) lies under the ground.
    pub fn in_ground(&self, row: f64) -> bool {
        self.ground_row.is_some_and(|ground| row > ground)
    }

    /// A point of the plane [m, from the point it was taken through: right, up] in pixels from the top-left.
    pub fn cells_at(&self, [right, up]: [f64; 2]) -> [f64; 2] {
        [
            self.through[0] + right / self.cell_m,
            self.through[1] - up / self.cell_m,
        ]
    }
}

/// Pixels per smallest cell along each side of a plane's picture.
const PIXELS_PER_CELL: f64 = 2.0;
/// Most pixels along a side of a plane's picture.
const MAX_PIXELS: usize = 1024;

/// The speed |u| on `plane` through the point `hub` [m], on square pixels of half the smallest cell, the
/// velocity interpolated linearly between the cell centres.
pub fn speed_on(flow: &Flow, plane: Plane, hub: [f64; 3]) -> PlaneField {
    let g = flow.grid();
    let across = match plane {
        Plane::Symmetry => 2,
        Plane::Horizontal => 1,
    };
    let (x, a) = (g.line(0), g.line(across));
    let pixel = (g.smallest_cell() / PIXELS_PER_CELL)
        .max(x.length() / MAX_PIXELS as f64)
        .max(a.length() / MAX_PIXELS as f64);
    let count = |length: f64| ((length / pixel).round() as usize).clamp(1, MAX_PIXELS);
    let (width, height) = (count(x.length()), count(a.length()));
    let top = a.start() + a.length();
    let (step_x, step_a) = (x.length() / width as f64, a.length() / height as f64);
    let mut speeds = Vec::with_capacity(width * height);
    for row in 0..height {
        let along_a = top - (row as f64 + 0.5) * step_a;
        for column in 0..width {
            let mut p = hub;
            p[0] = x.start() + (column as f64 + 0.5) * step_x;
            p[across] = along_a;
            let v = flow.velocity_at(p);
            speeds.push((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
        }
    }
    PlaneField {
        plane,
        width,
        height,
        speeds,
        cell_m: step_x,
        through: [(hub[0] - x.start()) / step_x, (top - hub[across]) / step_a],
        outline: Vec::new(),
        ground_row: None,
    }
}

/// The speed on both planes through `hub`.
pub fn speed_planes(flow: &Flow, hub: [f64; 3]) -> [PlaneField; 2] {
    [
        speed_on(flow, Plane::Symmetry, hub),
        speed_on(flow, Plane::Horizontal, hub),
    ]
}
