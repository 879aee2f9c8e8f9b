//! The faces of the classic preset's rotor box at N cells per radius (the default grid refined or coarsened as a
//! whole, as `cargo bench --bench flow` times it), as JSON: `{"x": [...], "y": [...], "z": [...]}` in metres.
//! `scripts/openfoam_compare.py` gives OpenFOAM this mesh.
//!
//!     cargo run --release --example rotor_box -- 24

use gyrolab::vbm::CoupledFlow;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cells: usize = match std::env::args().nth(1) {
        Some(n) => n
            .parse()
            .map_err(|e| format!("cells per radius {n:?}: {e}"))?,
        None => 16,
    };
    let preset = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/classic.toml");
    let study = gyrolab::load_study(&preset)?;
    let grid = CoupledFlow::grid(&study.aircraft, &study.flow.refined(cells))?;
    let faces = |d: usize| grid.line(d).faces().to_vec();
    let json = serde_json::json!({"x": faces(0), "y": faces(1), "z": faces(2)});
    println!("{json}");
    Ok(())
}
