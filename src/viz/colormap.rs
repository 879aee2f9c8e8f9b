//! Scalar fields as colormapped images with a fixed, labelled value range, so that frames of a run and runs of a
//! study compare at a glance.

use crate::flow::PlaneField;
use crate::model::disc_map::DiscMap;

/// Viridis (perceptually uniform, legible in grey scale) at nine evenly spaced stops, interpolated linearly.
const VIRIDIS: [[f64; 3]; 9] = [
    [68.0, 1.0, 84.0],
    [71.0, 44.0, 122.0],
    [59.0, 81.0, 139.0],
    [44.0, 113.0, 142.0],
    [33.0, 144.0, 141.0],
    [39.0, 173.0, 129.0],
    [92.0, 200.0, 99.0],
    [170.0, 220.0, 50.0],
    [253.0, 231.0, 37.0],
];

/// The speed in the flow around the aircraft, on one scale for every frame and picture.
pub const FLOW_SPEED: FieldScale = FieldScale {
    name: "speed",
    unit: "m/s",
    range: (0.0, 40.0),
};

/// A field's name, unit and the fixed range its colours span (values outside take the end colours).
#[derive(Debug, Clone, Copy)]
pub struct FieldScale {
    pub name: &'static str,
    pub unit: &'static str,
    pub range: (f64, f64),
}

impl FieldScale {
    /// The colour of `value`.
    pub fn color(&self, value: f64) -> [u8; 3] {
        let (lo, hi) = self.range;
        let t = ((value - lo) / (hi - lo)).clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
        let k = (t as usize).min(VIRIDIS.len() - 2);
        let f = t - k as f64;
        let mut rgb = [0u8; 3];
        for (c, out) in rgb.iter_mut().enumerate() {
            *out = (VIRIDIS[k][c] + f * (VIRIDIS[k + 1][c] - VIRIDIS[k][c])).round() as u8;
        }
        rgb
    }

    /// The colour of the `i`-th of `n` equal parts of a colour bar, low values first (at the part's middle).
    pub fn bar_color(&self, i: usize, n: usize) -> [u8; 3] {
        let (lo, hi) = self.range;
        self.color(lo + (hi - lo) * (i as f64 + 0.5) / n as f64)
    }

    /// A horizontal colour bar, `width` × `height` RGBA pixels, low values on the left.
    pub fn colorbar(&self, width: usize, height: usize) -> Vec<u8> {
        let row: Vec<[u8; 3]> = (0..width).map(|i| self.bar_color(i, width)).collect();
        (0..height)
            .flat_map(|_| row.iter().flat_map(|c| [c[0], c[1], c[2], 255]))
            .collect()
    }
}

/// Which disc-map cell each pixel of a `size` × `size` top view shows (forward up, starboard right), worked out
/// once: the geometry of the grid does not change during a run.
#[derive(Debug, Clone)]
pub struct DiscRaster {
    pub size: usize,
    cells: Vec<Option<usize>>,
}

impl DiscRaster {
    pub fn new(map: &DiscMap, size: usize) -> DiscRaster {
        let r = map.radius_m;
        let at = |k: usize| r - (k as f64 + 0.5) * 2.0 * r / size as f64;
        let cells = (0..size * size)
            .map(|p| map.cell_at(at(p / size), -at(p % size)))
            .collect();
        DiscRaster { size, cells }
    }

    /// The field as RGBA pixels, transparent outside the blades' annulus.
    pub fn image(&self, field: &[f64], scale: &FieldScale) -> Vec<u8> {
        self.cells
            .iter()
            .flat_map(|cell| match cell {
                Some(k) => {
                    let [r, g, b] = scale.color(field[*k]);
                    [r, g, b, 255]
                }
                None => [0; 4],
            })
            .collect()
    }
}

/// What the ground's share of a plane is tinted with, and how much of the speed's colour shows through.
const GROUND: [f64; 3] = [110.0, 100.0, 90.0];
const GROUND_SHOWS: f64 = 0.25;

/// The colour of `value` on `plane` at pixel row `row` (from the top): the scale's, tinted under the ground.
pub fn plane_color(plane: &PlaneField, scale: &FieldScale, value: f64, row: f64) -> [u8; 3] {
    let color = scale.color(value);
    if !plane.in_ground(row) {
        return color;
    }
    [0, 1, 2]
        .map(|c| (GROUND_SHOWS * color[c] as f64 + (1.0 - GROUND_SHOWS) * GROUND[c]).round() as u8)
}

