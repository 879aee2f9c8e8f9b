//! The procedure editor: φ_R(t), θ₀(t) and θ_P(t) with handles bound to the design parameters, the parameters'
//! boxes, the limits and the rate limits drawn, violated constraints shown on the curve they concern, numeric
//! fields in step with the handles, and the preview flight.

use super::document::Document;
use super::jobs::FreeForm;
use super::plots::{self, COLLECTIVE, LIMIT, PATH, PROPELLER_PITCH, SHAFT_TILT};
use super::preview::Preview;
use crate::control::{Curve, Handle, Procedure};
use crate::optim::LinearConstraint;
use crate::study::Study;
use egui::{Color32, CursorIcon, DragValue, PointerButton};
use egui_plot::{
    HLine, Line, LineStyle, PlotPoint, PlotPoints, PlotTransform, Points, Polygon, Text,
};

/// How close to a handle the pointer grabs it [points].
const GRAB_RADIUS: f32 = 12.0;
/// Handles and fields move the parameters in steps of this (0.01 s, 0.01 deg): readable presets.
const RESOLUTION: f64 = 0.01;

const HANDLE: Color32 = Color32::from_rgb(240, 240, 240);
const BOX: Color32 = Color32::from_rgba_premultiplied(40, 60, 90, 60);

/// The handle under the pointer and the one being dragged, kept between frames: the plot's panning has to be
/// switched off before the frame in which a drag starts.
#[derive(Default)]
pub struct Editor {
    hot: Option<(Curve, usize)>,
    grab: Option<(Curve, usize)>,
    /// Where the last frame drew each curve (for tests that drag like a user).
    pub transforms: Vec<(Curve, PlotTransform)>,
}

