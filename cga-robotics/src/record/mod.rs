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

/// One instant of a run, borrowed: [`RunRecord::push_ref`] copies it in without allocating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleRef<'a> {
    /// Time (s).
    pub t: f64,
    /// Joint positions (rad), `joints` entries.
    pub q: &'a [f64],
    /// Joint rates (rad/s), `joints` entries.
    pub qd: &'a [f64],
    /// Joint torques (N·m), `joints` entries.
    pub tau: &'a [f64],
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
    pub s: &'a [f64],
    /// Super-twisting integral state, `joints` entries.
    pub mu: &'a [f64],
    /// Stick figure in cm (may be empty).
    pub skeleton: &'a [[f64; 3]],
}

impl Sample {
    /// The sample, borrowed.
    pub fn borrowed(&self) -> SampleRef<'_> {
        SampleRef {
            t: self.t,
            q: &self.q,
            qd: &self.qd,
            tau: &self.tau,
            pos: self.pos,
            dir: self.dir,
            pos_ref: self.pos_ref,
            dir_ref: self.dir_ref,
            e_pos: self.e_pos,
            e_ang: self.e_ang,
            s: &self.s,
            mu: &self.mu,
            skeleton: &self.skeleton,
        }
    }
}

/// Everything recorded during one run, one entry per controller step. The per-joint
/// quantities are [`Rows`]: one flat vector each, `record.q[k][j]` as with nested vectors.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunRecord {
    /// Number of joints `n`.
    pub joints: usize,
    /// Time (s), at the controller rate.
    pub t: Vec<f64>,
    /// Joint positions (rad), `n` entries per sample (`q[k][j]`).
    pub q: Rows<f64>,
    /// Joint rates (rad/s), `n` entries per sample.
    pub qd: Rows<f64>,
    /// Joint torques (N·m), `n` entries per sample.
    pub tau: Rows<f64>,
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
    pub s: Rows<f64>,
    /// Super-twisting integral state, `n` entries per sample.
    pub mu: Rows<f64>,
    /// Per sample, the stick figure's points in cm: base, joint points along the chain, tool
    /// point. Either empty (not recorded, e.g. after [`RunRecord::read_csv`]) or one row per
    /// sample (NaN points for a sample pushed without one).
    pub skeleton: Rows<[f64; 3]>,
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
mod rows;
mod summary;

pub use csv::csv_header;
pub use rows::{Rows, RowsIter};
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
        Self::with_capacity(joints, 0)
    }

    /// An empty record with room for `capacity` samples.
    pub fn with_capacity(joints: usize, capacity: usize) -> Self {
        Self {
            joints,
            t: Vec::with_capacity(capacity),
            q: Rows::with_capacity(joints, capacity),
            qd: Rows::with_capacity(joints, capacity),
            tau: Rows::with_capacity(joints, capacity),
            pos: Vec::with_capacity(capacity),
            dir: Vec::with_capacity(capacity),
            pos_ref: Vec::with_capacity(capacity),
            dir_ref: Vec::with_capacity(capacity),
            e_pos: Vec::with_capacity(capacity),
            e_ang: Vec::with_capacity(capacity),
            s: Rows::with_capacity(joints, capacity),
            mu: Rows::with_capacity(joints, capacity),
            skeleton: Rows::new(0),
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
        self.push_ref(sample.borrowed());
    }

    /// Appends one sample, copied from borrowed slices (no allocation once the record has
    /// room, see [`RunRecord::with_capacity`]).
    ///
    /// # Panics
    /// As [`RunRecord::push`]; also if the stick figure changes its number of points.
    pub fn push_ref(&mut self, sample: SampleRef<'_>) {
        let n = self.joints;
        let capacity = self.t.capacity();
        for (name, v, rows) in [
            ("q", sample.q, &mut self.q),
            ("qd", sample.qd, &mut self.qd),
            ("tau", sample.tau, &mut self.tau),
            ("s", sample.s, &mut self.s),
            ("mu", sample.mu, &mut self.mu),
        ] {
            assert_eq!(
                v.len(),
                n,
                "RunRecord::push: `{name}` has {} entries, the record has {n} joints",
                v.len()
            );
            if rows.width() != n && rows.is_empty() {
                *rows = Rows::with_capacity(n, capacity);
            }
            if let Err(len) = rows.try_push(v) {
                panic!(
                    "RunRecord::push: `{name}` has {len} entries, its rows {}",
                    rows.width()
                );
            }
        }
        // Keep `skeleton` either empty or one row per sample.
        let skeleton = sample.skeleton;
        if !skeleton.is_empty() {
            if self.skeleton.is_empty() && self.skeleton.width() != skeleton.len() {
                self.skeleton = Rows::with_capacity(skeleton.len(), capacity);
            }
            while self.skeleton.len() < self.t.len() {
                self.skeleton.push_filled([f64::NAN; 3]);
            }
            if let Err(len) = self.skeleton.try_push(skeleton) {
                panic!(
                    "RunRecord::push: the stick figure has {len} points, earlier ones {}",
                    self.skeleton.width()
                );
            }
        } else if !self.skeleton.is_empty() {
            self.skeleton.push_filled([f64::NAN; 3]);
        }
        self.t.push(sample.t);
        self.pos.push(sample.pos);
        self.dir.push(sample.dir);
        self.pos_ref.push(sample.pos_ref);
        self.dir_ref.push(sample.dir_ref);
        self.e_pos.push(sample.e_pos);
        self.e_ang.push(sample.e_ang);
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
            q: self.q.get(k)?.to_vec(),
            qd: self.qd.get(k)?.to_vec(),
            tau: self.tau.get(k)?.to_vec(),
            pos: *self.pos.get(k)?,
            dir: *self.dir.get(k)?,
            pos_ref: *self.pos_ref.get(k)?,
            dir_ref: *self.dir_ref.get(k)?,
            e_pos: *self.e_pos.get(k)?,
            e_ang: *self.e_ang.get(k)?,
            s: self.s.get(k)?.to_vec(),
            mu: self.mu.get(k)?.to_vec(),
            skeleton: self.skeleton.get(k).map(<[_]>::to_vec).unwrap_or_default(),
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
            if rows.width() != n && !rows.is_empty() {
                return Err(RecordError::Inconsistent(format!(
                    "`{name}` has {} entries per sample, the record has {n} joints",
                    rows.width()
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
