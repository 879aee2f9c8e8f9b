//! The staggered (MAC) grid: pressure at cell centres, each velocity component on the faces normal to it,
//! every array padded with one ghost layer that the boundary conditions fill. The grid is a tensor product of
//! three lines of faces, each uniform or stretched, so that cells can be fine where the flow needs them and
//! coarse far away while every stencil stays that of a box.

/// One direction's cells: where its faces are, and the widths and centre-to-centre gaps the stencils divide by,
/// padded with a ghost cell at each end as wide as its neighbour (so a mirrored ghost value sits as far outside
/// the boundary face as the inner value sits inside).
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// The n + 1 face coordinates, increasing [m].
    faces: Vec<f64>,
    /// The n + 2 cell widths, ghosts included [m].
    widths: Vec<f64>,
    /// The n + 1 distances from the centre of cell i to that of cell i + 1, ghosts included [m].
    gaps: Vec<f64>,
    /// The n + 2 cell centres, ghosts included [m].
    centres: Vec<f64>,
    /// The cell size when all cells are equal.
    uniform: Option<f64>,
}

impl Line {
    /// `n` cells of size `h` from `origin`.
    pub fn uniform(n: usize, h: f64, origin: f64) -> Line {
        let at = |i: f64| origin + i * h;
        Line {
            faces: (0..=n).map(|i| at(i as f64)).collect(),
            widths: vec![h; n + 2],
            gaps: vec![h; n + 1],
            centres: (0..n + 2).map(|i| at(i as f64 - 0.5)).collect(),
            uniform: Some(h),
        }
    }

