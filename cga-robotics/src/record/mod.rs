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
    /// The actuator effort limits the run applied (N·m or N per joint, infinity where none),
    /// `None` if it applied none.
    pub effort_limits: Option<Vec<f64>>,
    /// When, on which joint and for how long the torque stood at its effort limit, in time
    /// order (empty: never).
    pub saturation: Vec<SaturationSpan>,
    /// Why the run stopped early (divergence, non-finite state); `None` if it completed.
    pub stopped: Option<String>,
}

mod csv;
mod summary;

pub use csv::csv_header;
pub use summary::{ErrorStats, LimitViolation, Summary};

/// A stretch of consecutive controller steps whose torque on one joint stood at its effort
/// limit (held over each control period).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SaturationSpan {
    /// 1-based joint number.
    pub joint: usize,
    /// The first step's time (s).
    pub start: f64,
    /// How long the torque was held at the limit: the steps × the control period (s).
    pub duration: f64,
    /// `+1` at the upper limit, `−1` at the lower one (the sign of the span's first step).
    pub side: i8,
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
            effort_limits: None,
            saturation: Vec::new(),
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
}