impl Editor {
    /// Draws the editor, with the curves of the latest free-form `bound` of the same study dotted beside the
    /// draft's; returns whether the draft changed.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        doc: &mut Document,
        preview: &Preview,
        bound: Option<&FreeForm>,
    ) -> bool {
        let before = doc.draft.params.clone();
        egui::Panel::left("parameters")
            .resizable(false)
            .default_size(250.0)
            .show(ui, |ui| parameter_fields(ui, doc, preview));
        let h = plots::row_height(ui, 4, 0.0);
        self.transforms.clear();
        let bound = bound.map(|b| {
            let e = &b.optimization.optimized;
            (b.study.procedure(&e.params), e.objective_m)
        });
        self.curve_plot(ui, doc, Curve::PhiR, h, bound.as_ref());
        self.curve_plot(ui, doc, Curve::Theta0, h, bound.as_ref());
        propeller_plot(ui, doc, h);
        preview_plot(ui, doc, preview, h);
        doc.draft.params != before
    }

    /// One curve's plot; `bound` is the free-form optimum's procedure and its H(X).
    fn curve_plot(
        &mut self,
        ui: &mut egui::Ui,
        doc: &mut Document,
        curve: Curve,
        height: f32,
        bound: Option<&(Procedure, f64)>,
    ) {
        let study = doc.loaded();
        let takeoff = study.takeoff;
        let values = doc.draft.params.clone();
        let view = ViewOf::new(study, curve);
        let handles: Vec<(usize, Handle)> = takeoff
            .handles(&values)
            .into_iter()
            .enumerate()
            .filter(|(_, h)| h.curve == curve)
            .collect();
        let at = |h: &Handle| {
            [
                h.time(&values).unwrap_or(0.5 * view.t_end),
                h.value(&values),
            ]
        };
        let positions: Vec<[f64; 2]> = handles.iter().map(|(_, h)| at(h)).collect();
        let procedure = study.procedure(&values);
        let broken = broken_constraints(study, curve, &values);
        let mine = |s: Option<(Curve, usize)>| s.filter(|(c, _)| *c == curve).map(|(_, k)| k);
        let (hot, grab) = (mine(self.hot), mine(self.grab));
        let lock = hot.is_some() || grab.is_some();

        ui.strong(match curve {
            Curve::PhiR => "Rotor shaft tilt φ_R(t)",
            Curve::Theta0 => "Blade collective θ₀(t)",
        });
        let response = plots::plot(("curve", curve))
            .height(height)
            .default_x_bounds(0.0, view.t_end)
            .default_y_bounds(view.y_range.0, view.y_range.1)
            .allow_drag(!lock)
            .allow_zoom(false)
            .allow_scroll(false)
            .allow_double_click_reset(!lock)
            .x_axis_label("t [s]")
            .y_axis_label(view.y_label)
            .show(ui, |plot| {
                for (k, h) in &handles {
                    plot.polygon(box_of(study, h, at(h)).id(("box", *k)));
                }
                plot.hline(
                    HLine::new(
                        format!("{} {:.1}°", view.limit_name, view.limit),
                        view.limit,
                    )
                    .color(LIMIT)
                    .style(LineStyle::dashed_loose()),
                );
                for (_, h) in handles.iter().filter(|(_, h)| h.ends_ramp) {
                    rate_limit_lines(plot, &procedure, h, view.rate, view.rate_name, view.y_range);
                }
                let own = match curve {
                    Curve::PhiR => SHAFT_TILT.color,
                    Curve::Theta0 => COLLECTIVE.color,
                };
                let color = if broken.is_empty() { own } else { LIMIT };
                if let Some((free, h)) = bound {
                    plot.line(
                        curve_line(free, curve, view.t_end)
                            .name(format!("free-form bound, {h:.2} m at X"))
                            .color(own)
                            .style(LineStyle::dotted_dense())
                            .allow_hover(false),
                    );
                }
                plot.line(
                    curve_line(&procedure, curve, view.t_end)
                        .color(color)
                        .width(2.0),
                );
                plot.points(
                    Points::new("", positions.clone())
                        .radius(6.0)
                        .filled(true)
                        .color(HANDLE)
                        .id("handles"),
                );
                if let Some(i) = grab
                    .or(hot)
                    .and_then(|k| handles.iter().position(|(j, _)| *j == k))
                {
                    plot.points(
                        Points::new("", vec![positions[i]])
                            .radius(10.0)
                            .filled(false)
                            .color(HANDLE),
                    );
                }
                if let Some(i) = handles.iter().rposition(|(_, h)| h.value_param.is_some()) {
                    for (n, (name, excess)) in broken.iter().enumerate() {
                        let p = PlotPoint::new(
                            positions[i][0],
                            positions[i][1] - (n as f64 + 1.0) * view.line_height(),
                        );
                        plot.text(Text::new("", p, format!("{name}: +{excess:.2}")).color(LIMIT));
                    }
                }
                let near = |p: egui::Pos2| {
                    positions.iter().position(|q| {
                        plot.screen_from_plot(PlotPoint::new(q[0], q[1]))
                            .distance(p)
                            <= GRAB_RADIUS
                    })
                };
                let (latest, origin) = plot
                    .ctx()
                    .input(|i| (i.pointer.latest_pos(), i.pointer.press_origin()));
                let r = plot.response();
                let hot = if r.hovered() {
                    latest.and_then(near)
                } else {
                    None
                };
                let mut grab = grab.and_then(|k| handles.iter().position(|(j, _)| *j == k));
                if r.drag_started_by(PointerButton::Primary) {
                    grab = origin.and_then(near);
                }
                let target = match (grab, r.dragged_by(PointerButton::Primary), latest) {
                    (Some(i), true, Some(p)) => Some((i, plot.plot_from_screen(p))),
                    _ => None,
                };
                if r.drag_stopped() {
                    grab = None;
                }
                (hot, grab, target)
            });
        self.transforms.push((curve, response.transform));
        let (hot, grab, target) = response.inner;
        let global = |i: Option<usize>| i.map(|i| (curve, handles[i].0));
        if hot.is_some() || mine(self.hot).is_some() {
            self.hot = global(hot);
        }
        if grab.is_some() || mine(self.grab).is_some() {
            self.grab = global(grab);
        }
        if grab.is_some() {
            ui.ctx().set_cursor_icon(CursorIcon::Grabbing);
        } else if hot.is_some() {
            ui.ctx().set_cursor_icon(CursorIcon::Grab);
        }
        if let Some((i, p)) = target {
            let h = &handles[i].1;
            let (t, v) = clamp_to_box(doc.loaded(), h, p.x, p.y);
            h.move_to(&mut doc.draft.params, snap(t), snap(v));
        }
    }
}

/// The scale and limits of one curve's plot, fixed for a study (the axes never move under a dragged handle).
struct ViewOf {
    t_end: f64,
    y_range: (f64, f64),
    y_label: &'static str,
    limit: f64,
    limit_name: &'static str,
    rate: f64,
    rate_name: &'static str,
}

impl ViewOf {
    fn new(study: &Study, curve: Curve) -> ViewOf {
        let takeoff = study.takeoff;
        let highest: Vec<f64> = study.parameters.iter().map(|p| p.max).collect();
        let last_kink = takeoff
            .handles(&highest)
            .iter()
            .filter_map(|h| h.time(&highest))
            .fold(0.0, f64::max);
        let (limit, limit_name, rate, rate_name, y_label) = match curve {
            Curve::PhiR => (
                study.limits.phi_r_max_deg,
                "φ_R max",
                study.limits.phi_r_rate_deg_s,
                "λ₁",
                "φ_R [deg]",
            ),
            Curve::Theta0 => (
                study.limits.theta0_max_deg,
                "θ₀ max",
                study.limits.theta0_rate_deg_s,
                "λ₂",
                "θ₀ [deg]",
            ),
        };
        let (lo, hi) = study
            .parameters
            .iter()
            .enumerate()
            .filter(|(i, p)| p.name.starts_with('F') && takeoff.shapes(curve, *i))
            .fold((0.0f64.min(limit), limit), |(lo, hi), (_, p)| {
                (lo.min(p.min), hi.max(p.max))
            });
        let pad = 0.08 * (hi - lo);
        ViewOf {
            t_end: (1.15 * last_kink).max(10.0),
            y_range: (lo - pad, hi + pad),
            y_label,
            limit,
            limit_name,
            rate,
            rate_name,
        }
    }