    /// The cells between consecutive `faces`, which must increase.
    pub fn from_faces(faces: Vec<f64>) -> Result<Line, String> {
        if faces.len() < 2 {
            return Err("a direction needs at least one cell (two faces)".into());
        }
        if !faces.iter().all(|f| f.is_finite()) || faces.windows(2).any(|w| w[1] <= w[0]) {
            return Err("the faces of a direction must be finite and increase".into());
        }
        let n = faces.len() - 1;
        let mut widths = Vec::with_capacity(n + 2);
        widths.push(faces[1] - faces[0]);
        widths.extend(faces.windows(2).map(|w| w[1] - w[0]));
        widths.push(faces[n] - faces[n - 1]);
        let mut centres = Vec::with_capacity(n + 2);
        centres.push(faces[0] - 0.5 * widths[0]);
        centres.extend(faces.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        centres.push(faces[n] + 0.5 * widths[n + 1]);
        let gaps = centres.windows(2).map(|w| w[1] - w[0]).collect();
        let first = widths[1];
        let uniform = widths
            .iter()
            .all(|w| (w - first).abs() <= 1e-12 * first)
            .then_some(first);
        Ok(Line {
            faces,
            widths,
            gaps,
            centres,
            uniform,
        })
    }

    /// Cells of `fine` [m] over `[fine_from, fine_to]`, growing outside it by `ratio` from one cell to the next
    /// until they reach `coarsest`, out to `from` and `to` [m]. The fine band's edges are kept where they are
    /// (its cells are made to fit a whole number into it) and the stretched parts end exactly on the box's
    /// ends.
    pub fn stretched(
        [from, to]: [f64; 2],
        [fine_from, fine_to]: [f64; 2],
        fine: f64,
        ratio: f64,
        coarsest: f64,
    ) -> Result<Line, String> {
        if !(from <= fine_from && fine_from < fine_to && fine_to <= to) {
            return Err(format!(
                "the fine band [{fine_from}, {fine_to}] m must lie inside the box [{from}, {to}] m"
            ));
        }
        let band = ((fine_to - fine_from) / fine).round().max(1.0) as usize;
        // The given size where the band holds whole cells of it, else the nearest that fits.
        let h = if ((fine_to - fine_from) - band as f64 * fine).abs() <= 1e-9 * fine {
            fine
        } else {
            (fine_to - fine_from) / band as f64
        };
        let inner: Vec<f64> = (0..=band).map(|i| fine_from + i as f64 * h).collect();
        let below = grown(fine_from - from, h, ratio, coarsest);
        let above = grown(to - fine_to, h, ratio, coarsest);
        let mut faces: Vec<f64> = below.iter().rev().map(|d| fine_from - d).collect();
        faces.extend(inner);
        faces.extend(above.iter().map(|d| fine_to + d));
        Line::from_faces(faces)
    }

    pub fn cells(&self) -> usize {
        self.faces.len() - 1
    }

    /// The face coordinates [m].
    pub fn faces(&self) -> &[f64] {
        &self.faces
    }

    /// Width of padded cell i (0 and n + 1 the ghosts) [m].
    #[inline]
    pub fn width(&self, i: usize) -> f64 {
        self.widths[i]
    }

    /// The padded widths.
    pub fn widths(&self) -> &[f64] {
        &self.widths
    }

    /// Distance from the centre of padded cell i to that of i + 1: the width of the control volume of the face
    /// between them [m].
    #[inline]
    pub fn gap(&self, i: usize) -> f64 {
        self.gaps[i]
    }

    pub fn gaps(&self) -> &[f64] {
        &self.gaps
    }

    /// Centre of padded cell i [m].
    #[inline]
    pub fn centre(&self, i: usize) -> f64 {
        self.centres[i]
    }

    /// The high face of padded cell i (face i between cells i and i + 1) [m].
    #[inline]
    pub fn face(&self, i: usize) -> f64 {
        self.centres[i] + 0.5 * self.widths[i]
    }

    pub fn uniform_size(&self) -> Option<f64> {
        self.uniform
    }

    pub fn smallest(&self) -> f64 {
        self.widths[1..=self.cells()]
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    pub fn start(&self) -> f64 {
        self.faces[0]
    }

    pub fn length(&self) -> f64 {
        self.faces[self.cells()] - self.faces[0]
    }

    /// The interior cell (from 1) that holds `x`, clamped to the line.
    pub fn cell_of(&self, x: f64) -> usize {
        self.faces
            .partition_point(|&f| f <= x)
            .clamp(1, self.cells())
    }

    /// Where `x` falls between the interior cell centres: the lower centre's index (from 1) and the fraction
    /// of the way to the next, clamped to the first and last centres.
    pub fn between_centres(&self, x: f64) -> (usize, f64) {
        let n = self.cells();
        if n == 1 || x <= self.centres[1] {
            return (1, 0.0);
        }
        if x >= self.centres[n] {
            return (n - 1, 1.0);
        }
        let i = self.centres[1..=n].partition_point(|&c| c <= x);
        (i, (x - self.centres[i]) / self.gaps[i])
    }
}

/// The offsets from a band's edge of cells that start at `h` and grow by `ratio` until `coarsest`, covering
/// `length` exactly: as many cells as come nearest to it, all scaled by the same factor to fit.
fn grown(length: f64, h: f64, ratio: f64, coarsest: f64) -> Vec<f64> {
    if length <= 1e-9 * h {
        return Vec::new();
    }
    let mut sizes = Vec::new();
    let (mut total, mut size) = (0.0, h);
    while total < length {
        size = (size * ratio).min(coarsest.max(h));
        sizes.push(size);
        total += size;
    }
    if sizes.len() > 1 && total - length > length - (total - size) {
        sizes.pop();
        total -= size;
    }
    let scale = length / total;
    let mut at = 0.0;
    let mut offsets: Vec<f64> = sizes
        .iter()
        .map(|s| {
            at += s * scale;
            at
        })
        .collect();
    if let Some(last) = offsets.last_mut() {
        *last = length;
    }
    offsets
}

/// A box of cells: three lines of faces.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub n: [usize; 3],
    lines: [Line; 3],
}

impl Grid {
    /// A uniform grid of `n` cubic cells of size `h` [m], its low corner at `origin` [m].
    pub fn uniform(n: [usize; 3], h: f64, origin: [f64; 3]) -> Grid {
        Grid::new([0, 1, 2].map(|d| Line::uniform(n[d], h, origin[d])))
    }

    pub fn new(lines: [Line; 3]) -> Grid {
        Grid {
            n: [0, 1, 2].map(|d| lines[d].cells()),
            lines,
        }
    }

    pub fn line(&self, d: usize) -> &Line {
        &self.lines[d]
    }

    pub fn cells(&self) -> usize {
        self.n.iter().product()
    }

    /// The padded sizes (one ghost layer on each side).
    pub fn padded(&self) -> [usize; 3] {
        [self.n[0] + 2, self.n[1] + 2, self.n[2] + 2]
    }

    /// The low corner [m].
    pub fn origin(&self) -> [f64; 3] {
        [0, 1, 2].map(|d| self.lines[d].start())
    }

