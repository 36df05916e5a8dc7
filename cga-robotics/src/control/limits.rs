//! Actuator effort limits, shared by the controllers: the saturation of the torque and the
//! per-joint flags the anti-windup of an integral state reads.

/// Effort limits that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EffortLimitError {
    /// Not one limit per joint.
    #[error(
        "effort limits: {got} entries for {expected} joints (give one per joint, \
         infinity for a joint without a limit)"
    )]
    Length {
        /// The number of joints.
        expected: usize,
        /// The number of limits given.
        got: usize,
    },
    /// A limit is not a positive number (infinity stands for none).
    #[error(
        "effort limit of joint {joint}: must be a positive number (infinity for none), got \
         {value}"
    )]
    Invalid {
        /// The joint (1-based).
        joint: usize,
        /// The value given.
        value: f64,
    },
}

/// The effort limits of the joints and which of them the last torque hit.
#[derive(Debug, Clone)]
pub(crate) struct Saturation {
    limits: Vec<f64>,
    /// Per joint: +1 when the last torque was cut to `+limit`, −1 to `−limit`, else 0.
    hit: Vec<i8>,
}

impl Saturation {
    /// No limits for `n` joints.
    pub(crate) fn new(n: usize) -> Self {
        Saturation {
            limits: vec![f64::INFINITY; n],
            hit: vec![0; n],
        }
    }

    /// Checks and sets the limits.
    pub(crate) fn set(&mut self, limits: &[f64]) -> Result<(), EffortLimitError> {
        if limits.len() != self.limits.len() {
            return Err(EffortLimitError::Length {
                expected: self.limits.len(),
                got: limits.len(),
            });
        }
        if let Some((j, &value)) = limits
            .iter()
            .enumerate()
            .find(|(_, v)| v.is_nan() || **v <= 0.0)
        {
            return Err(EffortLimitError::Invalid {
                joint: j + 1,
                value,
            });
        }
        self.limits.copy_from_slice(limits);
        Ok(())
    }

    /// The limits (infinity where none).
    pub(crate) fn limits(&self) -> &[f64] {
        &self.limits
    }

    /// Cuts `tau` to the limits and records which joints were cut (a NaN stays NaN: the
    /// simulation reports it).
    pub(crate) fn apply(&mut self, tau: &mut [f64]) {
        for ((t, &l), h) in tau.iter_mut().zip(&self.limits).zip(&mut self.hit) {
            *h = if *t > l {
                *t = l;
                1
            } else if *t < -l {
                *t = -l;
                -1
            } else {
                0
            };
        }
    }

    /// Whether an increment `d` of joint `i`'s integral state may be applied: not when the
    /// joint's torque was cut and `d` pushes further the same way (conditional integration;
    /// the mass matrix's diagonal is positive, so `μ_i` raises `τ_i`).
    pub(crate) fn integrate(&self, i: usize, d: f64) -> bool {
        match self.hit[i] {
            1 => d <= 0.0,
            -1 => d >= 0.0,
            _ => true,
        }
    }

    /// Clears the flags.
    pub(crate) fn reset(&mut self) {
        self.hit.fill(0);
    }
}