/// The colours of a plane's samples, row by row from the top (one per sample, for a texture that interpolates).
pub fn plane_rgb(plane: &PlaneField, scale: &FieldScale) -> Vec<[u8; 3]> {
    plane
        .speeds
        .iter()
        .enumerate()
        .map(|(n, &v)| plane_color(plane, scale, v, (n / plane.width) as f64 + 0.5))
        .collect()
}

/// A PNG of a plane's field, `zoom` pixels across each of its samples, the values interpolated bilinearly between
/// them, tinted under the ground; its outline drawn over it in white, and under it a strip of the colour scale
/// with a tick at every tenth of its range (the scale's ends are the picture's fixed range, written in the file's
/// documentation).
pub fn field_png(plane: &PlaneField, scale: &FieldScale, zoom: usize) -> Vec<u8> {
    use image::ImageEncoder;
    let (width, height) = (plane.width, plane.height);
    let (w, h) = (width * zoom, height * zoom);
    let bar = (zoom * 3).max(12);
    let mut rgb = vec![255u8; 3 * w * (h + bar)];
    let value = |x: usize, y: usize| plane.speeds[y * width + x];
    for py in 0..h {
        let (y0, y1, fy) = between(py, zoom, height);
        for px in 0..w {
            let (x0, x1, fx) = between(px, zoom, width);
            let top = value(x0, y0) + fx * (value(x1, y0) - value(x0, y0));
            let bottom = value(x0, y1) + fx * (value(x1, y1) - value(x0, y1));
            let k = 3 * (py * w + px);
            let row = (py as f64 + 0.5) / zoom as f64;
            rgb[k..k + 3].copy_from_slice(&plane_color(
                plane,
                scale,
                top + fy * (bottom - top),
                row,
            ));
        }
    }
    let cell = zoom as f64;
    for line in &plane.outline {
        for pair in line.windows(2) {
            let [a, b] = [pair[0], pair[1]].map(|[x, y]| [x * cell, y * cell]);
            draw_line(&mut rgb, w, h, a, b);
        }
    }
    for px in 0..w {
        let color = scale.bar_color(px, w);
        let tick = (px * 10) % w < 10 && px > 0;
        for py in h + 2..h + bar {
            let k = 3 * (py * w + px);
            let c = if tick && py < h + bar / 2 {
                [255; 3]
            } else {
                color
            };
            rgb[k..k + 3].copy_from_slice(&c);
        }
    }
    let mut png = Vec::new();
    // Encoding into memory fails only for an image larger than PNG allows: then the picture is empty.
    let _ = image::codecs::png::PngEncoder::new(&mut png).write_image(
        &rgb,
        w as u32,
        (h + bar) as u32,
        image::ExtendedColorType::Rgb8,
    );
    png
}

/// The cells either side of pixel `p`'s centre along an axis of `n` cells `zoom` pixels wide, and the weight
/// of the second (the first and last half cells hold the edge value).
fn between(p: usize, zoom: usize, n: usize) -> (usize, usize, f64) {
    let u = ((p as f64 + 0.5) / zoom as f64 - 0.5).clamp(0.0, (n - 1) as f64);
    let i = (u as usize).min(n.saturating_sub(2));
    (i, (i + 1).min(n - 1), u - i as f64)
}

