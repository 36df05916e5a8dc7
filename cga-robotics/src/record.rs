//! The record of one simulation run, its CSV form and its summary statistics.
//!
//! The simulation fills a [`RunRecord`] one [`Sample`] per controller step; this module turns a
//! finished record into files and numbers:
//!
//! * [`RunRecord::write_csv`] / [`RunRecord::read_csv`]: one row per sample, full (round-trip)
//!   precision, header `t,q1..qn,qd1..qdn,tau1..taun,x,y,z,dx,dy,dz,x_ref,y_ref,z_ref,dx_ref,
//!   dy_ref,dz_ref,e_pos,e_ang,s1..sn,mu1..mun` (see [`csv_header`]);
//! * [`RunRecord::summarize`]: settling time, error statistics after settling and after 2 s, peak
//!   torques, torque total variation (a chattering measure), joint-limit violations ([`Summary`],
//!   serialisable with serde and printable with `Display`).
//!
//! Units follow the paper: time in s, joint angles in rad, rates in rad/s, torques in N·m,
//! positions in cm, the orientation error in degrees.

use std::fmt;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;

/// Errors of the record module. Every variant that concerns a file names the file.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be created, read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The CSV file is not a run record (bad header, wrong field count, unparsable number).
    #[error("{}:{line}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The record's vectors disagree in length (a field filled by hand went wrong).
    #[error("inconsistent run record: {0}")]
    Inconsistent(String),
}

/// One instant of a run: the entries of a [`RunRecord`] row.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Joint positions (rad), `joints` entries.
    pub q: Vec<f64>,
    /// Joint rates (rad/s), `joints` entries.
    pub qd: Vec<f64>,
    /// Joint torques (N·m), `joints` entries.
    pub tau: Vec<f64>,
    /// Tool point (cm).
    pub pos: [f64; 3],
    /// Unit direction of the tool line.
    pub dir: [f64; 3],
    /// Reference tool point (cm).
    pub pos_ref: [f64; 3],
    /// Reference unit direction.
    pub dir_ref: [f64; 3],
    /// Position error `|pos − pos_ref|` (cm).
    pub e_pos: f64,
    /// Angle between `dir` and `dir_ref` (degrees).
    pub e_ang: f64,
    /// Sliding variable, `joints` entries.
    pub s: Vec<f64>,
    /// Super-twisting integral state, `joints` entries.
    pub mu: Vec<f64>,
    /// Stick figure in cm: base, the joint points along the chain, the tool point.
    /// May be empty (then the figures show the tool point only).
    pub skeleton: Vec<[f64; 3]>,
}

/// Everything recorded during one run, one entry per controller step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunRecord {
    /// Number of joints `n`.
    pub joints: usize,
    /// Time (s), at the controller rate.
    pub t: Vec<f64>,
    /// Joint positions (rad), `n` entries per sample.
    pub q: Vec<Vec<f64>>,
    /// Joint rates (rad/s), `n` entries per sample.
    pub qd: Vec<Vec<f64>>,
    /// Joint torques (N·m), `n` entries per sample.
    pub tau: Vec<Vec<f64>>,
    /// Tool point (cm).
    pub pos: Vec<[f64; 3]>,
    /// Unit direction of the tool line.
    pub dir: Vec<[f64; 3]>,
    /// Reference tool point (cm).
    pub pos_ref: Vec<[f64; 3]>,
    /// Reference unit direction.
    pub dir_ref: Vec<[f64; 3]>,
    /// Position error `|pos − pos_ref|` (cm).
    pub e_pos: Vec<f64>,
    /// Angle between `dir` and `dir_ref` (degrees).
    pub e_ang: Vec<f64>,
    /// Sliding variable, `n` entries per sample.
    pub s: Vec<Vec<f64>>,
    /// Super-twisting integral state, `n` entries per sample.
    pub mu: Vec<Vec<f64>>,
    /// Per sample, the stick figure's points in cm: base, joint points along the chain, tool
    /// point. Either empty (not recorded, e.g. after [`RunRecord::read_csv`]) or one entry per
    /// sample.
    pub skeleton: Vec<Vec<[f64; 3]>>,
    /// Joint limits (rad) `(lower, upper)`, if the model has them.
    pub limits: Option<Vec<(f64, f64)>>,
    /// Why the run stopped early (divergence, non-finite state); `None` if it completed.
    pub stopped: Option<String>,
}

