//! Result files: written whole to a temporary name and renamed, so an interrupted run never leaves a
//! half-written result where one was expected.

use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::sim::Trajectory;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Creates the output folder (and parents) and checks that files can be written in it.
pub fn prepare_dir(dir: &Path) -> Result<()> {
    let fail = |e: std::io::Error| {
        Error::in_file(dir, None, format!("output folder cannot be written: {e}"))
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let probe = dir.join(format!(".gyrolab-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(fail)?;
    std::fs::remove_file(&probe).map_err(fail)?;
    Ok(())
}

/// The temporary name a result is written under before it is renamed to `path` (same folder, hidden).
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes `contents` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let fail = |e: std::io::Error| Error::in_file(path, None, format!("cannot write: {e}"));
    std::fs::write(&tmp, contents).map_err(fail)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e)
    })
}

/// Writes a JSON value with a trailing newline.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value).expect("JSON values serialize");
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// The trajectory CSV of the contract, then extra columns.
pub const TRAJECTORY_COLUMNS: &str = "t_s,x_m,z_m,vx_mps,vz_mps,rotor_rpm,phi_r_deg,theta0_deg,theta_p_deg,\
rotor_thrust_n,prop_thrust_n,on_ground,rotor_torque_nm,rotor_h_force_n,flap_a1_deg,flap_b1_deg,\
induced_velocity_mps,gear_force_n,airspeed_mps,prop_power_kw";

pub fn trajectory_csv(traj: &Trajectory) -> String {
    let mut out = String::with_capacity(200 * traj.samples.len());
    out.push_str(TRAJECTORY_COLUMNS);
    out.push('\n');
    for s in &traj.samples {
        let [x, _, vx, vz, _, _] = s.state;
        let c = &s.controls;
        let r = &s.rotor;
        writeln!(
            out,
            "{:.4},{:.4},{:.4},{:.4},{:.4},{:.3},{:.4},{:.4},{:.4},{:.2},{:.2},{},{:.3},{:.3},{:.4},{:.4},{:.4},{:.2},{:.4},{:.3}",
            s.t,
            x,
            s.height(),
            vx,
            vz,
            s.rotor_rpm(),
            c.phi_r.to_degrees(),
            c.theta0.to_degrees(),
            c.theta_p.to_degrees(),
            r.thrust,
            s.propeller.thrust,
            u8::from(s.on_ground()),
            r.torque,
            r.h_force,
            r.flap_a1.to_degrees(),
            r.flap_b1.to_degrees(),
            r.induced_velocity,
            s.gear_force,
            s.airspeed(),
            s.propeller.shaft_power / 1e3,
        )
        .expect("writing to a String cannot fail");
    }
    out
}

/// Writes the flow as VTK XML image data (`.vti`): the cell velocities (averaged from the faces) and the
/// kinematic pressure, in ASCII, through a temporary file.
pub fn write_vti(flow: &Flow, path: &Path) -> Result<()> {
    let g = &flow.grid;
    let [nx, ny, nz] = g.n;
    let mut text = String::new();
    let w = |text: &mut String, s: std::fmt::Arguments| {
        text.write_fmt(s).expect("writing to a String cannot fail")
    };
    w(
        &mut text,
        format_args!(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n\
             <ImageData WholeExtent=\"0 {nx} 0 {ny} 0 {nz}\" Origin=\"{} {} {}\" Spacing=\"{h} {h} {h}\">\n\
             <Piece Extent=\"0 {nx} 0 {ny} 0 {nz}\">\n<CellData Vectors=\"velocity\" Scalars=\"pressure\">\n\
             <DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n",
            g.origin[0],
            g.origin[1],
            g.origin[2],
            h = g.h
        ),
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
        w(&mut text, format_args!("{}\n", flow.p.at(i, j, k) as f32));
    }
    text.push_str("</DataArray>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n");
    write_atomic(path, text.as_bytes())
}