    /// The height of a line of text on the plot, in plot units.
    fn line_height(&self) -> f64 {
        0.07 * (self.y_range.1 - self.y_range.0)
    }
}

/// The constraints broken by `values` that involve the parameters shaping `curve`, with their excess.
fn broken_constraints(study: &Study, curve: Curve, values: &[f64]) -> Vec<(String, f64)> {
    study
        .problem()
        .rows()
        .iter()
        .filter(|c| concerns(study, c, curve))
        .filter_map(|c| {
            let excess = c.slack(values);
            (excess > 1e-9).then(|| (c.name.clone(), excess))
        })
        .collect()
}

fn concerns(study: &Study, c: &LinearConstraint, curve: Curve) -> bool {
    c.coefficients
        .iter()
        .enumerate()
        .any(|(i, &a)| a != 0.0 && study.takeoff.shapes(curve, i))
}

/// The rectangle a handle may move in: its parameters' boxes.
fn box_of(study: &Study, h: &Handle, at: [f64; 2]) -> Polygon<'static> {
    let p = &study.parameters;
    let (t0, t1) = h.time_param.map_or((at[0] - 0.2, at[0] + 0.2), |i| {
        (h.offset + p[i].min, h.offset + p[i].max)
    });
    let (v0, v1) = h
        .value_param
        .map_or((at[1] - 0.2, at[1] + 0.2), |j| (p[j].min, p[j].max));
    // Unnamed, so that it stays out of the legend; the fields' hover text names the boxes.
    Polygon::new("", vec![[t0, v0], [t1, v0], [t1, v1], [t0, v1]])
        .fill_color(BOX)
        .stroke(egui::Stroke::NONE)
        .allow_hover(false)
}

/// The steepest ramps the rate limit allows from the start of the ramp that `h` ends, up and down.
fn rate_limit_lines(
    plot: &mut egui_plot::PlotUi,
    procedure: &Procedure,
    h: &Handle,
    rate: f64,
    name: &str,
    y_range: (f64, f64),
) {
    let t0 = h.offset;
    let v0 = curve_value(procedure, h.curve, t0);
    let span = (y_range.1 - y_range.0) / rate;
    for sign in [1.0, -1.0] {
        plot.line(
            Line::new(
                format!("rate limit {name} = {rate:.0}°/s"),
                vec![[t0, v0], [t0 + span, v0 + sign * rate * span]],
            )
            .color(LIMIT.gamma_multiply(0.7))
            .style(LineStyle::dashed_dense())
            .allow_hover(false),
        );
    }
}

fn curve_value(procedure: &Procedure, curve: Curve, t: f64) -> f64 {
    let c = procedure.controls(t);
    match curve {
        Curve::PhiR => c.phi_r,
        Curve::Theta0 => c.theta0,
    }
    .to_degrees()
}

/// The curve, sampled finely and exactly at its kinks.
fn curve_line(procedure: &Procedure, curve: Curve, t_end: f64) -> Line<'static> {
    let mut times: Vec<f64> = (0..=200).map(|i| t_end * i as f64 / 200.0).collect();
    times.extend(
        procedure
            .kinks()
            .into_iter()
            .filter(|t| (0.0..=t_end).contains(t)),
    );
    times.sort_by(f64::total_cmp);
    let points: PlotPoints = times
        .iter()
        .map(|&t| [t, curve_value(procedure, curve, t)])
        .collect();
    Line::new(
        match curve {
            Curve::PhiR => "φ_R",
            Curve::Theta0 => "θ₀",
        },
        points,
    )
}

/// A drag target kept inside the handle's box.
fn clamp_to_box(study: &Study, h: &Handle, t: f64, v: f64) -> (f64, f64) {
    let p = &study.parameters;
    let t = h
        .time_param
        .map_or(t, |i| t.clamp(h.offset + p[i].min, h.offset + p[i].max));
    let v = h.value_param.map_or(v, |j| v.clamp(p[j].min, p[j].max));
    (t, v)
}

fn snap(x: f64) -> f64 {
    (x / RESOLUTION).round() * RESOLUTION
}

