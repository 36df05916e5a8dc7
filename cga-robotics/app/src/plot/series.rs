//! Time-series figures (Fig. 1a–c, torques): data preparation and drawing.

use super::*;

// ---------------------------------------------------------------------------------------------
// Data preparation
// ---------------------------------------------------------------------------------------------

/// Thins `(t[k], y(k))` to at most about `max_points` points: the samples are cut into
/// `max_points / 2` consecutive buckets and each bucket keeps its smallest and largest value (in
/// time order), so extremes and chattering envelopes are kept. Non-finite points are dropped.
pub(super) fn decimate(t: &[f64], y: impl Fn(usize) -> f64, max_points: usize) -> Vec<(f64, f64)> {
    let n = t.len();
    let finite = |k: usize| {
        let v = y(k);
        (t[k].is_finite() && v.is_finite()).then_some((t[k], v))
    };
    if n <= max_points {
        return (0..n).filter_map(finite).collect();
    }
    let buckets = (max_points / 2).max(1);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, (b + 1) * n / buckets);
        let mut kmin: Option<(usize, f64)> = None;
        let mut kmax: Option<(usize, f64)> = None;
        for k in lo..hi {
            if let Some((_, v)) = finite(k) {
                if kmin.is_none_or(|(_, m)| v < m) {
                    kmin = Some((k, v));
                }
                if kmax.is_none_or(|(_, m)| v > m) {
                    kmax = Some((k, v));
                }
            }
        }
        match (kmin, kmax) {
            (Some((a, va)), Some((b, vb))) if a != b => {
                let ((k1, v1), (k2, v2)) = if a < b {
                    ((a, va), (b, vb))
                } else {
                    ((b, vb), (a, va))
                };
                out.push((t[k1], v1));
                out.push((t[k2], v2));
            }
            (Some((a, va)), _) => out.push((t[a], va)),
            _ => {}
        }
    }
    // Keep the very last sample so the curve reaches the end of the run.
    if let Some(p) = finite(n - 1) {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    out
}

/// `[lo, hi]` of the finite `y` values, padded by 6 % (at least `min_span` wide).
pub(super) fn padded_range<'a>(
    series: impl IntoIterator<Item = &'a [(f64, f64)]>,
    min_span: f64,
) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(_, y) in s {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return -1.0..1.0;
    }
    let mut span = hi - lo;
    if span < min_span {
        let c = 0.5 * (lo + hi);
        lo = c - 0.5 * min_span;
        hi = c + 0.5 * min_span;
        span = min_span;
    }
    (lo - 0.06 * span)..(hi + 0.06 * span)
}

/// Most decades shown on a log axis (values further down are drawn on the bottom edge).
pub(super) const MAX_DECADES: f64 = 8.0;

/// Decades covering the positive finite values, at most [`MAX_DECADES`].
pub(super) fn log_range<'a>(series: impl IntoIterator<Item = &'a [(f64, f64)]>) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for s in series {
        for &(_, y) in s {
            if y > 0.0 {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    if !(hi > 0.0 && hi.is_finite()) {
        return 1e-3..1.0;
    }
    let top = hi.log10().ceil();
    let bottom = lo.log10().floor().max(top - MAX_DECADES).min(top - 1.0);
    // A hair wider than the decades, so rounding does not drop the end labels.
    10f64.powf(bottom) * (1.0 - 1e-9)..10f64.powf(top) * (1.0 + 1e-9)
}

/// "10⁻³"-style label for powers of ten, empty otherwise.
pub(super) fn decade_label(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return String::new();
    }
    let e = v.log10();
    if (e - e.round()).abs() > 1e-6 {
        return String::new();
    }
    let e = e.round() as i64;
    match e {
        0 => return "1".into(),
        1 => return "10".into(),
        _ => {}
    }
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::from("10");
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().bytes() {
        s.push(SUP[usize::from(c - b'0')]);
    }
    s
}

/// Tick label with no trailing zeros, and a real minus sign.
pub(super) fn tick_label(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" => "0".into(),
        _ => s.replace('-', "−"),
    }
}

