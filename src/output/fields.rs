//! The flow around flights as files: the whole flow as VTK image data and the speed on the two planes through
//! the hub as PNG.

use super::set::ResultSet;
use super::vti::{vtk_extension, write_vtk};
use crate::error::{Error, Result};
use crate::files::{prepare_dir, write_atomic};
use crate::flow::speed_planes;
use crate::flow::{Flow, Plane, PlaneField};
use crate::study::{RunEvent, Sink};
use crate::viz::colormap::{FLOW_SPEED, FieldScale, field_png};
use std::path::Path;

/// Pixels of the speed pictures across a sample of the plane (half the smallest cell; the samples interpolated
/// bilinearly in between): a box of 34 m at the default grid is 2048 pixels across.
const ZOOM: usize = 8;

/// A sink that writes each flow snapshot of a run into DIR/FLIGHT: flow_tT.vti and the speed on the two planes
/// through the hub (on the fixed 0-40 m/s scale, so that flights and times compare), published as one set when
/// the run has finished. The first failure is kept and the later snapshots skipped.
pub struct FieldWriter {
    set: Option<ResultSet>,
    failed: Option<Error>,
}

impl FieldWriter {
    /// A writer into `dir`, which it takes for the run; none writes nothing.
    pub fn new(dir: Option<&Path>) -> Result<FieldWriter> {
        Ok(FieldWriter {
            set: dir.map(|d| ResultSet::open(d, "fields", &[])).transpose()?,
            failed: None,
        })
    }

    /// Publishes what was written, or returns the first failure to write.
    pub fn finish(self) -> Result<()> {
        if let Some(e) = self.failed {
            return Err(e);
        }
        self.set.map_or(Ok(()), ResultSet::publish)
    }
}

impl Sink for FieldWriter {
    fn event(&mut self, e: &RunEvent) {
        if let (
            Some(set),
            None,
            RunEvent::FlowSnapshot {
                flight,
                t,
                flow,
                planes,
            },
        ) = (&self.set, &self.failed, e)
        {
            let stem = format!("_t{t:06.2}");
            let dir = set.staging().join(flight.to_string());
            if let Err(e) = write_flow_files(&dir, &stem, flow, *planes, &FLOW_SPEED) {
                self.failed = Some(e);
            }
        }
    }
}

/// flow{stem}.vti (.vtr on stretched cells) and the speed on the two `planes` as speed_symmetry_plane{stem}.png and
/// speed_horizontal_plane{stem}.png, in `dir`, on `scale`.
fn write_flow_files(
    dir: &Path,
    stem: &str,
    flow: &Flow,
    planes: &[PlaneField],
    scale: &FieldScale,
) -> Result<()> {
    prepare_dir(dir)?;
    let extension = vtk_extension(flow.grid());
    write_vtk(flow, &dir.join(format!("flow{stem}.{extension}")))?;
    for p in planes {
        let name = match p.plane {
            Plane::Symmetry => "symmetry",
            Plane::Horizontal => "horizontal",
        };
        write_atomic(
            &dir.join(format!("speed_{name}_plane{stem}.png")),
            &field_png(p, scale, ZOOM),
        )?;
    }
    Ok(())
}

/// The flow of a rotor's box (hub at the origin) in `dir`, both pictures on one colour scale from 0 to the
/// highest speed rounded up to 5 m/s; returns that top.
pub fn write_rotor_fields(dir: &Path, flow: &Flow) -> Result<f64> {
    let planes = speed_planes(flow, [0.0; 3]);
    let fastest = planes
        .iter()
        .flat_map(|p| p.speeds.iter())
        .fold(0.0f64, |m, &v| m.max(v));
    let top = (fastest / 5.0).ceil().max(1.0) * 5.0;
    let scale = FieldScale {
        name: "speed",
        unit: "m/s",
        range: (0.0, top),
    };
    write_flow_files(dir, "", flow, &planes, &scale)?;
    Ok(top)
}
