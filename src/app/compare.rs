//! The comparison of two flights of the session, side by side as the paper's Figures 7-10: the procedures, the
//! paths, the heights, the rotor speed and a table of their numbers.

use super::plots::{self, COLLECTIVE, Figure, HEIGHT, PATH, ROTOR_SPEED, Role, SHAFT_TILT, Series};
use super::results::{Flight, Results, flight_rows};

impl Results {
    /// Two flights side by side, as the paper's figures: the procedures, the paths, the heights, the rotor;
    /// `cursor_s` is the playback's time. Returns the flight time the user clicked on a plot.
    pub fn compare_ui(&mut self, ui: &mut egui::Ui, cursor_s: f64) -> Option<f64> {
        if self.flights.is_empty() {
            ui.label("Flights appear here as you run them; pick two to compare.");
            return None;
        }
        let last = self.flights.len() - 1;
        let (mut a, mut b) = (self.compare.0.min(last), self.compare.1.min(last));
        ui.horizontal(|ui| {
            for (label, pick) in [("Flight A", &mut a), ("Flight B", &mut b)] {
                let label = ui.label(label);
                egui::ComboBox::from_id_salt(label.id)
                    .selected_text(&self.flights[*pick].name)
                    .show_ui(ui, |ui| {
                        for (i, f) in self.flights.iter().enumerate() {
                            ui.selectable_value(pick, i, &f.name);
                        }
                    })
                    .response
                    .labelled_by(label.id);
            }
            ui.weak("A dashed, B solid");
        });
        self.compare = (a, b);
        let (fa, fb) = (&self.flights[a], &self.flights[b]);
        let figures = comparison_figures(fa, fb);
        let h = plots::row_height(ui, 3, 120.0);
        let mut clicked = None;
        ui.columns(2, |cols| {
            for (k, figure) in figures.iter().enumerate() {
                clicked = clicked.or(figure.show(&mut cols[k % 2], h, Some(cursor_s)));
            }
            cols[1].vertical(|ui| comparison_table(ui, fa, fb));
        });
        clicked
    }
}

/// The comparison's plots, in reading order (left column, right column): flight A is the reference (dashed),
/// B the flight of interest (solid).
pub fn comparison_figures<'a>(a: &'a Flight, b: &'a Flight) -> Vec<Figure<'a>> {
    let flights = [
        Series {
            name: &a.name,
            trajectory: &a.evaluation.trajectory,
            role: Role::Reference,
        },
        Series {
            name: &b.name,
            trajectory: &b.evaluation.trajectory,
            role: Role::Main,
        },
    ];
    let target = b.study.setup.target_distance_m;
    vec![
        Figure::new(
            "compare tilt",
            "Rotor shaft tilt φ_R(t)",
            &[SHAFT_TILT],
            &flights,
        ),
        Figure::new(
            "compare collective",
            "Blade collective θ₀(t)",
            &[COLLECTIVE],
            &flights,
        ),
        Figure::new("compare path", "Trajectory z(x)", &[PATH], &flights).with_target(target),
        Figure::new("compare height", "Height H(t)", &[HEIGHT], &flights),
        Figure::new(
            "compare rotor",
            "Rotor speed Ω(t)",
            &[ROTOR_SPEED],
            &flights,
        ),
    ]
}

fn comparison_table(ui: &mut egui::Ui, a: &Flight, b: &Flight) {
    ui.strong("Comparison");
    egui::Grid::new("comparison table")
        .striped(true)
        .show(ui, |ui| {
            ui.label("");
            ui.strong(&a.name);
            ui.strong(&b.name);
            ui.end_row();
            let names: Vec<&str> = a.study.parameters.iter().map(|p| p.name.as_str()).collect();
            let same = names.iter().eq(b.study.parameters.iter().map(|p| &p.name));
            if same {
                for (i, n) in names.iter().enumerate() {
                    ui.label(*n);
                    ui.label(format!("{:.3}", a.evaluation.params[i]));
                    ui.label(format!("{:.3}", b.evaluation.params[i]));
                    ui.end_row();
                }
            }
            flight_rows(ui, &b.study, &[&a.evaluation, &b.evaluation]);
        });
}
