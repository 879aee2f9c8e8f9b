//! The Results view's rows past the optimum: the bound (Find the bound: an optimization with the BET model, then
//! the free form on so many knots from its optimum) and the trade-off (Draw the front: the optimization, then
//! the Pareto front of H(X) against a safety margin the user picks from its optimum), the latest front drawn
//! below them; a click on a point takes its procedure into the editor.

use super::action::Action;
use super::jobs::Kind;
use super::plots::{self, LIMIT, OBJECTIVE, palette};
use super::results::same_parameters;
use crate::control::free_form::MAX_FREE_KNOTS;
use crate::study::{Limit, MAX_PARETO_POINTS, Pareto, Study};
use egui_plot::{Line, MarkerShape, Points};

/// The free form and the front the next runs compute, and where the latest front's points were drawn.
#[derive(Debug, Clone)]
pub struct BeyondChoice {
    /// The knots of each free-form curve.
    pub knots: usize,
    pub limit: Limit,
    pub points: usize,
    /// Each point of the front on the screen in the last frame, for the pointer to find.
    pub drawn: Vec<egui::Pos2>,
}

impl Default for BeyondChoice {
    fn default() -> Self {
        BeyondChoice {
            knots: 32,
            limit: Limit::RotorFloor,
            points: 10,
            drawn: Vec::new(),
        }
    }
}

pub struct BeyondPanel<'a> {
    pub choice: &'a mut BeyondChoice,
    /// The open study: the limits it can trade, and whether a front's procedures fit its editor.
    pub open: Option<&'a Study>,
    /// The latest front and the study it was drawn in.
    pub front: Option<(&'a Study, &'a Pareto)>,
    pub can_start: bool,
}

impl BeyondPanel<'_> {
    pub fn ui(self, ui: &mut egui::Ui, height: f32) -> Vec<Action> {
        let mut actions = Vec::new();
        ui.horizontal(|ui| {
            ui.strong("Bound:");
            ui.add(
                egui::DragValue::new(&mut self.choice.knots)
                    .range(2..=MAX_FREE_KNOTS)
                    .suffix(" knots"),
            );
            if ui
                .add_enabled(self.can_start, egui::Button::new("Find the bound"))
                .on_hover_text(
                    "optimize with the BET model, then φ_R(t) and θ₀(t) free between the knots from the \
                     optimum, under the same limits: what any procedure could reach (as optimize --procedure \
                     free)",
                )
                .clicked()
            {
                actions.push(Action::Run(Kind::FreeForm(self.choice.knots)));
            }
            ui.separator();
            ui.strong("Trade-off:");
            let label = ui.label("H(X) against");
            let limits = self.open.map_or_else(Vec::new, Study::tradable_limits);
            if !limits.is_empty() && !limits.contains(&self.choice.limit) {
                self.choice.limit = limits[0];
            }
            egui::ComboBox::from_id_salt(label.id)
                .selected_text(self.choice.limit.key().replace('_', " "))
                .show_ui(ui, |ui| {
                    for l in limits {
                        ui.selectable_value(&mut self.choice.limit, l, l.key().replace('_', " "))
                            .on_hover_text(l.describe());
                    }
                })
                .response
                .labelled_by(label.id);
            ui.add(
                egui::DragValue::new(&mut self.choice.points)
                    .range(2..=MAX_PARETO_POINTS)
                    .suffix(" points"),
            );
            if ui
                .add_enabled(self.can_start, egui::Button::new("Draw the front"))
                .on_hover_text(
                    "optimize with the BET model, then the most H(X) at each margin from the optimum to the \
                     safest procedure found (as optimize --pareto)",
                )
                .clicked()
            {
                actions.push(Action::Run(Kind::Front(
                    self.choice.limit,
                    self.choice.points,
                )));
            }
        });
        let Some((study, front)) = self.front else {
            self.choice.drawn.clear();
            return actions;
        };
        let fits = self.open.is_some_and(|o| same_parameters(o, study));
        let limit = front.limit;
        let x_label = match front.ground_run_reference_m {
            Some(run) => format!("ground run saved on the optimum's {run:.1} m [m]"),
            None => format!(
                "{} margin [{}]",
                limit.key().replace('_', " "),
                limit.unit()
            ),
        };
        ui.label(format!(
            "The most H({:.0} m) found at each {} margin{}.{}",
            study.setup.target_distance_m,
            limit.key().replace('_', " "),
            if front.points.iter().any(|p| p.dominated) {
                "; grey: beaten by another point (a local optimum)"
            } else {
                ""
            },
            if fits {
                " Click a point to take its procedure into the editor."
            } else {
                ""
            }
        ));
        let at = |k: usize| {
            let p = &front.points[k];
            [p.margin, p.evaluation.objective_m]
        };
        let all: Vec<[f64; 2]> = (0..front.points.len()).map(at).collect();
        let response = plots::plot("pareto front")
            .height(height)
            .x_axis_label(x_label)
            .y_axis_label("H(X) [m]")
            .show(ui, |plot| {
                plot.line(Line::new("front", all.clone()).color(OBJECTIVE));
                let kinds = [
                    ("point", palette::ORANGE, MarkerShape::Circle),
                    ("beaten", palette::GREY, MarkerShape::Circle),
                    ("breaks a limit", LIMIT, MarkerShape::Cross),
                ];
                for (k, (name, colour, shape)) in kinds.into_iter().enumerate() {
                    let of_kind: Vec<[f64; 2]> = (0..front.points.len())
                        .filter(|&i| {
                            let p = &front.points[i];
                            let kind = if !p.evaluation.safe() {
                                2
                            } else {
                                usize::from(p.dominated)
                            };
                            kind == k
                        })
                        .map(at)
                        .collect();
                    if !of_kind.is_empty() {
                        plot.points(
                            Points::new(name, of_kind)
                                .radius(5.0)
                                .shape(shape)
                                .color(colour),
                        );
                    }
                }
                let drawn: Vec<egui::Pos2> = all
                    .iter()
                    .map(|&p| plot.transform().position_from_point(&p.into()))
                    .collect();
                let clicked = plot
                    .response()
                    .clicked()
                    .then(|| plot.response().interact_pointer_pos())
                    .flatten();
                (clicked, drawn)
            });
        let (clicked, drawn) = response.inner;
        let picked = clicked.and_then(|pos| nearest(&drawn, pos));
        self.choice.drawn = drawn;
        if fits && let Some(k) = picked {
            actions.push(Action::UseParameters(
                front.points[k].evaluation.params.clone(),
            ));
        }
        actions
    }
}

/// The index of the point drawn nearest `pos`, within 12 points of it.
fn nearest(drawn: &[egui::Pos2], pos: egui::Pos2) -> Option<usize> {
    drawn
        .iter()
        .map(|p| p.distance(pos))
        .enumerate()
        .filter(|(_, d)| *d <= 12.0)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k)
}
