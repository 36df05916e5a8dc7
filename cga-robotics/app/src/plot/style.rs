//! Colours, sizes and the pixel scale shared by every figure.

use super::*;

// ---------------------------------------------------------------------------------------------
// Style
// ---------------------------------------------------------------------------------------------

/// Matplotlib's "tab10" palette.
pub(super) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
pub(super) const REF_COLOR: RGBColor = RGBColor(30, 30, 30);
pub(super) const LINK_COLOR: RGBColor = RGBColor(52, 73, 94);
pub(super) const JOINT_COLOR: RGBColor = RGBColor(243, 156, 18);
pub(super) const TOOL_COLOR: RGBColor = RGBColor(214, 39, 40);
pub(super) const TARGET_COLOR: RGBColor = RGBColor(39, 174, 96);
pub(super) const TRAIL_COLOR: RGBColor = RGBColor(31, 119, 180);
pub(super) const NOTE_COLOR: RGBColor = RGBColor(90, 90, 90);
pub(super) const GRID_BOLD: RGBColor = RGBColor(214, 214, 214);
pub(super) const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);
// 3D pictures.
pub(super) const AXIS3_LABEL: RGBColor = RGBColor(120, 120, 120);
pub(super) const PANEL3: RGBColor = RGBColor(247, 248, 250);
pub(super) const GRID3_BOLD: RGBColor = RGBColor(218, 221, 228);
pub(super) const GRID3_LIGHT: RGBColor = RGBColor(234, 236, 240);
pub(super) const TARGET_SHADOW: RGBColor = RGBColor(208, 226, 214);
pub(super) const ARM_SHADOW: RGBColor = RGBColor(205, 207, 212);
pub(super) const BASE_POST: RGBColor = RGBColor(160, 163, 170);
/// The 3D pictures' neutral colours (kept exact in the GIF palette).
pub(super) const ARM_GREYS: [RGBColor; 7] = [
    AXIS3_LABEL,
    PANEL3,
    GRID3_BOLD,
    GRID3_LIGHT,
    TARGET_SHADOW,
    ARM_SHADOW,
    BASE_POST,
];

pub(super) fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Pixel scale of one rendering: 1 for SVG and GIF, [`SUPERSAMPLE`] for PNG (drawn large, then
/// averaged down).
#[derive(Clone, Copy)]
pub(super) struct Px(pub(super) u32);

impl Px {
    pub(super) fn i(self, v: i32) -> i32 {
        v * self.0 as i32
    }
    pub(super) fn u(self, v: u32) -> u32 {
        v * self.0
    }
    pub(super) fn font(self, size: f64) -> TextStyle<'static> {
        (FONT, size * f64::from(self.0)).into_font().color(&BLACK)
    }
    pub(super) fn stroke(self, c: RGBColor, w: u32) -> ShapeStyle {
        ShapeStyle::from(&c).stroke_width(w * self.0)
    }
}

pub(super) const SUPERSAMPLE: u32 = 2;

/// Time-series figures: width, height per panel, title band.
pub(super) const TS_WIDTH: u32 = 1200;
pub(super) const TS_PANEL_H: u32 = 300;
pub(super) const TS_TITLE_H: u32 = 64;
pub(super) const TS_LEGEND_W: u32 = 150;
/// Most points per drawn curve (min/max decimation above).
pub(super) const MAX_CURVE_POINTS: usize = 2400;
