//! The uniform staggered (MAC) grid: pressure at cell centres, each velocity component on the faces normal to it,
//! every array padded with one ghost layer that the boundary conditions fill.

/// A uniform grid of `n` cells of size `h` [m], its low corner at `origin` [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub n: [usize; 3],
    pub h: f64,
    pub origin: [f64; 3],
}

impl Grid {
    pub fn cells(&self) -> usize {
        self.n.iter().product()
    }

    /// The padded sizes (one ghost layer on each side).
    pub fn padded(&self) -> [usize; 3] {
        [self.n[0] + 2, self.n[1] + 2, self.n[2] + 2]
    }

    /// Centre of interior cell (i, j, k), indices from 1 [m].
    pub fn centre(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        let c = |d: usize, i: usize| self.origin[d] + (i as f64 - 0.5) * self.h;
        [c(0, i), c(1, j), c(2, k)]
    }

    /// Position of the face value of component `d` stored at (i, j, k): the cell's centre moved half a cell up
    /// along `d` [m].
    pub fn face(&self, d: usize, i: usize, j: usize, k: usize) -> [f64; 3] {
        let mut p = self.centre(i, j, k);
        p[d] += 0.5 * self.h;
        p
    }

    /// The interior cells (i, j, k), indices from 1, x fastest.
    pub fn interior(&self) -> impl Iterator<Item = (usize, usize, usize)> + use<> {
        let [nx, ny, nz] = self.n;
        (1..=nz).flat_map(move |k| (1..=ny).flat_map(move |j| (1..=nx).map(move |i| (i, j, k))))
    }

    pub fn extent(&self) -> [f64; 3] {
        [0, 1, 2].map(|d| self.n[d] as f64 * self.h)
    }
}

/// A scalar on the padded grid, x fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    pub dims: [usize; 3],
    pub data: Vec<f64>,
}

impl Field {
    pub fn zeros(grid: &Grid) -> Field {
        let dims = grid.padded();
        Field {
            dims,
            data: vec![0.0; dims.iter().product()],
        }
    }

    #[inline]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// The distance in the array between neighbours along `d`.
    #[inline]
    pub fn stride(&self, d: usize) -> usize {
        match d {
            0 => 1,
            1 => self.dims[0],
            _ => self.dims[0] * self.dims[1],
        }
    }

    #[inline]
    pub fn at(&self, i: usize, j: usize, k: usize) -> f64 {
        self.data[self.index(i, j, k)]
    }

    #[inline]
    pub fn set(&mut self, i: usize, j: usize, k: usize, v: f64) {
        let n = self.index(i, j, k);
        self.data[n] = v;
    }
}
