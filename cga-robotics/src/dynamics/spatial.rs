//! The spatial algebra of the dynamics in world axes: wrenches, spatial inertias about the
//! world origin, and the symmetric 3×3 matrices they are made of.
//!
//! A twist is a screw bivector ([`Line`]) read through its Plücker coordinates `(ω, v)`
//! (see [`crate::model`]); a wrench is the moment about the origin and the force. A body's
//! spatial inertia about the origin is its mass `m`, first moment `h = m c` and rotational
//! inertia `I_O = R I_c Rᵀ + m(|c|² 1 − c cᵀ)`, rebuilt for each pose from the inertia about
//! the centre of mass at `q = 0` (`I_c`), the body's rotation `R` and centre of mass `c`.

use crate::cga::Line;
use nalgebra::{Matrix3, Matrix6, Vector3};

/// A spatial force (wrench) in the world frame: the moment about the origin and the force.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Wrench {
    pub(crate) moment: Vector3<f64>,
    pub(crate) force: Vector3<f64>,
}

impl Wrench {
    #[inline]
    pub(crate) fn add(self, o: Wrench) -> Wrench {
        Wrench {
            moment: self.moment + o.moment,
            force: self.force + o.force,
        }
    }

    #[inline]
    pub(crate) fn sub(self, o: Wrench) -> Wrench {
        Wrench {
            moment: self.moment - o.moment,
            force: self.force - o.force,
        }
    }

    /// The power pairing `S · F = ω · n + v · f` with a screw bivector.
    #[inline]
    pub(crate) fn pair(&self, s: &Line) -> f64 {
        let w = s.direction();
        w.dot(&self.moment) + s.e1i * self.force.x + s.e2i * self.force.y + s.e3i * self.force.z
    }
}

/// A symmetric 3×3 matrix by its six distinct entries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Sym3 {
    pub(crate) xx: f64,
    pub(crate) yy: f64,
    pub(crate) zz: f64,
    pub(crate) xy: f64,
    pub(crate) xz: f64,
    pub(crate) yz: f64,
}

impl Sym3 {
    /// The symmetric part of `m` (`m` itself when it is symmetric).
    pub(crate) fn from_matrix(m: &Matrix3<f64>) -> Sym3 {
        Sym3 {
            xx: m[(0, 0)],
            yy: m[(1, 1)],
            zz: m[(2, 2)],
            xy: 0.5 * (m[(0, 1)] + m[(1, 0)]),
            xz: 0.5 * (m[(0, 2)] + m[(2, 0)]),
            yz: 0.5 * (m[(1, 2)] + m[(2, 1)]),
        }
    }

    /// The full matrix.
    pub(crate) fn matrix(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.xx, self.xy, self.xz, self.xy, self.yy, self.yz, self.xz, self.yz, self.zz,
        )
    }

    #[inline]
    pub(crate) fn add(&self, o: &Sym3) -> Sym3 {
        Sym3 {
            xx: self.xx + o.xx,
            yy: self.yy + o.yy,
            zz: self.zz + o.zz,
            xy: self.xy + o.xy,
            xz: self.xz + o.xz,
            yz: self.yz + o.yz,
        }
    }

    #[inline]
    pub(crate) fn mul_vec(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.xx * v.x + self.xy * v.y + self.xz * v.z,
            self.xy * v.x + self.yy * v.y + self.yz * v.z,
            self.xz * v.x + self.yz * v.y + self.zz * v.z,
        )
    }

    /// `R S Rᵀ` for a rotation matrix `R`, in 34 products (Pinocchio's `Symmetric3::rotate`):
    /// `S = zz 1 + L` with `L` zero in its last diagonal entry, `R (zz 1) Rᵀ = zz 1`, and of
    /// `R L Rᵀ` only the entries that orthogonality does not give for free are multiplied out.
    /// (The per-body pass computes the same four bodies at a time; this is its reference.)
    #[cfg(test)]
    pub(crate) fn rotated(&self, r: &Matrix3<f64>) -> Sym3 {
        let (l00, l11) = (self.xx - self.zz, self.yy - self.zz);
        let (l20, l21) = (2.0 * self.xz, 2.0 * self.yz);
        let (r00, r01) = (r[(0, 0)], r[(0, 1)]);
        let (r10, r11, r12) = (r[(1, 0)], r[(1, 1)], r[(1, 2)]);
        let (r20, r21, r22) = (r[(2, 0)], r[(2, 1)], r[(2, 2)]);
        // Y = R[1..3, :] L (2×2)
        let y00 = r10 * l00 + r11 * self.xy + r12 * l20;
        let y01 = r10 * self.xy + r11 * l11 + r12 * l21;
        let y10 = r20 * l00 + r21 * self.xy + r22 * l20;
        let y11 = r20 * self.xy + r21 * l11 + r22 * l21;
        let s1 = y00 * r00 + y01 * r01;
        let s2 = y00 * r10 + y01 * r11;
        let s3 = y10 * r00 + y11 * r01;
        let s4 = y10 * r10 + y11 * r11;
        let s5 = y10 * r20 + y11 * r21;
        // the skew part of L's last row, rotated
        let v0 = -r00 * self.yz + r01 * self.xz;
        let v1 = -r10 * self.yz + r11 * self.xz;
        let v2 = -r20 * self.yz + r21 * self.xz;
        Sym3 {
            xx: l00 + l11 - s2 - s5 + self.zz,
            yy: s2 + self.zz,
            zz: s5 + self.zz,
            xy: s1 + v2,
            xz: s3 - v1,
            yz: s4 + v0,
        }
    }
}

