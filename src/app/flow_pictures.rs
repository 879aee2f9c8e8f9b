//! The flow's planes as pictures in the window.

use crate::flow::{Plane, PlaneField};
use crate::viz::colormap::{FLOW_SPEED, FieldScale, plane_rgb};

/// The flow's planes at each flight time the flow sent them (a flight flown in it).
pub type FlowHistory = Vec<(f64, Vec<PlaneField>)>;

/// The planes shown at flight time `t`: the last sent at or before it, else the first.
pub fn planes_at(history: &[(f64, Vec<PlaneField>)], t: f64) -> Option<&(f64, Vec<PlaneField>)> {
    history
        .iter()
        .rev()
        .find(|(at, _)| *at <= t + 1e-9)
        .or(history.first())
}

/// The flow's planes as textures, made again only when the planes change; clicked, they open large in a window
/// of their own that resizes (and so zooms) them.
#[derive(Default)]
pub struct FlowPictures {
    shown: Vec<PlaneField>,
    textures: Vec<egui::TextureHandle>,
    enlarged: bool,
}

impl FlowPictures {
    /// The pictures of the planes at flight time `t` side by side, as large as fits the width and `height`
    /// [points].
    pub fn ui(&mut self, ui: &mut egui::Ui, planes: &[PlaneField], t: f64, height: f32) {
        if planes.is_empty() {
            return;
        }
        if self.shown != planes {
            self.textures = planes
                .iter()
                .map(|p| {
                    let rgb: Vec<u8> = plane_rgb(p, &FLOW_SPEED).concat();
                    ui.ctx().load_texture(
                        format!("flow {:?}", p.plane),
                        egui::ColorImage::from_rgb([p.width, p.height], &rgb),
                        // Interpolated between the cells, as the flow between them is.
                        egui::TextureOptions::LINEAR,
                    )
                })
                .collect();
            self.shown = planes.to_vec();
        }
        ui.strong(format!(
            "Speed in the flow at t = {t:.1} s, the aircraft in white (click to enlarge)"
        ));
        if pictures(ui, planes, &self.textures, height) {
            self.enlarged = true;
        }
        let mut open = self.enlarged;
        egui::Window::new(format!("Speed in the flow at t = {t:.1} s"))
            .id(egui::Id::unique("flow pictures enlarged"))
            .open(&mut open)
            .resizable(true)
            .default_size([960.0, 640.0])
            .show(ui.ctx(), |ui| {
                let height = ui.available_height().max(200.0);
                pictures(ui, planes, &self.textures, height);
            });
        self.enlarged = open;
    }
}

/// The planes side by side with the aircraft over them, as large as fits the width and `height` [points], and
/// the colour bar; whether one was clicked.
fn pictures(
    ui: &mut egui::Ui,
    planes: &[PlaneField],
    textures: &[egui::TextureHandle],
    height: f32,
) -> bool {
    let cells_across: usize = planes.iter().map(|p| p.width).sum();
    let cells_up = planes.iter().map(|p| p.height).max().unwrap_or(1);
    let zoom = ((ui.available_width() - 12.0) / cells_across as f32)
        .min((height - 56.0) / cells_up as f32)
        .max(1.0);
    let mut clicked = false;
    ui.horizontal(|ui| {
        for (p, texture) in planes.iter().zip(textures) {
            ui.vertical(|ui| {
                ui.label(match p.plane {
                    Plane::Symmetry => "symmetry plane (x right, z up)",
                    Plane::Horizontal => "horizontal plane through the hub (x right, y up)",
                });
                let size = egui::vec2(p.width as f32, p.height as f32) * zoom;
                let response = ui.add(
                    egui::Image::from_texture(egui::load::SizedTexture::new(texture.id(), size))
                        .sense(egui::Sense::click()),
                );
                clicked |= response.clicked();
                let rect = response.rect;
                let painter = ui.painter_at(rect);
                let stroke = egui::Stroke::new(1.5, egui::Color32::WHITE);
                for line in &p.outline {
                    let points = line
                        .iter()
                        .map(|&[x, y]| rect.min + egui::vec2(x as f32, y as f32) * zoom)
                        .collect();
                    painter.add(egui::Shape::line(points, stroke));
                }
            });
        }
    });
    color_bar(ui, &FLOW_SPEED, ui.available_width().min(360.0));
    clicked
}

/// The scale's colours left to right, with its value every quarter of the range and its unit.
fn color_bar(ui: &mut egui::Ui, scale: &FieldScale, width: f32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, 26.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    let strip = egui::Rect::from_min_size(rect.min, egui::vec2(width, 10.0));
    let steps = 64;
    let (lo, hi) = scale.range;
    for k in 0..steps {
        let f = k as f32 / steps as f32;
        let [r, g, b] = scale.bar_color(k, steps);
        let x0 = strip.left() + f * width;
        painter.rect_filled(
            egui::Rect::from_x_y_ranges(x0..=x0 + width / steps as f32 + 0.5, strip.y_range()),
            0.0,
            egui::Color32::from_rgb(r, g, b),
        );
    }
    let font = egui::FontId::proportional(11.0);
    let color = ui.visuals().text_color();
    for q in 0..=4 {
        let f = q as f32 / 4.0;
        let value = lo + (hi - lo) * f64::from(f);
        let text = if q == 4 {
            format!("{value:.0} {}", scale.unit)
        } else {
            format!("{value:.0}")
        };
        let align = match q {
            0 => egui::Align2::LEFT_TOP,
            4 => egui::Align2::RIGHT_TOP,
            _ => egui::Align2::CENTER_TOP,
        };
        painter.text(
            egui::pos2(strip.left() + f * width, strip.bottom() + 2.0),
            align,
            text,
            font.clone(),
            color,
        );
    }
}