/// Number for a note: fixed in the usual range, `1.23×10⁻³` otherwise.
pub(super) fn pretty(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if (0.01..1000.0).contains(&x.abs()) {
        return format!("{x:.3}");
    }
    let e = x.abs().log10().floor();
    let m = x / 10f64.powf(e);
    format!("{m:.2}×{}", decade_label(10f64.powf(e)))
}

pub(super) fn subscript(n: usize) -> String {
    const SUB: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    n.to_string()
        .bytes()
        .map(|c| SUB[usize::from(c - b'0')])
        .collect()
}

pub(super) struct Curve {
    pub(super) label: String,
    pub(super) color: RGBColor,
    pub(super) dashed: bool,
    pub(super) width: u32,
    pub(super) points: Vec<(f64, f64)>,
}

pub(super) struct Panel {
    pub(super) y_desc: String,
    pub(super) curves: Vec<Curve>,
    pub(super) log: bool,
    pub(super) min_span: f64,
    pub(super) x_range: Range<f64>,
    pub(super) note: Option<String>,
}

pub(super) struct TimeFigure {
    pub(super) title: String,
    pub(super) subtitle: Option<String>,
    pub(super) panels: Vec<Panel>,
}

pub(super) fn time_range(t: &[f64]) -> Range<f64> {
    let lo = t.iter().copied().find(|x| x.is_finite()).unwrap_or(0.0);
    let hi = t
        .iter()
        .rev()
        .copied()
        .find(|x| x.is_finite())
        .unwrap_or(lo);
    if hi > lo {
        lo..hi
    } else {
        lo..lo + 1.0
    }
}

pub(super) fn stopped_note(rec: &RunRecord) -> Option<String> {
    rec.stopped.as_ref().map(|why| {
        let t_end = rec.t.last().copied().unwrap_or(0.0);
        format!("run stopped early at t = {t_end:.3} s: {why}")
    })
}

#[allow(clippy::too_many_arguments)]
pub(super) fn vec3_figure(
    rec: &RunRecord,
    title: &str,
    actual: &[[f64; 3]],
    reference: &[[f64; 3]],
    y_desc: [&str; 3],
    labels: [&str; 2],
    min_span: f64,
) -> TimeFigure {
    let t = &rec.t;
    let x_range = time_range(t);
    let panels = (0..3)
        .map(|i| Panel {
            y_desc: y_desc[i].to_string(),
            curves: vec![
                Curve {
                    label: labels[0].replace('#', ["x", "y", "z"][i]),
                    color: color(i),
                    dashed: false,
                    width: 2,
                    points: decimate(t, |k| actual[k][i], MAX_CURVE_POINTS),
                },
                Curve {
                    label: labels[1].replace('#', ["x", "y", "z"][i]),
                    color: REF_COLOR,
                    dashed: true,
                    width: 2,
                    points: decimate(t, |k| reference[k][i], MAX_CURVE_POINTS),
                },
            ],
            log: false,
            min_span,
            x_range: x_range.clone(),
            note: None,
        })
        .collect();
    TimeFigure {
        title: title.into(),
        subtitle: stopped_note(rec),
        panels,
    }
}

pub(super) fn position_figure(rec: &RunRecord) -> TimeFigure {
    vec3_figure(
        rec,
        "Fig. 1a  End-effector position and its reference",
        &rec.pos,
        &rec.pos_ref,
        ["x (cm)", "y (cm)", "z (cm)"],
        ["#", "#_ref"],
        0.5,
    )
}

pub(super) fn orientation_figure(rec: &RunRecord) -> TimeFigure {
    vec3_figure(
        rec,
        "Fig. 1b  Tool-line direction (unit vector) and its reference",
        &rec.dir,
        &rec.dir_ref,
        ["x component", "y component", "z component"],
        ["d_#", "d_#,ref"],
        0.05,
    )
}

