//! 3D pictures of the arm: the scene, one arm drawing, the snapshot grid (Fig. 2).

use super::*;

// ---------------------------------------------------------------------------------------------
// 3D arm pictures
// ---------------------------------------------------------------------------------------------

/// Fixed camera: plotters' y axis is vertical, which is the model's e2 (up).
pub(super) const CAM_YAW: f64 = 0.75;
pub(super) const CAM_PITCH: f64 = 0.5;

pub(super) struct Scene {
    /// Equal axis ranges (a cube), cm.
    pub(super) ranges: [Range<f64>; 3],
    /// Target path over the whole run (decimated).
    pub(super) ref_path: Vec<(f64, f64, f64)>,
    /// Length of the drawn tool line, cm.
    pub(super) tool_len: f64,
    /// Whether the record has a skeleton.
    pub(super) has_skeleton: bool,
}

pub(super) fn finite3(p: &[f64; 3]) -> bool {
    p.iter().all(|v| v.is_finite())
}

pub(super) fn tup(p: [f64; 3]) -> (f64, f64, f64) {
    (p[0], p[1], p[2])
}

pub(super) fn add(p: [f64; 3], d: [f64; 3], s: f64) -> [f64; 3] {
    [p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2]]
}

/// Axis-aligned bounds of the finite points seen.
pub(super) struct Bounds {
    pub(super) lo: [f64; 3],
    pub(super) hi: [f64; 3],
}

impl Default for Bounds {
    fn default() -> Self {
        Self {
            lo: [f64::INFINITY; 3],
            hi: [f64::NEG_INFINITY; 3],
        }
    }
}

impl Bounds {
    pub(super) fn grow(&mut self, p: &[f64; 3]) {
        if finite3(p) {
            for (i, &v) in p.iter().enumerate() {
                self.lo[i] = self.lo[i].min(v);
                self.hi[i] = self.hi[i].max(v);
            }
        }
    }

    /// Largest side, 10 cm if there is no finite point or all coincide.
    pub(super) fn extent(&self) -> f64 {
        let e = (0..3)
            .map(|i| self.hi[i] - self.lo[i])
            .fold(0.0_f64, f64::max);
        if e.is_finite() && e > 0.0 {
            e
        } else {
            10.0
        }
    }
}

impl Scene {
    pub(super) fn new(rec: &RunRecord) -> Self {
        let mut b = Bounds::default();
        for sk in &rec.skeleton {
            sk.iter().for_each(|p| b.grow(p));
        }
        rec.pos.iter().for_each(|p| b.grow(p));
        rec.pos_ref.iter().for_each(|p| b.grow(p));
        let tool_len = 0.14 * b.extent();
        for (p, d) in rec.pos.iter().zip(&rec.dir) {
            b.grow(&add(*p, *d, tool_len));
        }
        for (p, d) in rec.pos_ref.iter().zip(&rec.dir_ref) {
            b.grow(&add(*p, *d, tool_len));
        }
        let half = 0.55 * b.extent();
        let ranges = [0, 1, 2].map(|i| {
            let c = if b.lo[i].is_finite() && b.hi[i].is_finite() {
                0.5 * (b.lo[i] + b.hi[i])
            } else {
                0.0
            };
            (c - half)..(c + half)
        });
        let step = (rec.len() / 600).max(1);
        let mut ref_path: Vec<(f64, f64, f64)> = rec
            .pos_ref
            .iter()
            .step_by(step)
            .filter(|p| finite3(p))
            .map(|p| tup(*p))
            .collect();
        if let Some(p) = rec.pos_ref.last().filter(|p| finite3(p)) {
            ref_path.push(tup(*p));
        }
        Self {
            ranges,
            ref_path,
            tool_len,
            has_skeleton: rec.skeleton.iter().any(|s| !s.is_empty()),
        }
    }
}

/// Sizes of one 3D panel's marks (before the pixel scale).
#[derive(Clone, Copy)]
pub(super) struct ArmStyle {
    pub(super) caption: f64,
    pub(super) labels: f64,
    pub(super) link: u32,
    pub(super) joint: i32,
    pub(super) tool: u32,
    pub(super) marker: i32,
    pub(super) arrow: f64,
    /// Zoom of the 3D projection.
    pub(super) scale: f64,
}