    /// Centre of padded cell (i, j, k), interior indices from 1 [m].
    pub fn centre(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        [
            self.lines[0].centre(i),
            self.lines[1].centre(j),
            self.lines[2].centre(k),
        ]
    }

    /// Position of the face value of component `d` stored at (i, j, k): the cell's high face along `d` [m].
    pub fn face(&self, d: usize, i: usize, j: usize, k: usize) -> [f64; 3] {
        let mut p = self.centre(i, j, k);
        p[d] = self.lines[d].face([i, j, k][d]);
        p
    }

    /// The sizes of padded cell (i, j, k) [m].
    pub fn sizes(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        [
            self.lines[0].width(i),
            self.lines[1].width(j),
            self.lines[2].width(k),
        ]
    }

    /// Volume of padded cell (i, j, k) [m³].
    pub fn cell_volume(&self, i: usize, j: usize, k: usize) -> f64 {
        self.sizes(i, j, k).iter().product()
    }

    /// Volume of the control volume of the face of component `d` stored at (i, j, k): from the cell's centre to
    /// the next cell's along `d`, the cell's widths across [m³].
    pub fn face_volume(&self, d: usize, i: usize, j: usize, k: usize) -> f64 {
        let ijk = [i, j, k];
        (0..3)
            .map(|e| {
                if e == d {
                    self.lines[e].gap(ijk[e])
                } else {
                    self.lines[e].width(ijk[e])
                }
            })
            .product()
    }

    /// The interior cells (i, j, k), indices from 1, x fastest.
    pub fn interior(&self) -> impl Iterator<Item = (usize, usize, usize)> + use<> {
        let [nx, ny, nz] = self.n;
        (1..=nz).flat_map(move |k| (1..=ny).flat_map(move |j| (1..=nx).map(move |i| (i, j, k))))
    }

    pub fn extent(&self) -> [f64; 3] {
        [0, 1, 2].map(|d| self.lines[d].length())
    }

    /// The smallest cell size in any direction [m].
    pub fn smallest_cell(&self) -> f64 {
        self.lines
            .iter()
            .map(Line::smallest)
            .fold(f64::INFINITY, f64::min)
    }

    /// The interior cell that holds `p`, clamped to the box.
    pub fn cell_of(&self, p: [f64; 3]) -> [usize; 3] {
        [0, 1, 2].map(|d| self.lines[d].cell_of(p[d]))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A stretched line keeps its fine band exactly, grows by no more than the ratio (the last cell, which takes
    /// up the rest, by no more than 1.5 times that), and ends on the box's ends.
    #[test]
    fn a_stretched_line_grows_smoothly_to_the_box_ends() {
        let line = Line::stretched([-10.0, 25.0], [-2.0, 3.0], 0.25, 1.1, 2.0).unwrap();
        let faces = line.faces();
        assert!((faces[0] + 10.0).abs() < 1e-12);
        assert!((faces[faces.len() - 1] - 25.0).abs() < 1e-12);
        assert!(faces.iter().any(|f| (f + 2.0).abs() < 1e-12));
        assert!(faces.iter().any(|f| (f - 3.0).abs() < 1e-12));
        let widths = &line.widths()[1..=line.cells()];
        assert!((line.smallest() - 0.25).abs() < 1e-12);
        for w in widths.windows(2) {
            let growth = (w[1] / w[0]).max(w[0] / w[1]);
            assert!(growth <= 1.1 * 1.5 + 1e-9, "growth {growth} in {widths:?}");
        }
        assert!(widths.iter().all(|&w| w <= 2.0 * 1.5 + 1e-9));
        assert!(line.uniform_size().is_none());
        assert_eq!(Line::uniform(4, 0.5, 1.0).uniform_size(), Some(0.5));
    }

    #[test]
    fn locates_points_between_centres() {
        let line = Line::from_faces(vec![0.0, 1.0, 3.0, 7.0]).unwrap();
        assert_eq!(line.cell_of(2.0), 2);
        assert_eq!(line.cell_of(-1.0), 1);
        assert_eq!(line.cell_of(9.0), 3);
        let (i, f) = line.between_centres(3.5);
        assert_eq!(i, 2);
        assert!((f - 0.5).abs() < 1e-12, "{f}");
        assert_eq!(line.between_centres(0.1), (1, 0.0));
        assert_eq!(line.between_centres(6.0), (2, 1.0));
        assert!(Line::from_faces(vec![0.0, 1.0, 1.0]).is_err());
    }
}