pub(super) fn errors_figure(rec: &RunRecord) -> TimeFigure {
    let t = &rec.t;
    let x_range = time_range(t);
    let mk = |e: &[f64], y_desc: &str, label: &str, unit: &str, c: usize| Panel {
        y_desc: y_desc.to_string(),
        curves: vec![Curve {
            label: label.to_string(),
            color: color(c),
            dashed: false,
            width: 2,
            points: decimate(t, |k| e[k], MAX_CURVE_POINTS),
        }],
        log: true,
        min_span: 0.0,
        x_range: x_range.clone(),
        note: e
            .last()
            .map(|&last| format!("at the end:\n{}{unit}", pretty(last))),
    };
    TimeFigure {
        title: "Fig. 1c  Pose error (log scale)".into(),
        subtitle: stopped_note(rec),
        panels: vec![
            mk(&rec.e_pos, "position error (cm)", "|x − x_ref|", " cm", 0),
            mk(&rec.e_ang, "orientation error (°)", "∠(d, d_ref)", "°", 3),
        ],
    }
}

pub(super) fn torque_figure(rec: &RunRecord) -> TimeFigure {
    let t = &rec.t;
    let full = time_range(t);
    let curves = |from: usize| -> Vec<Curve> {
        (0..rec.joints)
            .map(|j| Curve {
                label: format!("τ{}", subscript(j + 1)),
                color: color(j),
                dashed: false,
                width: 2,
                points: decimate(&t[from..], |k| rec.tau[from + k][j], MAX_CURVE_POINTS),
            })
            .collect()
    };
    let mut panels = vec![Panel {
        y_desc: "torque (N·m)".into(),
        curves: curves(0),
        log: false,
        min_span: 1e-3,
        x_range: full.clone(),
        note: None,
    }];
    if full.end - full.start > 4.0 {
        if let Some(from) = t.iter().position(|&x| x >= full.start + 2.0) {
            panels[0].note = Some("whole run".into());
            panels.push(Panel {
                y_desc: "torque (N·m)".into(),
                curves: curves(from),
                log: false,
                min_span: 1e-3,
                x_range: t[from]..full.end,
                note: Some(format!("zoom:\nt ≥ {} s", tick_label(t[from]))),
            });
        }
    }
    TimeFigure {
        title: "Joint torques".into(),
        subtitle: stopped_note(rec),
        panels,
    }
}

// ---------------------------------------------------------------------------------------------
// Time-series drawing
// ---------------------------------------------------------------------------------------------

pub(super) fn draw_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: Option<&str>,
    band: u32,
    px: Px,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = root.dim_in_pixel();
    let (top, rest) = root.split_vertically(band);
    let centered = Pos::new(HPos::Center, VPos::Center);
    let cx = w as i32 / 2;
    let band = band as i32;
    let title_y = if subtitle.is_some() {
        band * 2 / 5
    } else {
        band / 2
    };
    top.draw(&Text::new(
        title,
        (cx, title_y),
        px.font(27.0).pos(centered),
    ))?;
    if let Some(s) = subtitle {
        top.draw(&Text::new(
            s,
            (cx, band * 4 / 5),
            px.font(17.0).color(&TOOL_COLOR).pos(centered),
        ))?;
    }
    Ok(rest)
}