/// The numeric fields of the parameters, the broken constraints and the preview's numbers.
fn parameter_fields(ui: &mut egui::Ui, doc: &mut Document, preview: &Preview) {
    ui.heading("Design parameters");
    let (study, draft) = doc.loaded_and_draft();
    egui::Grid::new("parameter fields")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            for (i, p) in study.parameters.iter().enumerate() {
                let unit = crate::control::Takeoff::unit(&p.name);
                ui.label(&p.name)
                    .on_hover_text(study.takeoff.describe(&p.name));
                ui.add(
                    DragValue::new(&mut draft.params[i])
                        .range(p.min..=p.max)
                        .speed(0.02)
                        .fixed_decimals(2)
                        .prefix(format!("{} = ", p.name))
                        .suffix(if unit == "s" { " s" } else { "°" }),
                )
                .on_hover_text(format!(
                    "{} ({} to {} {unit})",
                    study.takeoff.describe(&p.name),
                    p.min,
                    p.max
                ));
                ui.end_row();
            }
        });
    ui.separator();
    let broken = study.problem().violations(&draft.params);
    if broken.is_empty() {
        ui.label("All constraints hold.");
    } else {
        for (name, excess) in broken {
            ui.colored_label(LIMIT, format!("violated: {name} by {excess:.3}"));
        }
    }
    ui.separator();
    ui.strong("Preview (BET)");
    let Some(flown) = &preview.latest else {
        ui.label("…");
        return;
    };
    match &flown.result {
        Err(e) => {
            ui.colored_label(LIMIT, e);
        }
        Ok(e) => {
            let target = study.setup.target_distance_m;
            ui.label(format!("H({target:.0} m) = {:.3} m", e.objective_m));
            ui.label(match e.trajectory.liftoff {
                Some(c) => format!("liftoff at {:.1} s, {:.0} m", c.t, c.x),
                None => "no liftoff".into(),
            });
            let so_far = if flown.whole { "" } else { " to X" };
            ui.label(format!(
                "rotor {:.0}–{:.0} rpm{so_far}",
                e.trajectory.min_rotor_rpm(),
                e.trajectory.max_rotor_rpm()
            ));
            if flown.whole {
                super::widgets::safety_lines(ui, &e.margins, None);
            } else {
                // A line a limit, as the whole flight's will be, so that nothing moves when it arrives.
                for limit in study.safety_limits().in_force() {
                    ui.weak(format!(
                        "{}: flying on to the horizon…",
                        limit.key().replace('_', " ")
                    ));
                }
            }
        }
    }
    let ms = |l: std::time::Duration| l.as_secs_f64() * 1e3;
    match (
        preview.latency,
        preview.whole_latency.filter(|_| flown.whole),
    ) {
        (Some(shown), Some(whole)) => ui.weak(format!(
            "H(X) shown {:.0} ms after the edit, the whole flight {:.0} ms",
            ms(shown),
            ms(whole)
        )),
        (Some(shown), None) => ui.weak(format!("H(X) shown {:.0} ms after the edit", ms(shown))),
        _ => ui.weak(""),
    };
}

/// θ_P(t): the propeller-pitch schedule of the preset (not a design parameter).
fn propeller_plot(ui: &mut egui::Ui, doc: &Document, height: f32) {
    let study = doc.loaded();
    let procedure = study.procedure(&doc.draft.params);
    let t_end = ViewOf::new(study, Curve::PhiR).t_end;
    ui.strong("Propeller pitch θ_P(t) (from the preset)");
    plots::plot("propeller pitch")
        .height(height)
        .default_x_bounds(0.0, t_end)
        .include_y(0.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("t [s]")
        .y_axis_label("θ_P [deg]")
        .show(ui, |plot| {
            let points: PlotPoints = (0..=200)
                .map(|i| {
                    let t = t_end * i as f64 / 200.0;
                    [t, procedure.controls(t).theta_p.to_degrees()]
                })
                .collect();
            plot.line(Line::new("θ_P", points).color(PROPELLER_PITCH.color));
        });
}

/// The preview flight's path, with the target distance.
fn preview_plot(ui: &mut egui::Ui, doc: &Document, preview: &Preview, height: f32) {
    let target = doc.draft.target_distance_m;
    let flight = preview.latest.as_ref().and_then(|f| f.result.as_ref().ok());
    ui.strong("Preview: trajectory z(x)");
    plots::plot("preview path")
        .height(height)
        .x_axis_label("x [m]")
        .y_axis_label(PATH.y_label)
        .show(ui, |plot| {
            plots::target_line(plot, target);
            if let Some(e) = flight {
                plot.line(plots::line("preview", &e.trajectory, PATH.point).color(PATH.color));
                plot.points(
                    Points::new(
                        format!("H(X) = {:.2} m", e.objective_m),
                        vec![[target, e.objective_m]],
                    )
                    .radius(5.0)
                    .color(LIMIT),
                );
            }
        });
}
