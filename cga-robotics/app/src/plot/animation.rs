//! The animated GIF of the arm: a fixed palette and frame differencing.

use super::*;

pub(super) const GIF_SIZE: (u32, u32) = (480, 360);
pub(super) const GIF_MAX_FRAMES: usize = 120;
/// Frame delay in centiseconds (25 frames/s); the last frame is held longer.
pub(super) const GIF_DELAY_CS: u16 = 4;
pub(super) const GIF_HOLD_LAST_CS: u16 = 150;
/// Palette index left transparent: a frame only stores what changed since the previous one.
pub(super) const GIF_TRANSPARENT: u8 = 255;

/// The GIF palette (255 colours + the transparent slot): every colour the arm pictures use,
/// then a 6×6×6 colour cube, then greys for anti-aliased text.
pub(super) fn gif_palette() -> &'static [[u8; 3]] {
    static PAL: OnceLock<Vec<[u8; 3]>> = OnceLock::new();
    PAL.get_or_init(|| {
        let mut pal: Vec<[u8; 3]> = Vec::with_capacity(256);
        let put = |c: [u8; 3], pal: &mut Vec<[u8; 3]>| {
            if pal.len() < usize::from(GIF_TRANSPARENT) && !pal.contains(&c) {
                pal.push(c);
            }
        };
        let named = [
            WHITE,
            BLACK,
            REF_COLOR,
            LINK_COLOR,
            JOINT_COLOR,
            TOOL_COLOR,
            TARGET_COLOR,
            TRAIL_COLOR,
            NOTE_COLOR,
            GRID_BOLD,
            GRID_LIGHT,
        ];
        for c in named.iter().chain(PALETTE.iter()).chain(ARM_GREYS.iter()) {
            put([c.0, c.1, c.2], &mut pal);
        }
        for r in 0..6u8 {
            for g in 0..6u8 {
                for b in 0..6u8 {
                    put([r * 51, g * 51, b * 51], &mut pal);
                }
            }
        }
        let mut v = 8u16;
        while pal.len() < usize::from(GIF_TRANSPARENT) && v < 256 {
            put([v as u8; 3], &mut pal);
            v += 9;
        }
        pal
    })
}

pub(super) fn nearest(pal: &[[u8; 3]], c: [u8; 3]) -> u8 {
    let d = |p: &[u8; 3]| {
        let dr = i32::from(p[0]) - i32::from(c[0]);
        let dg = i32::from(p[1]) - i32::from(c[1]);
        let db = i32::from(p[2]) - i32::from(c[2]);
        2 * dr * dr + 4 * dg * dg + 3 * db * db
    };
    (0..pal.len()).min_by_key(|&i| d(&pal[i])).unwrap_or(0) as u8
}

/// Maps an RGB buffer onto the palette (exact colours map to themselves).
pub(super) fn index_pixels(rgb: &[u8]) -> Vec<u8> {
    let pal = gif_palette();
    let mut cache: std::collections::HashMap<[u8; 3], u8> = std::collections::HashMap::new();
    let mut last: Option<([u8; 3], u8)> = None;
    rgb.chunks_exact(3)
        .map(|p| {
            let c = [p[0], p[1], p[2]];
            match last {
                Some((lc, li)) if lc == c => li,
                _ => {
                    let i = *cache.entry(c).or_insert_with(|| nearest(pal, c));
                    last = Some((c, i));
                    i
                }
            }
        })
        .collect()
}

/// Draws one GIF frame and maps it onto the palette.
pub(super) fn gif_frame(
    path: &Path,
    scene: &Scene,
    rec: &RunRecord,
    k: usize,
) -> Result<Vec<u8>, PlotError> {
    let (w, h) = GIF_SIZE;
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = CrispText(BitMapBackend::with_buffer(&mut buf, GIF_SIZE)).into_drawing_area();
        let caption = arm_caption(rec, k);
        let draw = || -> DResult<CrispText<BitMapBackend<'_>>> {
            root.fill(&WHITE)?;
            draw_arm(&root, scene, rec, k, &caption, GIF_STYLE, Px(1))?;
            root.present()?;
            Ok(())
        };
        draw().map_err(|e| PlotError::Draw {
            path: path.to_path_buf(),
            message: format!("frame {k}: {e}"),
        })?;
    }
    Ok(index_pixels(&buf))
}