pub(super) const SNAP_STYLE: ArmStyle = ArmStyle {
    caption: 22.0,
    labels: 12.0,
    link: 6,
    joint: 6,
    tool: 3,
    marker: 7,
    arrow: 12.0,
    scale: 0.78,
};
pub(super) const GIF_STYLE: ArmStyle = ArmStyle {
    caption: 17.0,
    labels: 11.0,
    link: 5,
    joint: 5,
    tool: 3,
    marker: 6,
    arrow: 10.0,
    scale: 0.74,
};

#[allow(clippy::too_many_arguments)]
pub(super) fn draw_arm<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scene: &Scene,
    rec: &RunRecord,
    k: usize,
    caption: &str,
    st: ArmStyle,
    px: Px,
) -> DResult<DB> {
    let [xr, yr, zr] = scene.ranges.clone();
    let (x_mid, y_mid, z_mid) = (
        0.5 * (xr.start + xr.end),
        0.5 * (yr.start + yr.end),
        0.5 * (zr.start + zr.end),
    );
    let (x_lo, x_hi, y_lo, y_hi, z_hi) = (xr.start, xr.end, yr.start, yr.end, zr.end);
    let floor_y = y_lo;
    // Head: the time, and the pose error under it; the 3D chart below.
    let (aw, _) = area.dim_in_pixel();
    let head_h = (st.caption * 2.3) as u32 * px.0;
    let (head, body) = area.split_vertically(head_h);
    let centered = Pos::new(HPos::Center, VPos::Center);
    head.draw(&Text::new(
        caption,
        (aw as i32 / 2, (st.caption * 0.85) as i32 * px.0 as i32),
        px.font(st.caption).pos(centered),
    ))?;
    head.draw(&Text::new(
        arm_error_line(rec, k),
        (aw as i32 / 2, (st.caption * 1.85) as i32 * px.0 as i32),
        px.font(st.caption * 0.68).color(&NOTE_COLOR).pos(centered),
    ))?;
    let area = &body;
    let mut chart = ChartBuilder::on(area)
        .margin(px.i(4))
        .build_cartesian_3d(xr, yr, zr)?;
    chart.with_projection(|mut pb| {
        pb.yaw = CAM_YAW;
        pb.pitch = CAM_PITCH;
        pb.scale = st.scale;
        pb.into_matrix()
    });
    let fmt = |v: &f64| tick_label(v.round());
    chart
        .configure_axes()
        .x_labels(4)
        .y_labels(4)
        .z_labels(4)
        .max_light_lines(1)
        .tick_size(px.i(4))
        .label_style(px.font(st.labels).color(&AXIS3_LABEL))
        .axis_panel_style(PANEL3)
        .bold_grid_style(px.stroke(GRID3_BOLD, 1))
        .light_grid_style(px.stroke(GRID3_LIGHT, 1))
        .x_formatter(&fmt)
        .y_formatter(&fmt)
        .z_formatter(&fmt)
        .draw()?;

    // Projection of a model point to the panel's pixel frame.
    let (bx, by) = area.get_base_pixel();
    let spec = chart.as_coord_spec().clone();
    let project = |p: (f64, f64, f64)| {
        let (x, y) = spec.translate(&p);
        (x - bx, y - by)
    };
    // Axis names: x and z beside the middle of their (bottom) edges, pushed away from the
    // cube's centre past the tick labels; y above its vertical edge.
    let centre = project((x_mid, y_mid, z_mid));
    let name_style = px
        .font(st.labels + 1.0)
        .color(&NOTE_COLOR)
        .pos(Pos::new(HPos::Center, VPos::Center));
    for (name, p) in [
        ("x (cm)", (x_mid, y_lo, z_hi)),
        ("z (cm)", (x_hi, y_lo, z_mid)),
    ] {
        let q = project(p);
        let (dx, dy) = (f64::from(q.0 - centre.0), f64::from(q.1 - centre.1));
        let n = dx.hypot(dy).max(1.0);
        let off = f64::from(px.i(36));
        let at = (q.0 + (off * dx / n) as i32, q.1 + (off * dy / n) as i32);
        area.draw(&Text::new(name, at, name_style.clone()))?;
    }
    let q = project((x_lo, y_hi, z_hi));
    area.draw(&Text::new(
        "y (cm), up",
        (q.0, q.1 - px.i(14)),
        name_style.clone(),
    ))?;

    let sk: Vec<[f64; 3]> = match rec.skeleton.get(k) {
        Some(s) if !s.is_empty() => s.iter().copied().filter(finite3).collect(),
        _ => Vec::new(),
    };
    let pos = rec.pos[k];
    let dir = rec.dir[k];
    let target = rec.pos_ref[k];
    let dir_ref = rec.dir_ref[k];

    // Shadows on the floor (help reading depth): the target path and the arm.
    chart.draw_series(std::iter::once(PathElement::new(
        scene
            .ref_path
            .iter()
            .map(|&(x, _, z)| (x, floor_y, z))
            .collect::<Vec<_>>(),
        px.stroke(TARGET_SHADOW, 1),
    )))?;
    if sk.len() > 1 {
        chart.draw_series(std::iter::once(PathElement::new(
            sk.iter().map(|p| (p[0], floor_y, p[2])).collect::<Vec<_>>(),
            px.stroke(ARM_SHADOW, st.link.saturating_sub(2).max(2)),
        )))?;
    }
    if let Some(base) = sk.first() {
        // The base: a post down to the floor.
        chart.draw_series(std::iter::once(PathElement::new(
            vec![tup(*base), (base[0], floor_y, base[2])],
            px.stroke(BASE_POST, 3),
        )))?;
    }
    // Tool-point path so far.
    if k > 0 {
        let step = (k / 400).max(1);
        let trail: Vec<_> = rec.pos[..=k]
            .iter()
            .step_by(step)
            .chain(std::iter::once(&pos))
            .filter(|p| finite3(p))
            .map(|p| tup(*p))
            .collect();
        chart.draw_series(std::iter::once(PathElement::new(
            trail,
            px.stroke(TRAIL_COLOR, 1),
        )))?;
    }
    // Target path over the whole run (solid: the laps of a periodic path would shift dashes).
    chart.draw_series(std::iter::once(PathElement::new(
        scene.ref_path.clone(),
        px.stroke(TARGET_COLOR, 2),
    )))?;
    // Target orientation (dashed) and the current target point.
    if finite3(&target) {
        if finite3(&dir_ref) {
            chart.draw_series(DashedLineSeries::new(
                [tup(target), tup(add(target, dir_ref, scene.tool_len))],
                px.i(5),
                px.i(3),
                px.stroke(TARGET_COLOR, 2),
            ))?;
        }
        chart.draw_series(std::iter::once(Circle::new(
            tup(target),
            px.i(st.marker),
            px.stroke(TARGET_COLOR, 2),
        )))?;
        chart.draw_series(std::iter::once(Cross::new(
            tup(target),
            px.i(st.marker - 2),
            px.stroke(TARGET_COLOR, 2),
        )))?;
    }
    // Links and joints.
    if sk.len() > 1 {
        chart.draw_series(std::iter::once(PathElement::new(
            sk.iter().map(|p| tup(*p)).collect::<Vec<_>>(),
            px.stroke(LINK_COLOR, st.link),
        )))?;
    }
    let joints = if sk.len() > 1 {
        &sk[..sk.len() - 1]
    } else {
        &sk[..]
    };
    for p in joints {
        chart.draw_series([
            Circle::new(
                tup(*p),
                px.i(st.joint),
                ShapeStyle::from(&JOINT_COLOR).filled(),
            ),
            Circle::new(tup(*p), px.i(st.joint), px.stroke(LINK_COLOR, 1)),
        ])?;
    }
    // Tool line from the tool point along `dir`, as an arrow; a dot at the tool point.
    if finite3(&pos) {
        if finite3(&dir) {
            let tip = add(pos, dir, scene.tool_len);
            chart.draw_series(std::iter::once(PathElement::new(
                vec![tup(pos), tup(tip)],
                px.stroke(TOOL_COLOR, st.tool),
            )))?;
            let (a, b) = (project(tup(pos)), project(tup(tip)));
            let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
            let n = dx.hypot(dy);
            if n > 1.0 {
                let len = f64::from(px.i(st.arrow as i32)).min(0.6 * n);
                let (ux, uy) = (dx / n, dy / n);
                let (bxp, byp) = (f64::from(b.0) - len * ux, f64::from(b.1) - len * uy);
                let w = 0.45 * len;
                area.draw(&Polygon::new(
                    vec![
                        b,
                        ((bxp - w * uy) as i32, (byp + w * ux) as i32),
                        ((bxp + w * uy) as i32, (byp - w * ux) as i32),
                    ],
                    ShapeStyle::from(&TOOL_COLOR).filled(),
                ))?;
            }
        }
        chart.draw_series(std::iter::once(Circle::new(
            tup(pos),
            px.i(st.joint - 1),
            ShapeStyle::from(&TOOL_COLOR).filled(),
        )))?;
    }
    Ok(())
}