pub(super) fn draw_time_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &TimeFigure,
    px: Px,
) -> DResult<DB> {
    root.fill(&WHITE)?;
    let body = draw_title(
        root,
        &fig.title,
        fig.subtitle.as_deref(),
        px.u(TS_TITLE_H),
        px,
    )?;
    let areas = body.split_evenly((fig.panels.len().max(1), 1));
    let last = fig.panels.len().saturating_sub(1);
    for (i, (panel, area)) in fig.panels.iter().zip(areas.iter()).enumerate() {
        let x_desc = if i == last { "time t (s)" } else { "" };
        if panel.log {
            let yr = log_range(panel.curves.iter().map(|c| c.points.as_slice()));
            let floor = yr.start;
            draw_panel(area, panel, yr.log_scale(), floor, x_desc, true, px)?;
        } else {
            let yr = padded_range(
                panel.curves.iter().map(|c| c.points.as_slice()),
                panel.min_span,
            );
            draw_panel(area, panel, yr, f64::NEG_INFINITY, x_desc, false, px)?;
        }
    }
    root.present()?;
    Ok(())
}

pub(super) fn draw_panel<DB, YR>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    y_range: YR,
    floor: f64,
    x_desc: &str,
    log: bool,
    px: Px,
) -> DResult<DB>
where
    DB: DrawingBackend,
    YR: AsRangedCoord<Value = f64>,
    YR::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .margin_left(px.i(14))
        .margin_right(px.i(TS_LEGEND_W as i32))
        .margin_top(px.i(12))
        .margin_bottom(px.i(6))
        .x_label_area_size(px.i(if x_desc.is_empty() { 34 } else { 62 }))
        .y_label_area_size(px.i(84))
        .build_cartesian_2d(panel.x_range.clone(), y_range)?;
    let y_fmt = |v: &f64| {
        if log {
            decade_label(*v)
        } else {
            tick_label(*v)
        }
    };
    let x_fmt = |v: &f64| tick_label(*v);
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(panel.y_desc.as_str())
        .x_labels(11)
        .y_labels(if log { 14 } else { 6 })
        .max_light_lines(if log { 8 } else { 1 })
        .y_label_formatter(&y_fmt)
        .x_label_formatter(&x_fmt)
        .label_style(px.font(16.0))
        .axis_desc_style(px.font(18.0))
        .bold_line_style(px.stroke(GRID_BOLD, 1))
        .light_line_style(px.stroke(GRID_LIGHT, 1))
        .axis_style(px.stroke(RGBColor(60, 60, 60), 1))
        .set_all_tick_mark_size(px.i(5))
        .x_label_offset(0)
        .draw()?;

    for c in &panel.curves {
        let style = px.stroke(c.color, c.width);
        let pts = c.points.iter().map(move |&(t, y)| (t, y.max(floor)));
        if c.dashed {
            chart.draw_series(DashedLineSeries::new(pts, px.i(9), px.i(6), style))?;
        } else {
            chart.draw_series(LineSeries::new(pts, style))?;
        }
    }

    // Legend in the right margin (never on top of the data), note in the top-left corner.
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let (ax, ay) = area.get_base_pixel();
    let (right, top) = (xr.end - ax, yr.start - ay);
    let row = px.i(26);
    for (i, c) in panel.curves.iter().enumerate() {
        let y = top + px.i(12) + i as i32 * row;
        let x0 = right + px.i(16);
        let x1 = x0 + px.i(30);
        let style = px.stroke(c.color, c.width + 1);
        if c.dashed {
            area.draw(&DashedPathElement::new(
                vec![(x0, y), (x1, y)],
                px.i(9),
                px.i(5),
                style,
            ))?;
        } else {
            area.draw(&PathElement::new(vec![(x0, y), (x1, y)], style))?;
        }
        area.draw(&Text::new(
            c.label.as_str(),
            (x1 + px.i(8), y),
            px.font(16.0).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    if let Some(note) = &panel.note {
        let y = top + px.i(12) + panel.curves.len() as i32 * row + px.i(6);
        for (i, line) in note.lines().enumerate() {
            area.draw(&Text::new(
                line,
                (right + px.i(16), y + i as i32 * px.i(20)),
                px.font(14.0)
                    .color(&NOTE_COLOR)
                    .pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
    }
    Ok(())
}
