//! Summary statistics of a finished run: settling, errors, torques, limits.

use super::*;
use std::fmt;

impl RunRecord {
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

        let mut saturated_time = vec![0.0_f64; n];
        for span in &self.saturation {
            if let Some(x) = saturated_time.get_mut(span.joint.wrapping_sub(1)) {
                *x += span.duration;
            }
        }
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
            effort_limits: self.effort_limits.clone(),
            saturated_time,
            saturation: self.saturation.clone(),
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
    /// The effort limits the run applied (N·m per joint, infinity where none), `None` if none.
    pub effort_limits: Option<Vec<f64>>,
    /// Per joint, the total time its torque stood at the effort limit (s).
    pub saturated_time: Vec<f64>,
    /// The stretches at the effort limits, in time order (the record's).
    pub saturation: Vec<SaturationSpan>,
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
        match &self.effort_limits {
            None => writeln!(f, "effort limits: none")?,
            Some(l) if self.saturation.is_empty() => {
                writeln!(f, "effort limits: [{}] N·m, never reached", list(l))?
            }
            Some(l) => {
                let first = &self.saturation[0];
                writeln!(
                    f,
                    "effort limits: [{}] N·m, REACHED {} times, first by joint {} at t = {} s;                      time at the limit per joint [{}] s",
                    list(l),
                    self.saturation.len(),
                    first.joint,
                    G(first.start),
                    list(&self.saturated_time)
                )?
            }
        }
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
