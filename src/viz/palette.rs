//! Okabe and Ito's colour-blind-safe palette (*Color Universal Design*, 2008), as RGB: the colours every plot of
//! the window and every series of the recording give a quantity, so that a quantity reads the same everywhere.
//! The palette's black is a light grey here, for dark backgrounds.

pub type Rgb = [u8; 3];

pub const ORANGE: Rgb = [230, 159, 0];
pub const SKY_BLUE: Rgb = [86, 180, 233];
pub const BLUISH_GREEN: Rgb = [0, 158, 115];
pub const YELLOW: Rgb = [240, 228, 66];
pub const BLUE: Rgb = [0, 114, 178];
pub const VERMILLION: Rgb = [213, 94, 0];
pub const REDDISH_PURPLE: Rgb = [204, 121, 167];
pub const GREY: Rgb = [200, 200, 200];

/// `color` scaled towards black by `f` (1: itself), to tell flights apart within one quantity's colour.
pub fn shade(color: Rgb, f: f64) -> Rgb {
    color.map(|c| (f64::from(c) * f).round() as u8)
}