/// Writes the animation: frames drawn in parallel, each stored as the rectangle that changed
/// since the previous frame (unchanged pixels transparent), one global palette.
pub(super) fn draw_gif(path: &Path, scene: &Scene, rec: &RunRecord) -> Result<(), PlotError> {
    use rayon::prelude::*;
    let err = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    // About 25 frames per simulated second, at most GIF_MAX_FRAMES (then it plays faster than
    // real time; every frame shows its simulated time).
    let duration = time_range(&rec.t);
    let by_rate = ((duration.end - duration.start) * 100.0 / f64::from(GIF_DELAY_CS)).ceil();
    let count = (by_rate.max(2.0) as usize).min(GIF_MAX_FRAMES);
    let frames: Vec<Vec<u8>> = even_indices(rec.len(), count)
        .into_par_iter()
        .map(|k| gif_frame(path, scene, rec, k))
        .collect::<Result<_, _>>()?;

    let (w, h) = (GIF_SIZE.0 as usize, GIF_SIZE.1 as usize);
    let mut palette: Vec<u8> = gif_palette().iter().flatten().copied().collect();
    palette.resize(256 * 3, 0);
    let file = fs::File::create(path).map_err(|e| err(&e))?;
    let mut enc = gif::Encoder::new(
        std::io::BufWriter::new(file),
        GIF_SIZE.0 as u16,
        GIF_SIZE.1 as u16,
        &palette,
    )
    .map_err(|e| err(&e))?;
    enc.set_repeat(gif::Repeat::Infinite).map_err(|e| err(&e))?;
    let last = frames.len() - 1;
    for (i, cur) in frames.iter().enumerate() {
        let delay = if i == last {
            GIF_HOLD_LAST_CS
        } else {
            GIF_DELAY_CS
        };
        let mut frame = gif::Frame {
            delay,
            dispose: gif::DisposalMethod::Keep,
            ..gif::Frame::default()
        };
        match i.checked_sub(1).map(|j| &frames[j]) {
            None => {
                frame.width = w as u16;
                frame.height = h as u16;
                frame.buffer = std::borrow::Cow::Borrowed(cur.as_slice());
            }
            Some(prev) => {
                // Bounding box of the changed pixels (a 1×1 frame if nothing changed).
                let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
                for y in 0..h {
                    let row = y * w..(y + 1) * w;
                    let (a, b) = (&prev[row.clone()], &cur[row]);
                    if a == b {
                        continue;
                    }
                    let first = (0..w).find(|&x| a[x] != b[x]).unwrap_or(0);
                    let lastx = (0..w).rev().find(|&x| a[x] != b[x]).unwrap_or(0);
                    x0 = x0.min(first);
                    x1 = x1.max(lastx + 1);
                    y0 = y0.min(y);
                    y1 = y + 1;
                }
                if x1 <= x0 || y1 <= y0 {
                    (x0, y0, x1, y1) = (0, 0, 1, 1);
                }
                let mut sub = Vec::with_capacity((x1 - x0) * (y1 - y0));
                for y in y0..y1 {
                    for x in x0..x1 {
                        let p = y * w + x;
                        sub.push(if cur[p] == prev[p] {
                            GIF_TRANSPARENT
                        } else {
                            cur[p]
                        });
                    }
                }
                frame.left = x0 as u16;
                frame.top = y0 as u16;
                frame.width = (x1 - x0) as u16;
                frame.height = (y1 - y0) as u16;
                frame.transparent = Some(GIF_TRANSPARENT);
                frame.buffer = std::borrow::Cow::Owned(sub);
            }
        }
        enc.write_frame(&frame).map_err(|e| err(&e))?;
    }
    let mut w = enc.into_inner().map_err(|e| err(&e))?;
    std::io::Write::flush(&mut w).map_err(|e| err(&e))?;
    Ok(())
}
