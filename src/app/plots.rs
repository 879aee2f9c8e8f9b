//! Plots of flights shared by the editor, the results, the comparison and the playback. The rule that makes them
//! readable at a glance: a quantity has one colour everywhere (Okabe and Ito's colour-blind-safe palette, shared
//! with the Rerun recording), and the flights in a plot are told apart by line style (the flight of interest
//! solid, the one it is compared with dashed and dimmer); every legend entry names both.

use crate::sim::{Sample, Trajectory};
use egui::Color32;
use egui_plot::{
    GridInput, GridMark, Legend, Line, LineStyle, Plot, PlotPoints, PlotUi, Points, VLine,
    uniform_grid_spacer,
};

/// The palette every view shares (`viz::palette`), as egui colours.
pub mod palette {
    use crate::viz::palette as rgb;
    use egui::Color32;
    const fn of(c: rgb::Rgb) -> Color32 {
        Color32::from_rgb(c[0], c[1], c[2])
    }
    pub const ORANGE: Color32 = of(rgb::ORANGE);
    pub const SKY_BLUE: Color32 = of(rgb::SKY_BLUE);
    pub const BLUISH_GREEN: Color32 = of(rgb::BLUISH_GREEN);
    pub const YELLOW: Color32 = of(rgb::YELLOW);
    pub const BLUE: Color32 = of(rgb::BLUE);
    pub const VERMILLION: Color32 = of(rgb::VERMILLION);
    pub const REDDISH_PURPLE: Color32 = of(rgb::REDDISH_PURPLE);
    pub const GREY: Color32 = of(rgb::GREY);
}

/// Limits, broken constraints and the target: the palette's warning colour.
pub const LIMIT: Color32 = palette::VERMILLION;

/// How a flight is drawn in a plot that shows two: the flight of interest (the optimum, a simulation, the
/// comparison's flight B) solid, the one it is measured against (the start, flight A) dashed and dimmer, and
/// the free-form bound beside an optimum dotted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    Main,
    Reference,
    Bound,
}

impl Role {
    pub fn style(self) -> LineStyle {
        match self {
            Role::Main => LineStyle::Solid,
            Role::Reference => LineStyle::dashed_loose(),
            Role::Bound => LineStyle::dotted_dense(),
        }
    }

    /// The colour of `quantity` for this flight.
    pub fn tint(self, color: Color32) -> Color32 {
        match self {
            Role::Main | Role::Bound => color,
            Role::Reference => color.gamma_multiply(0.75),
        }
    }
}

/// One flight in a plot.
pub struct Series<'a> {
    pub name: &'a str,
    pub trajectory: &'a Trajectory,
    pub role: Role,
}

/// What the horizontal axis of a flight plot is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    Time,
    Distance,
}

/// A quantity of a flight against time or distance, with its name, axis label and colour.
#[derive(Clone, Copy)]
pub struct Quantity {
    pub name: &'static str,
    pub axis: Axis,
    pub y_label: &'static str,
    /// Its unit, the axis label of a plot of several quantities.
    pub unit: &'static str,
    pub color: Color32,
    pub point: fn(&Sample) -> [f64; 2],
}

