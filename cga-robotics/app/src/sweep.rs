//! Monte-Carlo robustness study: the controllers over randomised plants, disturbances and
//! starts.
//!
//! Run `i` draws, from a generator seeded with `(seed, i)` (so a run does not depend on the
//! others or on the thread that runs it):
//!
//! * the plant's mass and inertia scales, each uniform in `[0.7, 1.3]`;
//! * a joint-acceleration disturbance `A sin(3t + φ)`, `A` uniform in `[0, 5]` rad/s², `φ` in
//!   `[0, 2π)`;
//! * the start offset from the exact IK solution, each joint uniform in `[−0.3, 0.3]` rad.
//!
//! Every selected controller ([`SweepOptions::controllers`], all of them by default) runs each
//! draw (the draws in parallel with rayon, each scenario built in its job and dropped after
//! it, so memory does not grow with the number of runs), with the base scenario's effort
//! limits; each gives a [`SweepRow`]: the parameters, RMS and max position and orientation
//! errors for `t ≥ 2 s`, the peak torque, the torque total variation per joint (the
//! chattering), the time at an effort limit and whether the run diverged. [`write_sweep_csv`] and [`write_sweep_plot`]
//! write `sweep.csv` (read back by [`read_sweep_csv`]) and `sweep.png` / `sweep.svg`;
//! [`sweep_table`] is the printed summary. [`crate::shard`] splits a sweep into shards for
//! several machines and merges their tables.

use crate::plot::PlotError;
use crate::shard::Shard;
use cga_robotics::record::RunRecord;
use cga_robotics::rng::Rng;
use cga_robotics::scenario::{ConfigError, ControllerKind, Scenario, ScenarioConfig};
use cga_robotics::simulation::DisturbanceKind;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why a sweep, or its table, failed.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The base scenario, or one draw of it, is not valid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Draw `run` is not valid (a draw's offset or plant makes the scenario fail).
    #[error("sweep draw {run}: {source}")]
    Draw {
        /// The draw index.
        run: usize,
        /// The failure.
        #[source]
        source: ConfigError,
    },
    /// `sweep.csv` could not be read or written.
    #[error("`{}`: {source}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The CSV or I/O error (with the line).
        #[source]
        source: csv::Error,
    },
    /// `sweep.csv` is not a sweep table (its header or a field).
    #[error("`{}`, line {line}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        message: String,
    },
}

/// The ranges the runs are drawn from.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRanges {
    /// Plant mass scale.
    pub mass_scale: (f64, f64),
    /// Plant inertia scale.
    pub inertia_scale: (f64, f64),
    /// Disturbance amplitude (rad/s²).
    pub disturbance_amplitude: (f64, f64),
    /// Disturbance frequency (rad/s), fixed.
    pub disturbance_frequency: f64,
    /// Largest start offset per joint (rad).
    pub offset: f64,
}

impl Default for SweepRanges {
    fn default() -> Self {
        SweepRanges {
            mass_scale: (0.7, 1.3),
            inertia_scale: (0.7, 1.3),
            disturbance_amplitude: (0.0, 5.0),
            disturbance_frequency: 3.0,
            offset: 0.3,
        }
    }
}

/// Options of [`run_sweep`].
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Number of randomised draws (each runs every selected controller).
    pub runs: usize,
    /// Simulated time per run (s).
    pub duration: f64,
    /// The master seed.
    pub seed: u64,
    /// The scenario every draw modifies (gains, reference, rates, robot…).
    pub base: ScenarioConfig,
    /// The ranges.
    pub ranges: SweepRanges,
    /// Only the draws of this shard (`None`: all of them); see [`crate::shard`].
    pub shard: Option<Shard>,
    /// The controllers each draw runs, in this order.
    pub controllers: Vec<ControllerKind>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            runs: 32,
            duration: 10.0,
            seed: 1,
            base: ScenarioConfig::default(),
            ranges: SweepRanges::default(),
            shard: None,
            controllers: ControllerKind::ALL.to_vec(),
        }
    }
}

