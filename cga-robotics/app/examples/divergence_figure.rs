//! The figure of `docs/model.md`'s diagnosis: sweep draws 143 and 498 (the default
//! distribution and seed of `cga-arm sweep`) with the paper's super-twisting controller (no
//! effort limits: it diverges) and with the robust variant (the arm's 10 N·m limits). Per
//! draw, over the first 1.2 s: the pose Jacobian's smallest singular value σ5, the virtual
//! control's largest joint rate ‖x3,ref‖∞ and the largest |τ|.
//!
//! ```text
//! cargo run --release -p cga-arm --example divergence_figure -- docs/figures/divergence.png
//! ```

use cga_arm::sweep::{draw_config, sweep_draws, SweepOptions};
use cga_robotics::control::{pose_singular_value, POSITION_SCALE};
use cga_robotics::forward_kinematics::forward_kinematics;
use cga_robotics::jacobian::{jacobians_from_kinematics, pose_jacobian};
use cga_robotics::record::RunRecord;
use cga_robotics::scenario::{ControllerKind, Scenario};
use plotters::prelude::*;

const RUNS: [usize; 2] = [143, 498];

/// One sample of a trace: (t, σ5, ‖x3,ref‖∞, max |τ|).
type Point = (f64, f64, f64, f64);

/// A panel: its label, the y range and the value it shows.
type Panel = (&'static str, f64, f64, fn(&Point) -> f64);
const SPAN: f64 = 1.2;

/// Per sample up to `SPAN`: (t, σ5, ‖x3,ref‖∞, max |τ|).
fn series(s: &Scenario, rec: &RunRecord) -> Vec<Point> {
    let model = s.model();
    let mut data = model.data();
    let inf = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0_f64, |m, x| m.max(x.abs()));
    (0..rec.len())
        .filter(|&k| rec.t[k] <= SPAN)
        .map(|k| {
            forward_kinematics(model, &mut data, &rec.q[k]);
            jacobians_from_kinematics(model, &mut data);
            pose_jacobian(&mut data, POSITION_SCALE);
            let z = data.tool_z_axis();
            let sigma = pose_singular_value(data.pose_jacobian(), &[z.x, z.y, z.z]);
            let x3 = inf(&mut rec.qd[k].iter().zip(&rec.s[k]).map(|(v, s)| v - s));
            let tau = inf(&mut rec.tau[k].iter().copied());
            (rec.t[k], sigma.max(1e-5), x3.max(1e-3), tau.max(1e-3))
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "divergence.png".into());
    // the bundled font, for the text
    let font: &'static [u8] = include_bytes!("../assets/DejaVuSans.ttf");
    if plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, font)
        .is_err()
    {
        return Err("the bundled font does not load".into());
    }
    let opts = SweepOptions {
        runs: 500,
        duration: 2.0,
        ..SweepOptions::default()
    };
    let draws = sweep_draws(&opts, 5);
    let root = BitMapBackend::new(&out, (1200, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.draw(&Text::new(
        "Sweep draws 143 and 498: paper super-twisting (no limits; red) against the robust \
         variant (10 N·m limits; green)",
        (20, 14),
        ("sans-serif", 17).into_font(),
    ))?;
    let cols = body.split_evenly((3, 2));
    let red = RGBColor(214, 39, 40);
    let green = RGBColor(44, 160, 44);
    for (ci, &run) in RUNS.iter().enumerate() {
        let mut traces = Vec::new();
        for (kind, limits, color) in [
            (ControllerKind::SuperTwisting, false, red),
            (ControllerKind::RobustSuperTwisting, true, green),
        ] {
            let mut c = draw_config(&opts, &draws[run]);
            c.saturation.model_effort = limits;
            let mut s = Scenario::new(c)?;
            s.set_record_skeleton(false);
            let rec = s.run_with(kind);
            traces.push((series(&s, &rec), color, rec.stopped.is_some()));
        }
        let panels: [Panel; 3] = [
            ("σ5 of the pose Jacobian", 1e-5, 10.0, |p| p.1),
            ("‖x3,ref‖∞ (rad/s)", 1e-1, 1e5, |p| p.2),
            ("max |τ| (N·m)", 1e-2, 1e3, |p| p.3),
        ];
        for (ri, (label, lo, hi, value)) in panels.iter().enumerate() {
            let area = &cols[ri * 2 + ci];
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .caption(format!("run {run}: {label}"), ("sans-serif", 15))
                .x_label_area_size(30)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..SPAN, (*lo..*hi).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .label_style(("sans-serif", 12))
                .light_line_style(RGBColor(240, 240, 240))
                .draw()?;
            for (pts, color, _) in &traces {
                chart.draw_series(LineSeries::new(
                    pts.iter().map(|p| (p.0, value(p).clamp(*lo, *hi))),
                    color.stroke_width(1),
                ))?;
            }
            if ri == 0 {
                // the paper controller's run ends where it diverged
                if let Some((pts, _, true)) = traces.first() {
                    if let Some(last) = pts.last() {
                        chart.draw_series(std::iter::once(Text::new(
                            format!("diverged at {:.3} s", last.0),
                            (last.0.min(SPAN - 0.35), 3.0),
                            ("sans-serif", 13).into_font().color(&red),
                        )))?;
                    }
                }
            }
        }
    }
    root.present()?;
    println!("wrote {out}");
    Ok(())
}