pub const PATH: Quantity = Quantity {
    name: "z(x)",
    axis: Axis::Distance,
    y_label: "z [m]",
    unit: "m",
    color: palette::SKY_BLUE,
    point: |s| [s.distance(), s.height()],
};
pub const HEIGHT: Quantity = Quantity {
    name: "H(t)",
    axis: Axis::Time,
    y_label: "H [m]",
    unit: "m",
    color: palette::SKY_BLUE,
    point: |s| [s.t, s.height()],
};
pub const ROTOR_SPEED: Quantity = Quantity {
    name: "Ω",
    axis: Axis::Time,
    y_label: "Ω [rpm]",
    unit: "rpm",
    color: palette::BLUISH_GREEN,
    point: |s| [s.t, s.rotor_rpm()],
};
pub const SHAFT_TILT: Quantity = Quantity {
    name: "φ_R",
    axis: Axis::Time,
    y_label: "φ_R [deg]",
    unit: "deg",
    color: palette::ORANGE,
    point: |s| [s.t, s.controls.phi_r.to_degrees()],
};
pub const COLLECTIVE: Quantity = Quantity {
    name: "θ₀",
    axis: Axis::Time,
    y_label: "θ₀ [deg]",
    unit: "deg",
    color: palette::REDDISH_PURPLE,
    point: |s| [s.t, s.controls.theta0.to_degrees()],
};
pub const PROPELLER_PITCH: Quantity = Quantity {
    name: "θ_P",
    axis: Axis::Time,
    y_label: "θ_P [deg]",
    unit: "deg",
    color: palette::YELLOW,
    point: |s| [s.t, s.controls.theta_p.to_degrees()],
};
pub const ROTOR_THRUST: Quantity = Quantity {
    name: "rotor thrust",
    axis: Axis::Time,
    y_label: "[kN]",
    unit: "kN",
    color: palette::SKY_BLUE,
    point: |s| [s.t, 1e-3 * s.rotor.thrust],
};
pub const PROPELLER_THRUST: Quantity = Quantity {
    name: "propeller thrust",
    axis: Axis::Time,
    y_label: "[kN]",
    unit: "kN",
    color: palette::ORANGE,
    point: |s| [s.t, 1e-3 * s.propeller.thrust],
};
pub const GEAR_REACTION: Quantity = Quantity {
    name: "gear reaction",
    axis: Axis::Time,
    y_label: "[kN]",
    unit: "kN",
    color: palette::BLUISH_GREEN,
    point: |s| [s.t, 1e-3 * s.gear_force],
};
/// The colour of the objective history H(X) per iteration.
pub const OBJECTIVE: Color32 = palette::YELLOW;

/// A plot of one or more quantities of one or two flights: what the results, the comparison and the editor show,
/// and what the tests check (no two lines of a figure share a colour and a style).
pub struct Figure<'a> {
    pub id: &'static str,
    pub title: &'static str,
    pub y_label: String,
    pub axis: Axis,
    pub lines: Vec<FlightLine<'a>>,
    /// The target distance, marked on a plot against x.
    pub target_m: Option<f64>,
}

/// One quantity of one flight.
pub struct FlightLine<'a> {
    pub quantity: &'static str,
    pub label: String,
    pub color: Color32,
    pub style: LineStyle,
    pub trajectory: &'a Trajectory,
    pub point: fn(&Sample) -> [f64; 2],
    pub role: Role,
}

impl<'a> Figure<'a> {
    /// `quantities` (sharing an axis and a unit) of every flight; a legend entry says the quantity and the flight.
    pub fn new(
        id: &'static str,
        title: &'static str,
        quantities: &[Quantity],
        flights: &[Series<'a>],
    ) -> Figure<'a> {
        let lines = flights
            .iter()
            .flat_map(|f| {
                quantities.iter().map(move |q| FlightLine {
                    quantity: q.name,
                    label: if quantities.len() == 1 {
                        f.name.to_string()
                    } else {
                        format!("{} ({})", q.name, f.name)
                    },
                    color: f.role.tint(q.color),
                    style: f.role.style(),
                    trajectory: f.trajectory,
                    point: q.point,
                    role: f.role,
                })
            })
            .collect();
        Figure {
            id,
            title,
            y_label: match quantities {
                [one] => one.y_label.to_string(),
                [first, ..] => format!("[{}]", first.unit),
                [] => String::new(),
            },
            axis: quantities.first().map_or(Axis::Time, |q| q.axis),
            lines,
            target_m: None,
        }
    }

