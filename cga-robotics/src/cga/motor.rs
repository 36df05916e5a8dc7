//! Motors: rigid motions. Conversions to and from nalgebra, logarithm, normalisation,
//! interpolation and the batch action on points.

use super::algebra::*;
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

/// `(θ/2) cot(θ/2)` written as `φ cot φ`, with its series near 0.
#[inline]
fn phi_cot(phi: f64, s: f64, c: f64) -> f64 {
    if phi.abs() < 1e-4 {
        1.0 - phi * phi / 3.0
    } else {
        phi * c / s
    }
}

impl Motor {
    /// The identity motion.
    pub fn identity() -> Motor {
        Motor::one()
    }

    /// The motor of an isometry `x ↦ R x + t`: `M = T R`.
    ///
    /// ```
    /// use cga_robotics::cga::{down, up, Motor};
    /// use nalgebra::{Isometry3, Point3, Vector3};
    /// let iso = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.3, -0.2, 0.9));
    /// let m = Motor::from_isometry(&iso);
    /// let p = Point3::new(0.5, -1.0, 2.0);
    /// assert!((down(m >> up(&p)).unwrap() - iso * p).norm() < 1e-12);
    /// assert!((m.to_isometry().translation.vector - iso.translation.vector).norm() < 1e-12);
    /// ```
    pub fn from_isometry(iso: &Isometry3<f64>) -> Motor {
        Self::from_rotation_translation(&iso.rotation, &iso.translation.vector)
    }

    /// The motor rotating by `q`, then translating by `t`.
    pub fn from_rotation_translation(q: &UnitQuaternion<f64>, t: &Vector3<f64>) -> Motor {
        Translator::from_vector(t) * Rotor::from_quaternion(q)
    }

    /// The rotation by `angle` about the line through `a` with unit direction `n`.
    pub fn about_line(a: &Point3<f64>, n: &Unit<Vector3<f64>>, angle: f64) -> Motor {
        Line::from_point_direction(a, n).motor(angle)
    }

    /// The rotor part `(scalar, e12, e13, e23)`.
    pub fn rotor_part(self) -> Rotor {
        Rotor::new(self.scalar, self.e12, self.e13, self.e23)
    }

    /// The translation of a normalised motor `M = T R`: `t` read from `T = M R̃`.
    pub fn translation(self) -> Vector3<f64> {
        let t: Motor = self * self.rotor_part().reverse();
        Vector3::new(-2.0 * t.e1i, -2.0 * t.e2i, -2.0 * t.e3i)
    }

