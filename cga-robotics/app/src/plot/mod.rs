//! Figures of a finished run: the paper's Fig. 1 (a, b, c) and Fig. 2, the joint torques and an
//! animated GIF of the arm.
//!
//! [`write_figures`] writes, into one directory, a PNG and an SVG of each figure
//!
//! * `fig1a_position`: tool point x, y, z (cm) against the reference, three stacked panels;
//! * `fig1b_orientation`: the three components of the tool-line direction against the reference;
//! * `fig1c_errors`: position error (cm) and orientation error (degrees), log scale;
//! * `torques`: the joint torques (N·m), whole run and, for runs longer than 4 s, from 2 s on;
//! * `fig2_snapshots`: six 3D snapshots of the arm at evenly spaced times, with the target path;
//!
//! and `arm.gif`, the arm following the target (480×360, at most 120 frames, 25 frames/s).
//!
//! Text is drawn with the bundled DejaVu Sans (`assets/DejaVuSans.ttf`), never a system font.
//! PNGs are drawn at twice their size and averaged down (anti-aliased lines); long series are
//! thinned to a few thousand points per curve with a min/max-preserving decimation, so peaks and
//! chattering envelopes survive and the SVGs stay small.

use std::fs;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ab_glyph::{Font as _, FontRef, ScaleFont as _};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

use cga_robotics::record::{RecordError, RunRecord};

mod animation;
mod arm;
mod series;
mod style;
mod text;

use animation::*;
use arm::*;
use series::*;
use style::*;
use text::*;

/// The bundled font (DejaVu Sans; licence in `assets/DejaVuSans-LICENSE.txt`).
pub(crate) static FONT_TTF: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
pub(crate) const FONT: &str = "sans-serif";