    pub fn with_target(mut self, target_m: f64) -> Figure<'a> {
        self.target_m = Some(target_m);
        self
    }

    /// Draws the figure with the playback's time cursor; returns the flight time the user clicked, if any.
    pub fn show(&self, ui: &mut egui::Ui, height: f32, cursor_s: Option<f64>) -> Option<f64> {
        let mut clicked = None;
        ui.vertical(|ui| {
            ui.strong(self.title);
            let x_label = match self.axis {
                Axis::Time => "t [s]",
                Axis::Distance => "x [m]",
            };
            let response = plot(self.id)
                .height(height)
                .x_axis_label(x_label)
                .y_axis_label(self.y_label.as_str())
                .show(ui, |plot| {
                    for l in &self.lines {
                        plot.line(
                            line(l.label.clone(), l.trajectory, l.point)
                                .color(l.color)
                                .style(l.style),
                        );
                    }
                    if let Some(x) = self.target_m {
                        target_line(plot, x);
                    }
                    if let Some(t) = cursor_s {
                        self.cursor(plot, t);
                    }
                    plot.response()
                        .clicked()
                        .then(|| plot.pointer_coordinate())
                        .flatten()
                });
            if let Some(p) = response.inner {
                clicked = self.time_at(p.x);
            }
        });
        clicked
    }

    /// The playback's time on the plot: a vertical line on a plot against time, a dot on each flight's path.
    fn cursor(&self, plot: &mut PlotUi, t: f64) {
        match self.axis {
            Axis::Time => plot.vline(
                VLine::new(format!("t = {t:.2} s"), t)
                    .color(palette::GREY)
                    .width(1.0),
            ),
            Axis::Distance => {
                for l in &self.lines {
                    if let Some(s) = l.trajectory.sample_at(t) {
                        plot.points(
                            Points::new("", vec![(l.point)(s)])
                                .radius(4.0)
                                .color(l.color),
                        );
                    }
                }
            }
        }
    }

    /// The flight time at a clicked abscissa: itself against time; where the main flight reaches x against x.
    fn time_at(&self, x: f64) -> Option<f64> {
        match self.axis {
            Axis::Time => Some(x.max(0.0)),
            Axis::Distance => {
                let main = self.lines.iter().find(|l| l.role == Role::Main)?;
                main.trajectory
                    .samples
                    .iter()
                    .find(|s| s.distance() >= x)
                    .or(main.trajectory.samples.last())
                    .map(|s| s.t)
            }
        }
    }
}

/// A plot with the window's style: grid lines at 1-2-5 steps (egui_plot's default powers of ten leave a 0-6 kN
/// axis with a single label), tick labels with as many decimals as their step needs (so that a 4.0-4.5° axis
/// does not read "4, 4, 4"), a translucent legend.
pub fn plot(id: impl egui::AsIdSalt) -> Plot<'static> {
    Plot::new(id)
        .legend(Legend::default().background_alpha(0.6))
        .x_grid_spacer(uniform_grid_spacer(one_two_five))
        .y_grid_spacer(uniform_grid_spacer(one_two_five))
        .x_axis_formatter(|mark, _| tick_label(mark))
        .y_axis_formatter(|mark, _| tick_label(mark))
}

/// A tick's value with the decimals its step needs: 0.5 needs one, 2 none.
pub fn tick_label(mark: GridMark) -> String {
    let decimals = (-mark.step_size.log10() - 1e-9).ceil().max(0.0) as usize;
    format!("{:.*}", decimals.min(6), mark.value)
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

/// A quantity of a flight as a line. The inner points of a run of equal values are left out: a constant control
/// is then one segment, which egui_plot dashes evenly (it restarts the dash pattern on every segment).
pub fn line(
    name: impl Into<String>,
    t: &Trajectory,
    point: fn(&Sample) -> [f64; 2],
) -> Line<'static> {
    let all: Vec<[f64; 2]> = t.samples.iter().map(point).collect();
    let kept: Vec<[f64; 2]> = all
        .iter()
        .enumerate()
        .filter(|&(i, p)| {
            let same = |j: Option<&[f64; 2]>| j.is_some_and(|q| q[1] == p[1]);
            !(i > 0 && same(all.get(i - 1)) && same(all.get(i + 1)))
        })
        .map(|(_, p)| *p)
        .collect();
    Line::new(name, PlotPoints::from(kept))
}

/// The target distance as a vertical line (on plots against x).
pub fn target_line(plot: &mut PlotUi, target_m: f64) {
    plot.vline(
        VLine::new(format!("target X = {target_m:.0} m"), target_m)
            .color(LIMIT)
            .style(LineStyle::dashed_loose()),
    );
}

/// The height of the plots in a grid of `rows` rows filling the space left.
pub fn row_height(ui: &egui::Ui, rows: usize, below: f32) -> f32 {
    ((ui.available_height() - below) / rows as f32 - 28.0).max(120.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_never_repeat_a_value() {
        let label = |value, step_size| tick_label(GridMark { value, step_size });
        let ticks: Vec<String> = [4.0, 4.5, 5.0].iter().map(|&v| label(v, 0.5)).collect();
        assert_eq!(ticks, ["4.0", "4.5", "5.0"]);
        assert_eq!(label(6.0, 2.0), "6");
        assert_eq!(label(0.02, 0.01), "0.02");
        assert_eq!(label(200.0, 100.0), "200");
    }
}