    /// The isometry of a normalised motor.
    pub fn to_isometry(self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.translation()),
            self.rotor_part().to_quaternion(),
        )
    }

    /// The rotation matrix and translation of a normalised motor, for applying it to many
    /// points (see [`MotorAction`]).
    pub fn action(self) -> MotorAction {
        MotorAction {
            rotation: self.rotation_matrix(),
            translation: self.translation(),
        }
    }

    /// The rotation matrix of a normalised motor's rotor part, in closed form (the
    /// quaternion `w = s, (x, y, z) = (−e23, e13, −e12)`; no normalisation).
    #[inline]
    pub fn rotation_matrix(self) -> Matrix3<f64> {
        let (w, x, y, z) = (self.scalar, -self.e23, self.e13, -self.e12);
        let (xx, yy, zz) = (x * x, y * y, z * z);
        let (xy, xz, yz) = (x * y, x * z, y * z);
        let (wx, wy, wz) = (w * x, w * y, w * z);
        Matrix3::new(
            1.0 - 2.0 * (yy + zz),
            2.0 * (xy - wz),
            2.0 * (xz + wy),
            2.0 * (xy + wz),
            1.0 - 2.0 * (xx + zz),
            2.0 * (yz - wx),
            2.0 * (xz - wy),
            2.0 * (yz + wx),
            1.0 - 2.0 * (xx + yy),
        )
    }

    /// Re-projects a drifting motor onto the motor manifold: `M / √(M M̃)`, where
    /// `M M̃ = a + c e123i` and `√(a + c I) = √a + c/(2√a) I` (`I = e123i` is nilpotent
    /// and commutes with motors). `None` if the rotor part vanishes.
    pub fn normalized_motor(self) -> Option<Motor> {
        let mm: Motor = self * self.reverse();
        let (a, c) = (mm.scalar, mm.e123i);
        if a <= 0.0 || !a.is_finite() {
            return None;
        }
        let r = 1.0 / a.sqrt();
        let k = Motor::new(r, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.5 * c * r / a);
        Some(self * k)
    }

    /// The logarithm: the screw bivector `B` (a [`Line`]-type bivector) with
    /// `exp(B) = M` for a normalised motor. Robust at zero angle (pure translation) and
    /// at θ = π; the principal value has rotation angle in `[0, 2π)` as encoded by
    /// the motor's sign.
    ///
    /// ```
    /// use cga_robotics::cga::{Line, Motor};
    /// use nalgebra::{Point3, Vector3};
    /// let m = Motor::about_line(&Point3::new(1.0, 0.0, 0.0), &Vector3::z_axis(), 0.7);
    /// let back = m.log().exp();
    /// let diff = back.to_dense() - m.to_dense();
    /// assert!(diff.coeffs.iter().all(|c: &f64| c.abs() < 1e-12));
    /// ```
    pub fn log(self) -> Line {
        let b = Vector3::new(self.e12, self.e13, self.e23);
        let sin_phi = b.norm();
        let phi = sin_phi.atan2(self.scalar);
        let t = self.translation();
        // Rotation axis u from b = −sin φ (u Ie), u Ie = (u3 e12, −u2 e13, u1 e23).
        let u = if sin_phi > 1e-12 {
            Vector3::new(-self.e23, self.e13, -self.e12) / sin_phi
        } else if t.norm() > 0.0 {
            t.normalize()
        } else {
            Vector3::z()
        };
        let d = t.dot(&u);
        let t_perp = t - u * d;
        // log M = −φ (u Ie) + ei-part, with the ei-part
        // −[(φ/2)(t⊥ × u) + ½ φ cot φ t⊥] − ½ d u   (φ = θ/2).
        let k = phi_cot(phi, sin_phi, self.scalar);
        let v = -(t_perp.cross(&u) * (0.5 * phi) + t_perp * (0.5 * k)) - u * (0.5 * d);
        Line::new(-phi * u.z, phi * u.y, -phi * u.x, v.x, v.y, v.z)
    }

    /// Screw interpolation: `a exp(t log(ã b))`, `a` at `t = 0` and `b` at `t = 1`.
    pub fn interpolate(self, other: Motor, t: f64) -> Motor {
        let rel: Motor = self.reverse() * other;
        self * rel.log().scale(t).exp()
    }

    /// Whether every coefficient is finite.
    pub fn is_finite(self) -> bool {
        self.to_array().iter().all(|c| c.is_finite())
    }
}

/// A motor's action on Euclidean points, `x ↦ R x + t`, built once and applied to many
/// points with 9 multiplies and 9 adds each.
///
/// ```
/// use cga_robotics::cga::{down, up, Motor};
/// use nalgebra::{Isometry3, Point3, Vector3};
/// let m = Motor::from_isometry(&Isometry3::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0)));
/// let action = m.action();
/// let mut pts = vec![Point3::new(1.0, 2.0, 3.0); 4];
/// action.apply_all(&mut pts);
/// let one = down(m >> up(&Point3::new(1.0, 2.0, 3.0))).unwrap();
/// assert!((pts[0].coords - one.coords).norm() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorAction {
    /// The rotation matrix.
    pub rotation: Matrix3<f64>,
    /// The translation.
    pub translation: Vector3<f64>,
}

impl MotorAction {
    /// The image of one point.
    #[inline]
    pub fn apply(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::from(self.rotation * p.coords + self.translation)
    }

    /// Moves every point in place.
    #[inline]
    pub fn apply_all(&self, points: &mut [Point3<f64>]) {
        for p in points {
            *p = self.apply(p);
        }
    }
}