/// Caption of an arm picture: the time (and "stopped" on the last sample of a stopped run).
pub(super) fn arm_caption(rec: &RunRecord, k: usize) -> String {
    if rec.stopped.is_some() && k + 1 == rec.len() {
        format!("t = {:.2} s (stopped)", rec.t[k])
    } else {
        format!("t = {:.2} s", rec.t[k])
    }
}

/// Second caption line: the pose error at sample `k`.
pub(super) fn arm_error_line(rec: &RunRecord, k: usize) -> String {
    let short = |x: f64| {
        if !x.is_finite() || x == 0.0 {
            format!("{x}")
        } else if x.abs() >= 0.01 {
            format!("{x:.2}")
        } else {
            let e = x.abs().log10().floor();
            format!("{:.1}×{}", x / 10f64.powf(e), decade_label(10f64.powf(e)))
        }
    };
    format!("error {} cm, {}°", short(rec.e_pos[k]), short(rec.e_ang[k]))
}

/// Evenly spaced sample indices, first and last included.
pub(super) fn even_indices(len: usize, count: usize) -> Vec<usize> {
    if len == 0 {
        return Vec::new();
    }
    if len <= count {
        return (0..len).collect();
    }
    (0..count).map(|i| i * (len - 1) / (count - 1)).collect()
}