/// The parameters of one draw.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepDraw {
    /// Draw index.
    pub run: usize,
    /// Plant mass scale.
    pub mass_scale: f64,
    /// Plant inertia scale.
    pub inertia_scale: f64,
    /// Disturbance amplitude (rad/s²).
    pub disturbance_amplitude: f64,
    /// Disturbance phase (rad).
    pub disturbance_phase: f64,
    /// Start offset (rad).
    pub offset: Vec<f64>,
}

/// One run of one controller.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The draw.
    pub draw: SweepDraw,
    /// The controller.
    pub controller: ControllerKind,
    /// RMS of `e_pos` for `t ≥ 2 s` (cm); NaN if the run ended before.
    pub rms_pos_cm: f64,
    /// Max of `e_pos` for `t ≥ 2 s` (cm).
    pub max_pos_cm: f64,
    /// RMS of `e_ang` for `t ≥ 2 s` (degrees).
    pub rms_ang_deg: f64,
    /// Max of `e_ang` for `t ≥ 2 s` (degrees).
    pub max_ang_deg: f64,
    /// Peak `|τ|` over the run and the joints (N·m).
    pub peak_tau: f64,
    /// Torque total variation per joint, `Σ_k |τ_j(k+1) − τ_j(k)|` (N·m).
    pub tau_total_variation: Vec<f64>,
    /// Time at an effort limit, summed over the joints (s).
    pub saturated_time: f64,
    /// Whether the run stopped early (divergence).
    pub diverged: bool,
    /// Why it stopped, if it did.
    pub stopped: Option<String>,
}

/// The draws of a sweep (deterministic in `opts.seed`).
pub fn sweep_draws(opts: &SweepOptions, n: usize) -> Vec<SweepDraw> {
    let r = &opts.ranges;
    (0..opts.runs)
        .map(|run| {
            let mut rng = Rng::stream(opts.seed, run as u64);
            SweepDraw {
                run,
                mass_scale: rng.uniform_in(r.mass_scale.0, r.mass_scale.1),
                inertia_scale: rng.uniform_in(r.inertia_scale.0, r.inertia_scale.1),
                disturbance_amplitude: rng
                    .uniform_in(r.disturbance_amplitude.0, r.disturbance_amplitude.1),
                disturbance_phase: rng.uniform_in(0.0, std::f64::consts::TAU),
                offset: (0..n)
                    .map(|_| rng.uniform_in(-r.offset, r.offset))
                    .collect(),
            }
        })
        .collect()
}

/// The configuration of one draw.
pub fn draw_config(opts: &SweepOptions, d: &SweepDraw) -> ScenarioConfig {
    let mut c = opts.base.clone();
    c.duration = opts.duration;
    c.mismatch.mass_scale = d.mass_scale;
    c.mismatch.inertia_scale = d.inertia_scale;
    c.disturbance.kind = DisturbanceKind::Acceleration;
    c.disturbance.amplitude = d.disturbance_amplitude;
    c.disturbance.frequency = opts.ranges.disturbance_frequency;
    c.disturbance.phase = d.disturbance_phase;
    c.initial.q = None;
    c.initial.offset = Some(d.offset.clone());
    // measurement noise (if the base has some) seeded per draw, so the sweep repeats
    c.seed = Some(Rng::stream(!opts.seed, d.run as u64).next_u64() >> 1);
    c
}

