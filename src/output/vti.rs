//! The whole flow as VTK XML, for ParaView: image data (`.vti`) on equal cubic cells, a rectilinear grid
//! (`.vtr`, the face coordinates of each direction) on stretched ones.

use crate::error::Result;
use crate::files::write_atomic;
use crate::flow::{Flow, Grid};
use std::fmt::Write as _;
use std::path::Path;

/// The extension of the VTK file for `grid`: `vti` when its cells are equal cubes, else `vtr`.
pub fn vtk_extension(grid: &Grid) -> &'static str {
    match cube_size(grid) {
        Some(_) => "vti",
        None => "vtr",
    }
}

fn cube_size(grid: &Grid) -> Option<f64> {
    let h = grid.line(0).uniform_size()?;
    (1..3)
        .all(|d| grid.line(d).uniform_size() == Some(h))
        .then_some(h)
}

/// Writes the flow as VTK XML (`vtk_extension` says which kind): the cell velocities (averaged from the faces)
/// and the kinematic pressure, in ASCII, through a temporary file.
pub fn write_vtk(flow: &Flow, path: &Path) -> Result<()> {
    let g = flow.grid();
    let [nx, ny, nz] = g.n;
    let mut text = String::new();
    // Writing to a String cannot fail.
    let w = |text: &mut String, s: std::fmt::Arguments| {
        let _ = text.write_fmt(s);
    };
    let extent = format!("0 {nx} 0 {ny} 0 {nz}");
    let kind = match cube_size(g) {
        Some(h) => {
            let o = g.origin();
            w(
                &mut text,
                format_args!(
                    "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" \
                     byte_order=\"LittleEndian\">\n<ImageData WholeExtent=\"{extent}\" Origin=\"{} {} {}\" \
                     Spacing=\"{h} {h} {h}\">\n",
                    o[0], o[1], o[2]
                ),
            );
            "ImageData"
        }
        None => {
            w(
                &mut text,
                format_args!(
                    "<?xml version=\"1.0\"?>\n<VTKFile type=\"RectilinearGrid\" version=\"0.1\" \
                     byte_order=\"LittleEndian\">\n<RectilinearGrid WholeExtent=\"{extent}\">\n"
                ),
            );
            "RectilinearGrid"
        }
    };
    w(&mut text, format_args!("<Piece Extent=\"{extent}\">\n"));
    if kind == "RectilinearGrid" {
        text.push_str("<Coordinates>\n");
        for d in 0..3 {
            w(
                &mut text,
                format_args!("<DataArray type=\"Float64\" format=\"ascii\">\n"),
            );
            for f in g.line(d).faces() {
                w(&mut text, format_args!("{f}\n"));
            }
            text.push_str("</DataArray>\n");
        }
        text.push_str("</Coordinates>\n");
    }
    text.push_str(
        "<CellData Vectors=\"velocity\" Scalars=\"pressure\">\n\
         <DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n",
    );
    for (i, j, k) in g.interior() {
        let v = flow.centre_velocity(i, j, k);
        w(
            &mut text,
            format_args!("{} {} {}\n", v[0] as f32, v[1] as f32, v[2] as f32),
        );
    }
    text.push_str(
        "</DataArray>\n<DataArray type=\"Float32\" Name=\"pressure\" format=\"ascii\">\n",
    );
    for (i, j, k) in g.interior() {
        w(
            &mut text,
            format_args!("{}\n", flow.pressure().at(i, j, k) as f32),
        );
    }
    w(
        &mut text,
        format_args!("</DataArray>\n</CellData>\n</Piece>\n</{kind}>\n</VTKFile>\n"),
    );
    write_atomic(path, text.as_bytes())
}