/// Errors of [`write_figures`]. Every variant that concerns a file names the file.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The record has no sample.
    #[error("cannot plot an empty run record")]
    Empty,
    /// The record is inconsistent (vectors of different lengths).
    #[error(transparent)]
    Record(#[from] RecordError),
    /// The output directory could not be created.
    #[error("cannot create directory {}: {source}", path.display())]
    Dir {
        /// The directory.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Drawing or encoding a figure failed.
    #[error("cannot write {}: {message}", path.display())]
    Draw {
        /// The file being written.
        path: PathBuf,
        /// What went wrong (from plotters or the encoder).
        message: String,
    },
    /// The bundled font could not be registered.
    #[error("the bundled font assets/DejaVuSans.ttf could not be loaded")]
    Font,
}

type DResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Registers the bundled font with plotters (used for text layout, and for the SVG text
/// metrics) and parses it for [`CrispText`].
pub(crate) fn glyph_font() -> Result<&'static FontRef<'static>, PlotError> {
    static FONT_REF: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT_REF
        .get_or_init(|| {
            register_font(FONT, FontStyle::Normal, FONT_TTF).ok()?;
            FontRef::try_from_slice(FONT_TTF).ok()
        })
        .as_ref()
        .ok_or(PlotError::Font)
}

// ---------------------------------------------------------------------------------------------
// Entry point
// ---------------------------------------------------------------------------------------------

enum Figure {
    Time(TimeFigure),
    Snapshots,
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    scene: &Scene,
    rec: &RunRecord,
    px: Px,
) -> DResult<DB> {
    match fig {
        Figure::Time(f) => draw_time_figure(root, f, px),
        Figure::Snapshots => draw_snapshots(root, scene, rec, px),
    }
}

/// Averages `k`×`k` blocks of an RGB image.
fn downsample(src: &[u8], (w, h): (u32, u32), k: u32) -> Vec<u8> {
    let (w, h, k) = (w as usize, h as usize, k as usize);
    let (sw, dw, dh) = (w * k, w, h);
    let mut out = vec![0u8; dw * dh * 3];
    let norm = (k * k) as u32;
    for y in 0..dh {
        for x in 0..dw {
            let mut acc = [0u32; 3];
            for yy in 0..k {
                let row = (y * k + yy) * sw;
                for xx in 0..k {
                    let i = (row + x * k + xx) * 3;
                    acc[0] += u32::from(src[i]);
                    acc[1] += u32::from(src[i + 1]);
                    acc[2] += u32::from(src[i + 2]);
                }
            }
            let o = (y * dw + x) * 3;
            for c in 0..3 {
                out[o + c] = ((acc[c] + norm / 2) / norm) as u8;
            }
        }
    }
    out
}

fn render(
    dir: &Path,
    name: &str,
    size: (u32, u32),
    fig: &Figure,
    scene: &Scene,
    rec: &RunRecord,
) -> Result<[PathBuf; 2], PlotError> {
    let png = dir.join(format!("{name}.png"));
    let svg = dir.join(format!("{name}.svg"));
    let draw_err = |path: &Path, e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    {
        let k = SUPERSAMPLE;
        let big = (size.0 * k, size.1 * k);
        let mut buf = vec![0u8; (big.0 * big.1 * 3) as usize];
        {
            let root = CrispText(BitMapBackend::with_buffer(&mut buf, big)).into_drawing_area();
            draw_figure(&root, fig, scene, rec, Px(k)).map_err(|e| draw_err(&png, &e))?;
        }
        let small = downsample(&buf, size, k);
        let mut out = BitMapBackend::new(&png, size);
        out.blit_bitmap((0, 0), size, &small)
            .map_err(|e| draw_err(&png, &e))?;
        out.present().map_err(|e| draw_err(&png, &e))?;
    }
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        draw_figure(&root, fig, scene, rec, Px(1)).map_err(|e| draw_err(&svg, &e))?;
    }
    Ok([png, svg])
}

/// Writes every figure of the run into `dir` (created if missing) and returns the paths
/// written: `fig1a_position`, `fig1b_orientation`, `fig1c_errors`, `torques` and
/// `fig2_snapshots`, each as `.png` and `.svg`, then `arm.gif`.
///
/// A record without skeleton (e.g. read back from CSV) still gets `fig2_snapshots` and
/// `arm.gif`, showing the tool point, tool line and target only. Non-finite values (a diverged
/// run) are left out of the curves.
///
/// # Errors
/// [`PlotError::Empty`] for a record without samples, [`PlotError::Record`] for an
/// inconsistent one, [`PlotError::Dir`] / [`PlotError::Draw`] (with the path) when a file cannot
/// be written.
pub fn write_figures(record: &RunRecord, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    if record.is_empty() {
        return Err(PlotError::Empty);
    }
    record.validate()?;
    glyph_font()?;
    fs::create_dir_all(dir).map_err(|source| PlotError::Dir {
        path: dir.to_path_buf(),
        source,
    })?;
    let scene = Scene::new(record);
    let ts_size = |panels: usize| (TS_WIDTH, TS_TITLE_H + TS_PANEL_H * panels as u32);

    let figures: Vec<(&str, (u32, u32), Figure)> = {
        let pos = position_figure(record);
        let ori = orientation_figure(record);
        let err = errors_figure(record);
        let tau = torque_figure(record);
        vec![
            (
                "fig1a_position",
                ts_size(pos.panels.len()),
                Figure::Time(pos),
            ),
            (
                "fig1b_orientation",
                ts_size(ori.panels.len()),
                Figure::Time(ori),
            ),
            ("fig1c_errors", ts_size(err.panels.len()), Figure::Time(err)),
            ("torques", ts_size(tau.panels.len()), Figure::Time(tau)),
            (
                "fig2_snapshots",
                (
                    SNAP_PANEL.0 * SNAP_COLS as u32,
                    SNAP_TITLE_H + SNAP_PANEL.1 * SNAP_ROWS as u32,
                ),
                Figure::Snapshots,
            ),
        ]
    };

    let gif = dir.join("arm.gif");
    // The GIF is the slowest piece: draw it alongside the static figures.
    let (static_files, gif_result) = rayon::join(
        || {
            use rayon::prelude::*;
            figures
                .par_iter()
                .map(|(name, size, fig)| render(dir, name, *size, fig, &scene, record))
                .collect::<Result<Vec<_>, _>>()
        },
        || draw_gif(&gif, &scene, record),
    );
    let mut out: Vec<PathBuf> = static_files?.into_iter().flatten().collect();
    gif_result?;
    out.push(gif);
    Ok(out)
}