pub(super) const SNAP_COLS: usize = 3;
pub(super) const SNAP_ROWS: usize = 2;
pub(super) const SNAP_PANEL: (u32, u32) = (520, 490);
pub(super) const SNAP_TITLE_H: u32 = 92;

pub(super) fn draw_snapshots<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
    rec: &RunRecord,
    px: Px,
) -> DResult<DB> {
    root.fill(&WHITE)?;
    let sub = match stopped_note(rec) {
        Some(s) => s,
        None if scene.has_skeleton => "links dark blue, joints orange, tool point and tool \
             line red; target path green, current target ⊕ with its direction dashed; thin blue: tool path so far"
            .into(),
        None => "no skeleton recorded: tool point and tool line red; target path green, \
             current target ⊕ with its direction dashed; thin blue: tool path so far"
            .into(),
    };
    let (w, _) = root.dim_in_pixel();
    let (top, body) = root.split_vertically(px.u(SNAP_TITLE_H));
    let centered = Pos::new(HPos::Center, VPos::Center);
    top.draw(&Text::new(
        "Fig. 2  The arm following the target",
        (w as i32 / 2, px.i(32)),
        px.font(27.0).pos(centered),
    ))?;
    let sub_color = if rec.stopped.is_some() {
        TOOL_COLOR
    } else {
        NOTE_COLOR
    };
    top.draw(&Text::new(
        sub,
        (w as i32 / 2, px.i(70)),
        px.font(16.0).color(&sub_color).pos(centered),
    ))?;
    let panels = body.split_evenly((SNAP_ROWS, SNAP_COLS));
    for (area, k) in panels
        .iter()
        .zip(even_indices(rec.len(), SNAP_ROWS * SNAP_COLS))
    {
        draw_arm(area, scene, rec, k, &arm_caption(rec, k), SNAP_STYLE, px)?;
    }
    root.present()?;
    Ok(())
}
