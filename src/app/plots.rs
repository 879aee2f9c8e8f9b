//! Plots of flights shared by the editor, the results and the comparison: one flight is one line per plot, in
//! its own colour, under its own name.

use crate::sim::{Sample, Trajectory};
use egui::Color32;
use egui_plot::{GridInput, Legend, Line, Plot, PlotPoints, PlotUi, VLine, uniform_grid_spacer};

/// Colours of the flights: the start procedure, the optimized one, a single simulation, the second of a
/// comparison.
pub const START: Color32 = Color32::from_rgb(100, 160, 230);
pub const OPTIMIZED: Color32 = Color32::from_rgb(250, 160, 50);
pub const SIMULATION: Color32 = Color32::from_rgb(120, 200, 120);
pub const LIMIT: Color32 = Color32::from_rgb(230, 80, 80);

/// One flight in a plot.
pub struct Series<'a> {
    pub name: &'a str,
    pub trajectory: &'a Trajectory,
    pub color: Color32,
}

/// A quantity of a flight against time or distance, with its axis names.
#[derive(Clone, Copy)]
pub struct Quantity {
    pub title: &'static str,
    pub x_label: &'static str,
    pub y_label: &'static str,
    pub point: fn(&Sample) -> [f64; 2],
}

pub const PATH: Quantity = Quantity {
    title: "Trajectory z(x)",
    x_label: "x [m]",
    y_label: "z [m]",
    point: |s| [s.distance(), s.height()],
};
pub const HEIGHT: Quantity = Quantity {
    title: "Height H(t)",
    x_label: "t [s]",
    y_label: "H [m]",
    point: |s| [s.t, s.height()],
};
pub const ROTOR_SPEED: Quantity = Quantity {
    title: "Rotor speed Ω(t)",
    x_label: "t [s]",
    y_label: "Ω [rpm]",
    point: |s| [s.t, s.rotor_rpm()],
};
pub const SHAFT_TILT: Quantity = Quantity {
    title: "Rotor shaft tilt φ_R(t)",
    x_label: "t [s]",
    y_label: "φ_R [deg]",
    point: |s| [s.t, s.controls.phi_r.to_degrees()],
};
pub const COLLECTIVE: Quantity = Quantity {
    title: "Blade collective θ₀(t)",
    x_label: "t [s]",
    y_label: "θ₀ [deg]",
    point: |s| [s.t, s.controls.theta0.to_degrees()],
};

/// A named number of a sample.
pub type Reading = (&'static str, fn(&Sample) -> f64);

/// The forces of a flight, each a line.
pub const FORCES: [Reading; 3] = [
    ("rotor thrust", |s| s.rotor.thrust),
    ("propeller thrust", |s| s.propeller.thrust),
    ("gear reaction", |s| s.gear_force),
];

/// A plot with the window's style: grid lines and labels at 1-2-5 steps (egui_plot's default powers of ten
/// leave a 0-6 kN axis with a single label), a translucent legend.
pub fn plot(id: impl egui::AsIdSalt) -> Plot<'static> {
    Plot::new(id)
        .legend(Legend::default().background_alpha(0.6))
        .x_grid_spacer(uniform_grid_spacer(one_two_five))
        .y_grid_spacer(uniform_grid_spacer(one_two_five))
}

/// Three grid steps from the sequence 1, 2, 5, 10, 20, …: the finest at least the smallest step egui_plot can
/// draw, each next one at least four times the one before.
fn one_two_five(input: GridInput) -> [f64; 3] {
    let nice = |x: f64| {
        let decade = 10f64.powf(x.log10().floor());
        [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * decade)
            .find(|&s| s >= x * (1.0 - 1e-9))
            .unwrap_or(10.0 * decade)
    };
    let fine = nice(input.base_step_size);
    let medium = nice(4.0 * fine);
    [fine, medium, nice(4.0 * medium)]
}

pub fn line(
    name: impl Into<String>,
    t: &Trajectory,
    point: fn(&Sample) -> [f64; 2],
) -> Line<'static> {
    let points: PlotPoints = t.samples.iter().map(point).collect();
    Line::new(name, points)
}

/// A titled plot of `quantity` for each flight; `decorate` adds markers (the target distance, limits).
pub fn flight_plot(
    ui: &mut egui::Ui,
    id: &str,
    height: f32,
    quantity: Quantity,
    flights: &[Series],
    decorate: impl FnOnce(&mut PlotUi),
) {
    ui.vertical(|ui| {
        ui.strong(quantity.title);
        plot(id)
            .height(height)
            .x_axis_label(quantity.x_label)
            .y_axis_label(quantity.y_label)
            .show(ui, |plot| {
                for f in flights {
                    plot.line(line(f.name, f.trajectory, quantity.point).color(f.color));
                }
                decorate(plot);
            });
    });
}

/// The target distance as a vertical line (on plots against x).
pub fn target_line(plot: &mut PlotUi, target_m: f64) {
    plot.vline(
        VLine::new(format!("target X = {target_m:.0} m"), target_m)
            .color(LIMIT)
            .style(egui_plot::LineStyle::dashed_loose()),
    );
}

/// The height of the plots in a grid of `rows` rows filling the space left.
pub fn row_height(ui: &egui::Ui, rows: usize, below: f32) -> f32 {
    ((ui.available_height() - below) / rows as f32 - 28.0).max(120.0)
}