/// A white line from a to b [pixels] on a `w` × `h` RGB picture, clipped to it (a line along an edge, as the
/// ground on the floor of the box, on the edge's pixels).
fn draw_line(rgb: &mut [u8], w: usize, h: usize, a: [f64; 2], b: [f64; 2]) {
    let steps = (b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil().max(1.0) as usize;
    let inside = |v: f64, n: usize| {
        (-1.0..=n as f64 + 1.0)
            .contains(&v)
            .then(|| (v.max(0.0) as usize).min(n - 1))
    };
    for s in 0..=steps {
        let t = s as f64 / steps as f64;
        let (x, y) = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
        if let (Some(x), Some(y)) = (inside(x, w), inside(y, h)) {
            let k = 3 * (y * w + x);
            rgb[k..k + 3].copy_from_slice(&[255; 3]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetry plane of metre pixels, `width` across, rows of `speeds` from the top, taken through its middle.
    fn symmetry_plane(width: usize, speeds: Vec<f64>) -> PlaneField {
        let height = speeds.len() / width;
        PlaneField {
            plane: crate::flow::Plane::Symmetry,
            width,
            height,
            speeds,
            cell_m: 1.0,
            through: [0.5 * width as f64, 0.5 * height as f64],
            outline: Vec::new(),
            ground_row: None,
        }
    }

    #[test]
    fn colours_run_from_dark_purple_to_yellow_and_clamp() {
        let s = FieldScale {
            name: "test",
            unit: "-",
            range: (0.0, 10.0),
        };
        assert_eq!(s.color(0.0), [68, 1, 84]);
        assert_eq!(s.color(10.0), [253, 231, 37]);
        assert_eq!(s.color(-5.0), s.color(0.0));
        assert_eq!(s.color(50.0), s.color(10.0));
        assert_eq!(s.color(5.0), [33, 144, 141]);
        let bar = s.colorbar(8, 2);
        assert_eq!(bar.len(), 8 * 2 * 4);
        assert!(bar[..4] != bar[28..32], "the bar runs through the colours");
    }

    #[test]
    fn a_plane_is_interpolated_between_cell_centres_with_its_outline_over_it() {
        // Two cells side by side, 0 and 40 m/s; a line down the right cell's middle.
        let plane = PlaneField {
            outline: vec![vec![[1.75, 0.0], [1.75, 1.0]]],
            ..symmetry_plane(2, vec![0.0, 40.0])
        };
        let zoom = 8;
        let png = field_png(&plane, &FLOW_SPEED, zoom);
        let image = image::load_from_memory(&png).unwrap().to_rgb8();
        let bar = 3 * zoom;
        assert_eq!(image.dimensions(), (16, (zoom + bar) as u32));
        let at = |x: u32, y: u32| image.get_pixel(x, y).0;
        // The first cell's centre and the edge half cell hold its value; half way between the centres, 20 m/s.
        assert_eq!(at(0, 4), FLOW_SPEED.color(0.0));
        assert_eq!(at(3, 4), FLOW_SPEED.color(0.0));
        let (left, right) = (at(7, 4), at(8, 4));
        assert_eq!(left, FLOW_SPEED.color(40.0 * (7.5 - 4.0) / 8.0));
        assert_eq!(right, FLOW_SPEED.color(40.0 * (8.5 - 4.0) / 8.0));
        // The outline, white, at x = 1.75 cells = 14 pixels, top to bottom.
        for y in 0..zoom as u32 {
            assert_eq!(at(14, y), [255; 3], "row {y}");
        }
        assert_ne!(at(13, 4), [255; 3]);
        // Under it the scale, dark on the left, yellow on the right.
        assert_eq!(
            at(0, zoom as u32 + bar as u32 - 1),
            FLOW_SPEED.color(40.0 * 0.5 / 16.0)
        );
        assert_eq!(
            at(15, zoom as u32 + bar as u32 - 1),
            FLOW_SPEED.color(40.0 * 15.5 / 16.0)
        );
    }

    #[test]
    fn the_plane_under_the_ground_is_tinted_and_the_air_over_it_is_not() {
        // One column of two samples at 20 m/s; the ground a third of the way into the lower one.
        let plane = PlaneField {
            ground_row: Some(1.3),
            ..symmetry_plane(1, vec![20.0, 20.0])
        };
        let air = FLOW_SPEED.color(20.0);
        let samples = plane_rgb(&plane, &FLOW_SPEED);
        assert_eq!(samples[0], air);
        assert_ne!(
            samples[1], air,
            "the lower sample's centre (1.5) is under the ground"
        );
        let png = field_png(&plane, &FLOW_SPEED, 10);
        let image = image::load_from_memory(&png).unwrap().to_rgb8();
        // Pixel rows 0-12 are air (their centres above 13 pixels), 13-19 the ground.
        assert_eq!(image.get_pixel(0, 12).0, air);
        assert_eq!(image.get_pixel(0, 13).0, samples[1]);
        assert_eq!(image.get_pixel(0, 19).0, samples[1]);
    }
}