/// The CSV header for `n` joints:
/// `t,q1..qn,qd1..qdn,tau1..taun,x,y,z,dx,dy,dz,x_ref,y_ref,z_ref,dx_ref,dy_ref,dz_ref,e_pos,e_ang,s1..sn,mu1..mun`
/// with every indexed name spelled out (`q1,q2,…`).
pub fn csv_header(n: usize) -> String {
    let mut cols: Vec<String> = vec!["t".into()];
    for name in ["q", "qd", "tau"] {
        cols.extend((1..=n).map(|i| format!("{name}{i}")));
    }
    cols.extend(
        [
            "x", "y", "z", "dx", "dy", "dz", "x_ref", "y_ref", "z_ref", "dx_ref", "dy_ref",
            "dz_ref", "e_pos", "e_ang",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    for name in ["s", "mu"] {
        cols.extend((1..=n).map(|i| format!("{name}{i}")));
    }
    cols.join(",")
}

/// Number of CSV columns for `n` joints.
fn csv_columns(n: usize) -> usize {
    1 + 3 * n + 14 + 2 * n
}

/// Writes `x` so that parsing it back gives the same `f64` bit for bit (Rust's float
/// formatting is shortest round-trip); plain decimal in the usual range, exponent form for very
/// small or very large magnitudes so that rows stay short.
fn push_f64(out: &mut String, x: f64) {
    use fmt::Write as _;
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
}

impl RunRecord {
    /// An empty record for an arm with `joints` joints.
    pub fn new(joints: usize) -> Self {
        Self {
            joints,
            ..Self::default()
        }
    }

    /// An empty record with room for `capacity` samples.
    pub fn with_capacity(joints: usize, capacity: usize) -> Self {
        Self {
            joints,
            t: Vec::with_capacity(capacity),
            q: Vec::with_capacity(capacity),
            qd: Vec::with_capacity(capacity),
            tau: Vec::with_capacity(capacity),
            pos: Vec::with_capacity(capacity),
            dir: Vec::with_capacity(capacity),
            pos_ref: Vec::with_capacity(capacity),
            dir_ref: Vec::with_capacity(capacity),
            e_pos: Vec::with_capacity(capacity),
            e_ang: Vec::with_capacity(capacity),
            s: Vec::with_capacity(capacity),
            mu: Vec::with_capacity(capacity),
            skeleton: Vec::with_capacity(capacity),
            limits: None,
            stopped: None,
        }
    }

    /// Appends one sample.
    ///
    /// # Panics
    /// If `q`, `qd`, `tau`, `s` or `mu` do not have `joints` entries (a programming error of the
    /// caller; a record filled field by field is checked by [`RunRecord::validate`] instead).
    pub fn push(&mut self, sample: Sample) {
        let n = self.joints;
        for (name, v) in [
            ("q", &sample.q),
            ("qd", &sample.qd),
            ("tau", &sample.tau),
            ("s", &sample.s),
            ("mu", &sample.mu),
        ] {
            assert_eq!(
                v.len(),
                n,
                "RunRecord::push: `{name}` has {} entries, the record has {n} joints",
                v.len()
            );
        }
        let Sample {
            t,
            q,
            qd,
            tau,
            pos,
            dir,
            pos_ref,
            dir_ref,
            e_pos,
            e_ang,
            s,
            mu,
            skeleton,
        } = sample;
        // Keep `skeleton` either empty or one entry per sample.
        if !skeleton.is_empty() && self.skeleton.len() < self.t.len() {
            self.skeleton.resize(self.t.len(), Vec::new());
        }
        if !skeleton.is_empty() || !self.skeleton.is_empty() {
            self.skeleton.push(skeleton);
        }
        self.t.push(t);
        self.q.push(q);
        self.qd.push(qd);
        self.tau.push(tau);
        self.pos.push(pos);
        self.dir.push(dir);
        self.pos_ref.push(pos_ref);
        self.dir_ref.push(dir_ref);
        self.e_pos.push(e_pos);
        self.e_ang.push(e_ang);
        self.s.push(s);
        self.mu.push(mu);
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the record holds no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The sample at index `k` (cloned), `None` past the end (or if some vector is short).
    pub fn sample(&self, k: usize) -> Option<Sample> {
        Some(Sample {
            t: *self.t.get(k)?,
            q: self.q.get(k)?.clone(),
            qd: self.qd.get(k)?.clone(),
            tau: self.tau.get(k)?.clone(),
            pos: *self.pos.get(k)?,
            dir: *self.dir.get(k)?,
            pos_ref: *self.pos_ref.get(k)?,
            dir_ref: *self.dir_ref.get(k)?,
            e_pos: *self.e_pos.get(k)?,
            e_ang: *self.e_ang.get(k)?,
            s: self.s.get(k)?.clone(),
            mu: self.mu.get(k)?.clone(),
            skeleton: self.skeleton.get(k).cloned().unwrap_or_default(),
        })
    }

    /// Checks that every per-sample vector has one entry per sample, that the per-joint rows have
    /// `joints` entries, that `skeleton` is empty or complete and that `limits` (if any) has one
    /// pair per joint.
    pub fn validate(&self) -> Result<(), RecordError> {
        let len = self.t.len();
        let n = self.joints;
        let lens = [
            ("q", self.q.len()),
            ("qd", self.qd.len()),
            ("tau", self.tau.len()),
            ("pos", self.pos.len()),
            ("dir", self.dir.len()),
            ("pos_ref", self.pos_ref.len()),
            ("dir_ref", self.dir_ref.len()),
            ("e_pos", self.e_pos.len()),
            ("e_ang", self.e_ang.len()),
            ("s", self.s.len()),
            ("mu", self.mu.len()),
        ];
        for (name, l) in lens {
            if l != len {
                return Err(RecordError::Inconsistent(format!(
                    "`{name}` has {l} samples, `t` has {len}"
                )));
            }
        }
        if !self.skeleton.is_empty() && self.skeleton.len() != len {
            return Err(RecordError::Inconsistent(format!(
                "`skeleton` has {} samples, `t` has {len}",
                self.skeleton.len()
            )));
        }
        for (name, rows) in [
            ("q", &self.q),
            ("qd", &self.qd),
            ("tau", &self.tau),
            ("s", &self.s),
            ("mu", &self.mu),
        ] {
            if let Some((k, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != n) {
                return Err(RecordError::Inconsistent(format!(
                    "`{name}` at sample {k} has {} entries, the record has {n} joints",
                    row.len()
                )));
            }
        }
        if let Some(l) = &self.limits {
            if l.len() != n {
                return Err(RecordError::Inconsistent(format!(
                    "`limits` has {} entries, the record has {n} joints",
                    l.len()
                )));
            }
        }
        Ok(())
    }

    /// Writes the record as CSV (header [`csv_header`], one row per sample, every number in
    /// round-trip precision). `skeleton`, `limits` and `stopped` are not part of the CSV.
    pub fn write_csv(&self, path: impl AsRef<Path>) -> Result<(), RecordError> {
        let path = path.as_ref();
        self.validate()?;
        let io = |source| RecordError::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = File::create(path).map_err(io)?;
        let mut w = BufWriter::new(file);
        writeln!(w, "{}", csv_header(self.joints)).map_err(io)?;
        let mut line = String::with_capacity(64 * csv_columns(self.joints));
        for k in 0..self.len() {
            line.clear();
            push_f64(&mut line, self.t[k]);
            let mut put = |x: f64| {
                line.push(',');
                push_f64(&mut line, x);
            };
            self.q[k].iter().for_each(|&x| put(x));
            self.qd[k].iter().for_each(|&x| put(x));
            self.tau[k].iter().for_each(|&x| put(x));
            for v in [self.pos[k], self.dir[k], self.pos_ref[k], self.dir_ref[k]] {
                v.iter().for_each(|&x| put(x));
            }
            put(self.e_pos[k]);
            put(self.e_ang[k]);
            self.s[k].iter().for_each(|&x| put(x));
            self.mu[k].iter().for_each(|&x| put(x));
            line.push('\n');
            w.write_all(line.as_bytes()).map_err(io)?;
        }
        w.flush().map_err(io)?;
        Ok(())
    }

    /// Reads a CSV written by [`RunRecord::write_csv`]. The number of joints is taken from the
    /// header, which must be exactly [`csv_header`]`(n)` for some `n`. `skeleton` is left empty,
    /// `limits` and `stopped` are `None`. Blank lines (e.g. a trailing one) are skipped.
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Self, RecordError> {
        let path = path.as_ref();
        let io = |source| RecordError::Io {
            path: path.to_path_buf(),
            source,
        };
        let parse_err = |line: usize, message: String| RecordError::Parse {
            path: path.to_path_buf(),
            line,
            message,
        };
        let file = File::open(path).map_err(io)?;
        let mut lines = BufReader::new(file).lines();
        let header = match lines.next() {
            Some(h) => h.map_err(io)?,
            None => return Err(parse_err(1, "empty file: no header".into())),
        };
        let header = header.trim_end_matches('\r');
        let ncols = header.split(',').count();
        // 15 + 5 n columns.
        let n = if ncols >= 15 && (ncols - 15) % 5 == 0 {
            (ncols - 15) / 5
        } else {
            return Err(parse_err(
                1,
                format!("header has {ncols} columns; a run record has 15 + 5 n"),
            ));
        };
        let expected = csv_header(n);
        if header != expected {
            return Err(parse_err(
                1,
                format!("unexpected header `{header}`, expected `{expected}`"),
            ));
        }
        let mut rec = RunRecord::new(n);
        let mut row = Vec::with_capacity(ncols);
        for (i, l) in lines.enumerate() {
            let lineno = i + 2;
            let l = l.map_err(io)?;
            let l = l.trim_end_matches('\r');
            if l.trim().is_empty() {
                continue;
            }
            row.clear();
            for (c, field) in l.split(',').enumerate() {
                let v: f64 = field.trim().parse().map_err(|_| {
                    parse_err(
                        lineno,
                        format!(
                            "column {} (`{}`): `{field}` is not a number",
                            c + 1,
                            expected.split(',').nth(c).unwrap_or("?")
                        ),
                    )
                })?;
                row.push(v);
            }
            if row.len() != ncols {
                return Err(parse_err(
                    lineno,
                    format!("{} fields, the header has {ncols}", row.len()),
                ));
            }
            let mut it = row.iter().copied();
            let mut take = |m: usize| -> Vec<f64> { it.by_ref().take(m).collect() };
            let t = take(1)[0];
            let q = take(n);
            let qd = take(n);
            let tau = take(n);
            let mut v3 = || {
                let v = take(3);
                [v[0], v[1], v[2]]
            };
            let pos = v3();
            let dir = v3();
            let pos_ref = v3();
            let dir_ref = v3();
            let e = take(2);
            let s = take(n);
            let mu = take(n);
            rec.push(Sample {
                t,
                q,
                qd,
                tau,
                pos,
                dir,
                pos_ref,
                dir_ref,
                e_pos: e[0],
                e_ang: e[1],
                s,
                mu,
                skeleton: Vec::new(),
            });
        }
        Ok(rec)
    }

    /// Summary statistics of the run; see [`Summary`] for the definitions.
    ///
    /// `settle_tol_pos_cm` and `settle_tol_ang_deg` are the tolerances of the settling time: the
    /// run has settled at the first sample time from which on every sample has
    /// `e_pos < settle_tol_pos_cm` and `e_ang < settle_tol_ang_deg`.
    ///
    /// Never panics: on an inconsistent record the statistics cover the samples that every
    /// vector has.
    pub fn summarize(&self, settle_tol_pos_cm: f64, settle_tol_ang_deg: f64) -> Summary {
        let n = self.joints;
        let len = [
            self.t.len(),
            self.e_pos.len(),
            self.e_ang.len(),
            self.tau.len(),
            self.q.len(),
        ]
        .into_iter()
        .min()
        .unwrap_or(0);
        let t = &self.t[..len];
        let (e_pos, e_ang) = (&self.e_pos[..len], &self.e_ang[..len]);
        let duration = if len > 1 { t[len - 1] - t[0] } else { 0.0 };

        // Settling: the last sample outside the tolerances (NaN counts as outside).
        let inside = |k: usize| e_pos[k] < settle_tol_pos_cm && e_ang[k] < settle_tol_ang_deg;
        let settle_index = if len == 0 || self.stopped.is_some() {
            None
        } else {
            match (0..len).rev().find(|&k| !inside(k)) {
                None => Some(0),
                Some(k) if k + 1 < len => Some(k + 1),
                Some(_) => None,
            }
        };
        let settling_time = settle_index.map(|k| t[k]);
        let after_settling = settle_index.and_then(|k| ErrorStats::over(t, e_pos, e_ang, k));
        let after_2s = t
            .iter()
            .position(|&x| x >= 2.0)
            .and_then(|k| ErrorStats::over(t, e_pos, e_ang, k));

        let tau_at = |k: usize, j: usize| self.tau[k].get(j).copied().unwrap_or(f64::NAN);
        let mut peak_tau = vec![0.0_f64; n];
        let mut tau_total_variation = vec![0.0_f64; n];
        for j in 0..n {
            let mut peak = 0.0_f64;
            let mut tv = 0.0_f64;
            for k in 0..len {
                let a = tau_at(k, j).abs();
                // Propagates NaN: a non-finite torque is not hidden.
                if a > peak || a.is_nan() {
                    peak = a;
                }
                if k + 1 < len {
                    tv += (tau_at(k + 1, j) - tau_at(k, j)).abs();
                }
            }
            peak_tau[j] = peak;
            tau_total_variation[j] = tv;
        }
        let peak_tau_overall =
            peak_tau
                .iter()
                .fold(0.0_f64, |m, &x| if x > m || x.is_nan() { x } else { m });
        let peak_tau_joint = peak_tau
            .iter()
            .position(|&x| x == peak_tau_overall || x.is_nan())
            .filter(|_| n > 0 && len > 0)
            .map(|j| j + 1);

        let limit_violations = self.limits.as_ref().map(|lims| {
            let mut v: Vec<LimitViolation> = Vec::new();
            for (j, &(lower, upper)) in lims.iter().enumerate().take(n) {
                let hit = (0..len).find_map(|k| {
                    let x = self.q[k].get(j).copied()?;
                    (x < lower || x > upper).then_some((k, x))
                });
                if let Some((k, x)) = hit {
                    v.push(LimitViolation {
                        joint: j + 1,
                        time: t[k],
                        value: x,
                        lower,
                        upper,
                    });
                }
            }
            v.sort_by(|a, b| a.time.total_cmp(&b.time).then(a.joint.cmp(&b.joint)));
            v
        });

        Summary {
            joints: n,
            samples: len,
            duration,
            stopped: self.stopped.clone(),
            settle_tol_pos_cm,
            settle_tol_ang_deg,
            settling_time,
            after_settling,
            after_2s,
            final_e_pos_cm: e_pos.last().copied(),
            final_e_ang_deg: e_ang.last().copied(),
            max_e_pos_cm: max_abs(e_pos),
            max_e_ang_deg: max_abs(e_ang),
            peak_tau,
            peak_tau_overall,
            peak_tau_joint,
            tau_total_variation,
            limit_violations,
        }
    }
}

/// Largest `|x|`, NaN if any is NaN, `None` if empty.
fn max_abs(x: &[f64]) -> Option<f64> {
    if x.is_empty() {
        return None;
    }
    Some(x.iter().fold(0.0_f64, |m, &v| {
        if m.is_nan() || v.is_nan() {
            f64::NAN
        } else {
            m.max(v.abs())
        }
    }))
}

/// Error statistics over the samples from some time on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorStats {
    /// First sample time included (s).
    pub from: f64,
    /// Number of samples included.
    pub samples: usize,
    /// RMS of `e_pos` (cm): `sqrt(mean(e_pos²))`.
    pub rms_pos_cm: f64,
    /// Max of `e_pos` (cm).
    pub max_pos_cm: f64,
    /// RMS of `e_ang` (degrees).
    pub rms_ang_deg: f64,
    /// Max of `e_ang` (degrees).
    pub max_ang_deg: f64,
}

impl ErrorStats {
    fn over(t: &[f64], e_pos: &[f64], e_ang: &[f64], from: usize) -> Option<Self> {
        if from >= t.len() {
            return None;
        }
        let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        let (p, a) = (&e_pos[from..], &e_ang[from..]);
        Some(Self {
            from: t[from],
            samples: t.len() - from,
            rms_pos_cm: rms(p),
            max_pos_cm: max_abs(p).unwrap_or(0.0),
            rms_ang_deg: rms(a),
            max_ang_deg: max_abs(a).unwrap_or(0.0),
        })
    }
}

/// The first time a joint left its limits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitViolation {
    /// 1-based joint number.
    pub joint: usize,
    /// First sample time with `q < lower` or `q > upper` (s).
    pub time: f64,
    /// The joint position then (rad).
    pub value: f64,
    /// Lower limit (rad).
    pub lower: f64,
    /// Upper limit (rad).
    pub upper: f64,
}

/// Summary statistics of a run, from [`RunRecord::summarize`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Number of joints.
    pub joints: usize,
    /// Number of samples.
    pub samples: usize,
    /// Last sample time minus first (s).
    pub duration: f64,
    /// Why the run stopped early, `None` if it completed.
    pub stopped: Option<String>,
    /// Position tolerance of the settling time (cm).
    pub settle_tol_pos_cm: f64,
    /// Orientation tolerance of the settling time (degrees).
    pub settle_tol_ang_deg: f64,
    /// First sample time from which on `e_pos` and `e_ang` stay strictly below the tolerances
    /// until the end of the run (s). `None` if the last sample is outside the tolerances, or if
    /// the run stopped early.
    pub settling_time: Option<f64>,
    /// Error statistics from the settling time on (`None` if it never settled).
    pub after_settling: Option<ErrorStats>,
    /// Error statistics over the samples with `t ≥ 2 s` (`None` if the run is shorter).
    pub after_2s: Option<ErrorStats>,
    /// `e_pos` at the last sample (cm).
    pub final_e_pos_cm: Option<f64>,
    /// `e_ang` at the last sample (degrees).
    pub final_e_ang_deg: Option<f64>,
    /// Largest `e_pos` of the run (cm).
    pub max_e_pos_cm: Option<f64>,
    /// Largest `e_ang` of the run (degrees).
    pub max_e_ang_deg: Option<f64>,
    /// Peak `|tau_j|` per joint over the run (N·m); NaN if a torque was NaN.
    pub peak_tau: Vec<f64>,
    /// Largest of `peak_tau` (N·m).
    pub peak_tau_overall: f64,
    /// The 1-based joint where `peak_tau_overall` occurs.
    pub peak_tau_joint: Option<usize>,
    /// Torque total variation per joint `Σ_k |tau_j(k+1) − tau_j(k)|` (N·m): a chattering
    /// measure (a smooth torque has about the variation of its envelope).
    pub tau_total_variation: Vec<f64>,
    /// `None` if the record has no joint limits; otherwise, for each joint that left its limits,
    /// the first time it did, sorted by time (empty: all joints stayed within limits).
    pub limit_violations: Option<Vec<LimitViolation>>,
}

impl Summary {
    /// Whether some joint left its limits (`false` when the record has no limits).
    pub fn left_limits(&self) -> bool {
        self.limit_violations
            .as_ref()
            .is_some_and(|v| !v.is_empty())
    }
}

/// Compact number formatting for the human-readable summary.
struct G(f64);

impl fmt::Display for G {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x == 0.0 {
            write!(f, "0")
        } else if !x.is_finite() {
            write!(f, "{x}")
        } else if (1e-2..1e4).contains(&a) {
            let digits = if a >= 100.0 {
                1
            } else if a >= 1.0 {
                3
            } else {
                4
            };
            write!(f, "{x:.digits$}")
        } else {
            write!(f, "{x:.3e}")
        }
    }
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|&x| G(x).to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "run: {} joints, {} samples, {} s, ",
            self.joints,
            self.samples,
            G(self.duration)
        )?;
        match &self.stopped {
            None => writeln!(f, "completed")?,
            Some(why) => writeln!(f, "STOPPED EARLY: {why}")?,
        }
        write!(
            f,
            "settling (e_pos < {} cm and e_ang < {}°): ",
            G(self.settle_tol_pos_cm),
            G(self.settle_tol_ang_deg)
        )?;
        match self.settling_time {
            Some(ts) => writeln!(f, "{} s", G(ts))?,
            None => writeln!(f, "never")?,
        }
        let stats = |f: &mut fmt::Formatter<'_>, label: &str, s: &Option<ErrorStats>| {
            if let Some(s) = s {
                writeln!(
                    f,
                    "{label}: e_pos rms {} cm, max {} cm; e_ang rms {}°, max {}°",
                    G(s.rms_pos_cm),
                    G(s.max_pos_cm),
                    G(s.rms_ang_deg),
                    G(s.max_ang_deg)
                )
            } else {
                Ok(())
            }
        };
        stats(f, "after settling", &self.after_settling)?;
        stats(f, "after 2 s", &self.after_2s)?;
        if let (Some(p), Some(a)) = (self.final_e_pos_cm, self.final_e_ang_deg) {
            writeln!(f, "final error: e_pos {} cm, e_ang {}°", G(p), G(a))?;
        }
        match self.peak_tau_joint {
            Some(j) => writeln!(
                f,
                "peak |tau|: {} N·m (joint {j}); per joint [{}] N·m",
                G(self.peak_tau_overall),
                list(&self.peak_tau)
            )?,
            None => writeln!(f, "peak |tau|: -")?,
        }
        writeln!(
            f,
            "torque total variation: [{}] N·m",
            list(&self.tau_total_variation)
        )?;
        match &self.limit_violations {
            None => write!(f, "joint limits: none given"),
            Some(v) if v.is_empty() => write!(f, "joint limits: all joints stayed within"),
            Some(v) => {
                write!(f, "joint limits: LEFT by")?;
                for (i, l) in v.iter().enumerate() {
                    write!(
                        f,
                        "{} joint {} at t = {} s (q = {} rad, limits [{}, {}])",
                        if i == 0 { "" } else { ";" },
                        l.joint,
                        G(l.time),
                        G(l.value),
                        G(l.lower),
                        G(l.upper)
                    )?;
                }
                Ok(())
            }
        }
    }
}