/// A rigid body's spatial inertia about the world origin in world axes: mass `m`, first
/// moment `h = m c`, rotational inertia about the origin `I_O = R I_c Rᵀ + m(|c|² 1 − c cᵀ)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct SpatialInertia {
    pub(crate) mass: f64,
    pub(crate) h: Vector3<f64>,
    pub(crate) i_o: Sym3,
}

impl SpatialInertia {
    /// The inertia of a body of mass `m` with its centre of mass at `c` and rotational
    /// inertia `i_c` about it, both in world axes.
    /// (The per-body pass computes the same four bodies at a time; this is its reference.)
    #[cfg(test)]
    pub(crate) fn from_com(m: f64, c: &Vector3<f64>, i_c: &Sym3) -> SpatialInertia {
        let h = c * m;
        let (hx, hy, hz) = (h.x * c.x, h.y * c.y, h.z * c.z);
        SpatialInertia {
            mass: m,
            h,
            i_o: Sym3 {
                xx: i_c.xx + (hy + hz),
                yy: i_c.yy + (hx + hz),
                zz: i_c.zz + (hx + hy),
                xy: i_c.xy - h.x * c.y,
                xz: i_c.xz - h.x * c.z,
                yz: i_c.yz - h.y * c.z,
            },
        }
    }

    #[inline]
    pub(crate) fn add(&self, o: &SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            i_o: self.i_o.add(&o.i_o),
        }
    }

    /// The momentum wrench `𝕀 V` of a twist `V` (a screw bivector): `n = I_O ω + h × v`,
    /// `f = m v − h × ω`.
    #[inline]
    pub(crate) fn apply(&self, s: &Line) -> Wrench {
        let w = s.direction();
        let v = s.moment();
        Wrench {
            moment: self.i_o.mul_vec(&w) + self.h.cross(&v),
            force: v * self.mass - self.h.cross(&w),
        }
    }

    /// The 6×6 matrix in `(ω, v)` / `(n, f)` order.
    pub(crate) fn matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let hx = self.h.cross_matrix();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.i_o.matrix());
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.mass));
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    #[test]
    fn rotated_is_r_s_rt() {
        let s = Matrix3::new(2.0, 0.3, -0.7, 0.3, 1.5, 0.2, -0.7, 0.2, 3.1);
        let sym = Sym3::from_matrix(&s);
        assert_eq!(sym.matrix(), s);
        for k in 0..50 {
            let a = k as f64 * 0.37;
            let axis = Vector3::new(a.sin(), (1.3 * a).cos(), 0.4 + a.cos()).normalize();
            let r =
                *Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), 2.1 * a).matrix();
            let want = r * s * r.transpose();
            let got = sym.rotated(&r).matrix();
            assert!((got - want).amax() < 1e-14, "{k}: {got} vs {want}");
        }
    }

    #[test]
    fn from_com_is_the_parallel_axis_theorem() {
        let i_c = Matrix3::new(2.0, 0.3, -0.7, 0.3, 1.5, 0.2, -0.7, 0.2, 3.1);
        let (m, c) = (1.7, Vector3::new(0.4, -1.2, 0.9));
        let si = SpatialInertia::from_com(m, &c, &Sym3::from_matrix(&i_c));
        let want = i_c + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
        assert!((si.i_o.matrix() - want).amax() < 1e-14);
        assert!((si.h - c * m).amax() == 0.0 && si.mass == m);
    }
}