fn row_of(draw: &SweepDraw, controller: ControllerKind, rec: &RunRecord) -> SweepRow {
    let s = rec.summarize(0.02, 0.03);
    let (rms_pos_cm, max_pos_cm, rms_ang_deg, max_ang_deg) = match &s.after_2s {
        Some(a) => (a.rms_pos_cm, a.max_pos_cm, a.rms_ang_deg, a.max_ang_deg),
        None => (f64::NAN, f64::NAN, f64::NAN, f64::NAN),
    };
    SweepRow {
        draw: draw.clone(),
        controller,
        rms_pos_cm,
        max_pos_cm,
        rms_ang_deg,
        max_ang_deg,
        peak_tau: s.peak_tau_overall,
        tau_total_variation: s.tau_total_variation.clone(),
        saturated_time: s.saturated_time.iter().sum(),
        diverged: rec.stopped.is_some(),
        stopped: rec.stopped.clone(),
    }
}

/// Runs every draw (or every draw of `opts.shard`) with each of `opts.controllers`, in
/// parallel; `progress` is called after each simulation (from any thread). Rows come in draw
/// order, the controllers in `opts.controllers`' order. Each draw's
/// scenario is built in its job and dropped after it: memory holds the rows and one scenario
/// per thread, whatever `opts.runs`.
pub fn run_sweep(
    opts: &SweepOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<SweepRow>, SweepError> {
    if opts.runs == 0 {
        return Ok(Vec::new());
    }
    // The joint count and a validation of the base configuration.
    let probe = Scenario::new(ScenarioConfig {
        duration: opts.duration,
        ..opts.base.clone()
    })?;
    let n = probe.model().nq();
    drop(probe);
    let mut draws = sweep_draws(opts, n);
    if let Some(shard) = opts.shard {
        draws.retain(|d| shard.contains(d.run));
    }
    let per_draw = draws
        .par_iter()
        .map(|d| {
            let mut s = Scenario::new(draw_config(opts, d))
                .map_err(|source| SweepError::Draw { run: d.run, source })?;
            s.set_record_skeleton(false);
            Ok(opts
                .controllers
                .iter()
                .map(|&kind| {
                    let rec = s.run_with(kind);
                    progress();
                    row_of(d, kind, &rec)
                })
                .collect::<Vec<_>>())
        })
        .collect::<Result<Vec<_>, SweepError>>()?;
    Ok(per_draw.into_iter().flatten().collect())
}

/// The header of `sweep.csv` for `n` joints: `run,controller,mass_scale,inertia_scale,
/// disturbance_amplitude,disturbance_phase,offset1..offsetn,rms_pos_cm,max_pos_cm,rms_ang_deg,
/// max_ang_deg,peak_tau,tv1..tvn,saturated_time,diverged,stopped` (`tv`: the torque total
/// variation per joint, N·m; `saturated_time`: s at an effort limit, all joints).
pub fn sweep_csv_header(n: usize) -> Vec<String> {
    let mut h: Vec<String> = [
        "run",
        "controller",
        "mass_scale",
        "inertia_scale",
        "disturbance_amplitude",
        "disturbance_phase",
    ]
    .map(String::from)
    .to_vec();
    h.extend((1..=n).map(|j| format!("offset{j}")));
    h.extend(
        [
            "rms_pos_cm",
            "max_pos_cm",
            "rms_ang_deg",
            "max_ang_deg",
            "peak_tau",
        ]
        .map(String::from),
    );
    h.extend((1..=n).map(|j| format!("tv{j}")));
    h.extend(["saturated_time", "diverged", "stopped"].map(String::from));
    h
}

/// Writes `sweep.csv`: one row per run and controller (header [`sweep_csv_header`], every
/// number at full round-trip precision, `stopped` empty for a run that completed). The file
/// is written whole or not at all (a temporary file beside it, renamed when complete).
pub fn write_sweep_csv(path: &Path, rows: &[SweepRow]) -> Result<(), SweepError> {
    let err = |source| SweepError::Csv {
        path: path.to_path_buf(),
        source,
    };
    crate::write_atomically(
        path,
        |tmp| write_rows(tmp, rows).map_err(err),
        |e| err(e.into()),
    )
}

fn write_rows(path: &Path, rows: &[SweepRow]) -> Result<(), csv::Error> {
    let n = rows.first().map_or(0, |r| r.draw.offset.len());
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(sweep_csv_header(n))?;
    for r in rows {
        let d = &r.draw;
        let mut rec: Vec<String> = vec![d.run.to_string(), r.controller.to_string()];
        rec.extend(
            [
                d.mass_scale,
                d.inertia_scale,
                d.disturbance_amplitude,
                d.disturbance_phase,
            ]
            .iter()
            .chain(&d.offset)
            .chain(&[
                r.rms_pos_cm,
                r.max_pos_cm,
                r.rms_ang_deg,
                r.max_ang_deg,
                r.peak_tau,
            ])
            .chain(&r.tau_total_variation)
            .chain(&[r.saturated_time])
            .map(|x| x.to_string()),
        );
        rec.push(r.diverged.to_string());
        rec.push(r.stopped.clone().unwrap_or_default());
        w.write_record(&rec)?;
    }
    w.flush()?;
    Ok(())
}

/// Reads a `sweep.csv` written by [`write_sweep_csv`]: the header must be
/// [`sweep_csv_header`]`(n)` for some `n`; every field is checked.
pub fn read_sweep_csv(path: &Path) -> Result<Vec<SweepRow>, SweepError> {
    let err = |source| SweepError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let parse = |line: u64, message: String| SweepError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .map_err(err)?;
    let header: Vec<String> = r.headers().map_err(err)?.iter().map(String::from).collect();
    let fixed = sweep_csv_header(0).len();
    let n = header.len().saturating_sub(fixed) / 2;
    let expected = sweep_csv_header(n);
    if header != expected {
        return Err(parse(
            1,
            format!(
                "unexpected header `{}`, expected `{}`",
                header.join(","),
                expected.join(",")
            ),
        ));
    }
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(err)?;
        let line = rec.position().map_or(0, |p| p.line());
        let num = |c: usize| -> Result<f64, SweepError> {
            rec[c].parse().map_err(|_| {
                parse(
                    line,
                    format!("column `{}`: `{}` is not a number", expected[c], &rec[c]),
                )
            })
        };
        let run = rec[0]
            .parse()
            .map_err(|_| parse(line, format!("column `run`: `{}` is not an index", &rec[0])))?;
        let controller = ControllerKind::from_name(&rec[1]).ok_or_else(|| {
            let names: Vec<&str> = ControllerKind::ALL.iter().map(|k| k.as_str()).collect();
            parse(
                line,
                format!(
                    "column `controller`: `{}`, expected one of {}",
                    &rec[1],
                    names.join(", ")
                ),
            )
        })?;
        let offset = (0..n).map(|j| num(6 + j)).collect::<Result<_, _>>()?;
        let k = 6 + n;
        let tau_total_variation = (0..n).map(|j| num(k + 5 + j)).collect::<Result<_, _>>()?;
        let saturated_time = num(k + 5 + n)?;
        let diverged = match &rec[k + 6 + n] {
            "true" => true,
            "false" => false,
            other => {
                return Err(parse(
                    line,
                    format!("column `diverged`: `{other}`, expected true or false"),
                ))
            }
        };
        rows.push(SweepRow {
            draw: SweepDraw {
                run,
                mass_scale: num(2)?,
                inertia_scale: num(3)?,
                disturbance_amplitude: num(4)?,
                disturbance_phase: num(5)?,
                offset,
            },
            controller,
            rms_pos_cm: num(k)?,
            max_pos_cm: num(k + 1)?,
            rms_ang_deg: num(k + 2)?,
            max_ang_deg: num(k + 3)?,
            peak_tau: num(k + 4)?,
            tau_total_variation,
            saturated_time,
            diverged,
            stopped: Some(rec[k + 7 + n].to_owned()).filter(|s| !s.is_empty()),
        });
    }
    Ok(rows)
}

