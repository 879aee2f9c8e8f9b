//! The score card after a flight: H at X, the ground run, the liftoff speed and every safety limit's worst
//! margin, the ghost's beside them; what to do next.

use crate::app::plots::palette;
use crate::study::trainer::Score;
use egui::RichText;

/// What the student asks of the card.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Next {
    FlyAgain,
    SavePilot,
    FitProcedure,
}

fn metres(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.2} m"))
}

/// The card for the student's `me` and the ghost's `ghost`; `kept`: whether the flight joined the session's.
pub fn card(ui: &mut egui::Ui, me: &Score, ghost: Option<&Score>, kept: bool) -> Option<Next> {
    let verdict = match (&me.failure, me.height_at_target_m, me.safe()) {
        (Some(why), _, _) => (format!("The flight ended: {why}"), palette::VERMILLION),
        (None, None, _) => (
            format!("Short of X: {:.0} m flown", me.distance_m),
            palette::VERMILLION,
        ),
        (None, Some(h), true) => (
            format!("Past X at {h:.2} m, every limit held"),
            palette::BLUISH_GREEN,
        ),
        (None, Some(h), false) => (
            format!("Past X at {h:.2} m, but a limit was broken"),
            palette::ORANGE,
        ),
    };
    ui.heading(RichText::new(verdict.0).color(verdict.1));
    egui::Grid::new("score card")
        .striped(true)
        .num_columns(3)
        .show(ui, |ui| {
            ui.strong("");
            ui.strong("you");
            ui.strong("ghost");
            ui.end_row();
            let row = |ui: &mut egui::Ui, name: &str, mine: String, theirs: Option<String>| {
                ui.label(name);
                ui.monospace(mine);
                ui.monospace(theirs.unwrap_or_else(|| "—".into()));
                ui.end_row();
            };
            row(
                ui,
                "H at X",
                metres(me.height_at_target_m),
                ghost.map(|g| metres(g.height_at_target_m)),
            );
            row(
                ui,
                "ground run",
                metres(me.ground_run_m),
                ghost.map(|g| metres(g.ground_run_m)),
            );
            let speed = |v: Option<f64>| v.map_or("—".into(), |v| format!("{v:.1} m/s"));
            row(
                ui,
                "liftoff airspeed",
                speed(me.liftoff_airspeed_mps),
                ghost.map(|g| speed(g.liftoff_airspeed_mps)),
            );
            for m in &me.margins {
                let theirs = ghost.and_then(|g| g.margins.iter().find(|o| o.limit == m.limit));
                let shown = |m: &crate::study::Margin| {
                    let unit = m.limit.unit();
                    format!("{:+.2} {unit}", m.margin)
                };
                ui.label(m.limit.describe());
                let color = if m.holds() {
                    palette::BLUISH_GREEN
                } else {
                    palette::VERMILLION
                };
                ui.label(RichText::new(shown(m)).monospace().color(color));
                ui.monospace(theirs.map_or("—".into(), shown));
                ui.end_row();
            }
        });
    ui.weak("margins: how far inside each limit the worst moment stayed (negative: broken)");
    if kept {
        ui.weak("the flight is in the session: Playback, Results and Compare show it");
    } else if me.height_at_target_m.is_none() {
        ui.weak("short of X, the flight is not kept in the session");
    }
    let mut next = None;
    ui.horizontal(|ui| {
        if ui.button("Fly again").on_hover_text("R").clicked() {
            next = Some(Next::FlyAgain);
        }
        if ui.button("Save pilot.csv…").clicked() {
            next = Some(Next::SavePilot);
        }
        if ui
            .button("Fit a procedure to this flight")
            .on_hover_text("the paper-form procedure closest to what you flew, into the editor")
            .clicked()
        {
            next = Some(Next::FitProcedure);
        }
    });
    next
}