/// Median, quartiles and extremes of the finite values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Number of finite values.
    pub count: usize,
    /// Smallest.
    pub min: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Largest.
    pub max: f64,
}

impl Spread {
    /// The spread of the finite values of `v` (`None` if there is none).
    pub fn of(v: impl IntoIterator<Item = f64>) -> Option<Spread> {
        let mut v: Vec<f64> = v.into_iter().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let x = p * (v.len() - 1) as f64;
            let (i, f) = (x.floor() as usize, x.fract());
            if i + 1 < v.len() {
                v[i] * (1.0 - f) + v[i + 1] * f
            } else {
                v[i]
            }
        };
        Some(Spread {
            count: v.len(),
            min: v[0],
            q1: q(0.25),
            median: q(0.5),
            q3: q(0.75),
            max: v[v.len() - 1],
        })
    }
}

/// The printed table: per controller, the spread of the errors after 2 s, the peak torque
/// and the number of diverged runs; then per controller the median torque total variation
/// per joint (the chattering) and how many runs reached an effort limit, for how long.
pub fn sweep_table(rows: &[SweepRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<22} {:>5} {:>8}   {:>23}   {:>23}   {:>9}   {:>9}",
        "controller",
        "runs",
        "diverged",
        "max e_pos t≥2s (cm)",
        "max e_ang t≥2s (°)",
        "rms e_pos",
        "peak |τ|"
    );
    let _ = writeln!(
        s,
        "{:<22} {:>5} {:>8}   {:>11} {:>11}   {:>11} {:>11}   {:>9}   {:>9}",
        "", "", "", "median", "worst", "median", "worst", "median", "worst"
    );
    let kinds: Vec<ControllerKind> = ControllerKind::ALL
        .into_iter()
        .filter(|k| rows.iter().any(|r| r.controller == *k))
        .collect();
    let f = |x: Option<Spread>, g: fn(&Spread) -> f64| {
        x.map_or("-".to_owned(), |x| format!("{:.3e}", g(&x)))
    };
    for &kind in &kinds {
        let sel: Vec<&SweepRow> = rows.iter().filter(|r| r.controller == kind).collect();
        let ok = || sel.iter().filter(|r| !r.diverged);
        let div = sel.len() - ok().count();
        let p = Spread::of(ok().map(|r| r.max_pos_cm));
        let a = Spread::of(ok().map(|r| r.max_ang_deg));
        let rp = Spread::of(ok().map(|r| r.rms_pos_cm));
        let t = Spread::of(ok().map(|r| r.peak_tau));
        let _ = writeln!(
            s,
            "{:<22} {:>5} {:>8}   {:>11} {:>11}   {:>11} {:>11}   {:>9}   {:>9}",
            kind.as_str(),
            sel.len(),
            div,
            f(p, |x| x.median),
            f(p, |x| x.max),
            f(a, |x| x.median),
            f(a, |x| x.max),
            f(rp, |x| x.median),
            t.map_or("-".to_owned(), |x| format!("{:.3}", x.max)),
        );
    }
    let _ = writeln!(
        s,
        "\ntorque total variation per joint (N·m), median over the completed runs; runs at an \
         effort limit"
    );
    for &kind in &kinds {
        let sel: Vec<&SweepRow> = rows.iter().filter(|r| r.controller == kind).collect();
        let n = sel.first().map_or(0, |r| r.tau_total_variation.len());
        let tv: Vec<String> = (0..n)
            .map(|j| {
                let sp = Spread::of(
                    sel.iter()
                        .filter(|r| !r.diverged)
                        .map(|r| r.tau_total_variation[j]),
                );
                sp.map_or("-".to_owned(), |x| format!("{:.3e}", x.median))
            })
            .collect();
        let hit: Vec<f64> = sel
            .iter()
            .map(|r| r.saturated_time)
            .filter(|t| *t > 0.0)
            .collect();
        let longest = hit.iter().copied().fold(0.0_f64, f64::max);
        let _ = writeln!(
            s,
            "{:<22} [{}]; {} of {} runs reached a limit{}",
            kind.as_str(),
            tv.join(", "),
            hit.len(),
            sel.len(),
            if hit.is_empty() {
                String::new()
            } else {
                format!(" (longest {longest:.3} s, all joints)")
            }
        );
    }
    s
}

// ---------------------------------------------------------------------------------------------
// The figure
// ---------------------------------------------------------------------------------------------

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

const FONT: &str = crate::plot::FONT;

fn ensure_font() -> Result<(), PlotError> {
    crate::plot::glyph_font().map(|_| ())
}

/// A tick label with at most 3 significant digits, plain decimal from 1e-3 to 1e4.
fn tick(y: f64) -> String {
    let a = y.abs();
    if y == 0.0 || !(1e-3..1e4).contains(&a) {
        return format!("{y:.0e}");
    }
    let digits = (2 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{y:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// One colour per [`ControllerKind::ALL`] entry.
const COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];

fn color_of(kind: ControllerKind) -> RGBColor {
    let i = ControllerKind::ALL.iter().position(|k| *k == kind);
    COLORS[i.unwrap_or(0) % COLORS.len()]
}

type PanelValue = fn(&SweepRow) -> f64;

fn draw_sweep<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rows: &[SweepRow],
    scale: u32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e;
    let px = |v: u32| v * scale;
    root.fill(&WHITE).map_err(err)?;
    let runs = rows
        .iter()
        .map(|r| r.draw.run)
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    let (title, body) = root.split_vertically(px(56));
    title
        .draw(&Text::new(
            format!(
                "Monte-Carlo robustness: {runs} randomised runs (plant masses/inertias ×0.7–1.3, \
                 disturbance 0–5 sin(3t + φ) rad/s², start ±0.3 rad)"
            ),
            (px(20) as i32, px(18) as i32),
            (FONT, px(17) as f64).into_font(),
        ))
        .map_err(err)?;
    let kinds: Vec<ControllerKind> = ControllerKind::ALL
        .into_iter()
        .filter(|k| rows.iter().any(|r| r.controller == *k))
        .collect();
    let panels = body.split_evenly((2, 2));
    let specs: [(&str, PanelValue); 4] = [
        ("max position error, t ≥ 2 s (cm)", |r| r.max_pos_cm),
        ("max orientation error, t ≥ 2 s (°)", |r| r.max_ang_deg),
        ("peak |τ| (N·m)", |r| r.peak_tau),
        ("torque total variation, sum over the joints (N·m)", |r| {
            r.tau_total_variation.iter().sum()
        }),
    ];
    for (area, (label, value)) in panels.iter().zip(specs) {
        let vals: Vec<f64> = rows
            .iter()
            .filter(|r| !r.diverged)
            .map(value)
            .filter(|v| v.is_finite() && *v > 0.0)
            .collect();
        let (lo, hi) = vals
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(a, b), &v| (a.min(v), b.max(v)));
        let (lo, hi) = if vals.is_empty() {
            (1e-3, 1.0)
        } else {
            (lo / 1.6, hi * 1.6)
        };
        let mut chart = ChartBuilder::on(area)
            .margin(px(12))
            .caption(label, (FONT, px(15) as f64))
            .x_label_area_size(px(46))
            .y_label_area_size(px(70))
            .build_cartesian_2d(0.0..kinds.len().max(1) as f64, (lo..hi).log_scale())
            .map_err(err)?;
        let names: Vec<String> = kinds
            .iter()
            .map(|k| {
                let div = rows
                    .iter()
                    .filter(|r| r.controller == *k && r.diverged)
                    .count();
                if div > 0 {
                    format!("{k} ({div} diverged)")
                } else {
                    k.to_string()
                }
            })
            .collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_label_formatter(&|y: &f64| tick(*y))
            .label_style((FONT, px(12) as f64))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(220, 220, 220))
            .draw()
            .map_err(err)?;
        // the controller names under their boxes (root coordinates)
        for (ci, name) in names.iter().enumerate() {
            let (x, y) = chart.backend_coord(&(ci as f64 + 0.5, lo));
            root.draw(&Text::new(
                name.clone(),
                (x, y + px(12) as i32),
                (FONT, px(14) as f64)
                    .into_font()
                    .color(&color_of(kinds[ci]))
                    .pos(Pos::new(HPos::Center, VPos::Top)),
            ))
            .map_err(err)?;
        }
        for (ci, kind) in kinds.iter().enumerate() {
            let c = color_of(*kind);
            let xc = ci as f64 + 0.5;
            let pts: Vec<(usize, f64)> = rows
                .iter()
                .filter(|r| r.controller == *kind && !r.diverged)
                .map(|r| (r.draw.run, value(r)))
                .filter(|(_, v)| v.is_finite() && *v > 0.0)
                .collect();
            if let Some(sp) = Spread::of(pts.iter().map(|p| p.1)) {
                let (w, ww) = (0.28, 0.12);
                chart
                    .draw_series([
                        Rectangle::new([(xc - w, sp.q1), (xc + w, sp.q3)], c.mix(0.15).filled()),
                        Rectangle::new([(xc - w, sp.q1), (xc + w, sp.q3)], c.stroke_width(px(2))),
                    ])
                    .map_err(err)?;
                chart
                    .draw_series([
                        PathElement::new(
                            vec![(xc - w, sp.median), (xc + w, sp.median)],
                            c.stroke_width(px(3)),
                        ),
                        PathElement::new(vec![(xc, sp.q3), (xc, sp.max)], c.stroke_width(px(1))),
                        PathElement::new(vec![(xc, sp.q1), (xc, sp.min)], c.stroke_width(px(1))),
                        PathElement::new(
                            vec![(xc - ww, sp.max), (xc + ww, sp.max)],
                            c.stroke_width(px(1)),
                        ),
                        PathElement::new(
                            vec![(xc - ww, sp.min), (xc + ww, sp.min)],
                            c.stroke_width(px(1)),
                        ),
                    ])
                    .map_err(err)?;
            }
            // strip: deterministic jitter from the run index
            chart
                .draw_series(pts.iter().map(|&(run, v)| {
                    let j = (Rng::stream(3, run as u64).uniform() - 0.5) * 0.4;
                    Circle::new((xc + j, v), px(3), c.mix(0.55).filled())
                }))
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Writes `sweep.png` and `sweep.svg` into `dir`: per panel (max position error, max
/// orientation error for `t ≥ 2 s`, peak torque, torque total variation) a box (quartiles, median, extremes) and the
/// runs as points, per controller, log scale. Returns the files written; each is written
/// whole or not at all, like [`write_sweep_csv`].
pub fn write_sweep_plot(dir: &Path, rows: &[SweepRow]) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let (w, h) = (1500_u32, 1000_u32);
    let draw_err = |path: &Path, e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let io_err = |path: &Path| {
        let path = path.to_path_buf();
        move |e: std::io::Error| PlotError::Draw {
            message: e.to_string(),
            path,
        }
    };
    let png = dir.join("sweep.png");
    crate::write_atomically(
        &png,
        |tmp| {
            let root = BitMapBackend::new(tmp, (w, h)).into_drawing_area();
            draw_sweep(&root, rows, 1).map_err(|e| draw_err(&png, &e))
        },
        io_err(&png),
    )?;
    let svg = dir.join("sweep.svg");
    crate::write_atomically(
        &svg,
        |tmp| {
            let root = SVGBackend::new(tmp, (w, h)).into_drawing_area();
            draw_sweep(&root, rows, 1).map_err(|e| draw_err(&svg, &e))
        },
        io_err(&svg),
    )?;
    Ok(vec![png, svg])
}
