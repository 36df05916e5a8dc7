//! Constructors and readers of the conformal primitives.

use super::algebra::*;
use ga::{LeftContraction, Outer};
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};

/// Embeds a Euclidean point: `X = x + ½|x|² ei + eo`.
#[inline]
pub fn up(x: &Point3<f64>) -> Point {
    Point::new(1.0, x.x, x.y, x.z, 0.5 * x.coords.norm_squared())
}

/// Recovers the Euclidean point of any scaled conformal point `w X` (the weight `w` is
/// `−X · ei`, the `eo` coefficient). `None` for a point at infinity (zero weight) or a
/// non-finite result.
#[inline]
pub fn down(x: Point) -> Option<Point3<f64>> {
    let w = x.eo;
    let p = Point3::new(x.e1 / w, x.e2 / w, x.e3 / w);
    (w != 0.0 && p.coords.iter().all(|c| c.is_finite())).then_some(p)
}

/// The bivector `n Ie` (`Ie = e123`) of a Euclidean vector, as line components.
#[inline]
fn dual_direction(n: &Vector3<f64>) -> (f64, f64, f64) {
    // n Ie = n1 e23 − n2 e13 + n3 e12  → (e12, e13, e23)
    (n.z, -n.y, n.x)
}

impl Point {
    /// The conformal point of a Euclidean point (same as [`up`]).
    pub fn from_euclidean(x: &Point3<f64>) -> Point {
        up(x)
    }

    /// A Euclidean direction as a grade-1 vector `v` (no `eo`, `ei` parts).
    pub fn from_direction(v: &Vector3<f64>) -> Point {
        Point::new(0.0, v.x, v.y, v.z, 0.0)
    }

    /// The Euclidean point (same as [`down`]).
    pub fn to_euclidean(self) -> Option<Point3<f64>> {
        down(self)
    }

    /// The Euclidean part `e1, e2, e3` as a vector.
    pub fn euclidean_part(self) -> Vector3<f64> {
        Vector3::new(self.e1, self.e2, self.e3)
    }

    /// The squared distance `−2 X · Y / (w_X w_Y)` between two (possibly scaled) points.
    ///
    /// ```
    /// use cga_robotics::cga::up;
    /// use nalgebra::Point3;
    /// let d = up(&Point3::new(1.0, 2.0, 3.0)).distance_squared(up(&Point3::new(4.0, 6.0, 3.0)));
    /// assert!((d - 25.0).abs() < 1e-12);
    /// ```
    pub fn distance_squared(self, other: Point) -> f64 {
        let ip = self.fat_dot_scalar(other);
        -2.0 * ip / (self.eo * other.eo)
    }

    /// `X · Y` as a number.
    pub fn fat_dot_scalar(self, other: Point) -> f64 {
        ga::ScalarProduct::scalar_product(self, other).scalar
    }
}

impl DualSphere {
    /// The dual sphere `C − ½ r² ei` of centre `c` and radius `r`; points `X` on it have
    /// `X · S = 0`. An imaginary sphere has `r² < 0`: pass `radius_squared` directly
    /// with [`DualSphere::from_center_radius_squared`].
    ///
    /// ```
    /// use cga_robotics::cga::{up, DualSphere};
    /// use nalgebra::Point3;
    /// let s = DualSphere::from_center_radius(&Point3::origin(), 2.0);
    /// assert!(s.contains(up(&Point3::new(0.0, 2.0, 0.0)), 1e-12));
    /// ```
    pub fn from_center_radius(c: &Point3<f64>, r: f64) -> DualSphere {
        Self::from_center_radius_squared(c, r * r)
    }

    /// The dual sphere of centre `c` and squared radius `r2` (negative: imaginary).
    pub fn from_center_radius_squared(c: &Point3<f64>, r2: f64) -> DualSphere {
        let p = up(c);
        DualSphere::new(p.eo, p.e1, p.e2, p.e3, p.ei - 0.5 * r2)
    }

    /// The centre, if the sphere is finite.
    pub fn center(self) -> Option<Point3<f64>> {
        down(Point::new(self.eo, self.e1, self.e2, self.e3, self.ei))
    }

    /// The squared radius `S² / (S · ei)²` (negative for an imaginary sphere).
    pub fn radius_squared(self) -> f64 {
        let s2 = self.norm_squared();
        s2 / (self.eo * self.eo)
    }

    /// Whether the point `x` lies on the sphere, `|X · S| ≤ tol` for the normalised forms.
    pub fn contains(self, x: Point, tol: f64) -> bool {
        let v = ga::ScalarProduct::scalar_product(x, self).scalar / (x.eo * self.eo);
        v.abs() <= tol
    }
}

impl DualPlane {
    /// The dual plane `n + d ei` of the points with `x · n = d` (`n` is normalised).
    ///
    /// ```
    /// use cga_robotics::cga::{up, DualPlane};
    /// use nalgebra::{Point3, Vector3};
    /// let p = DualPlane::from_normal_distance(&Vector3::z_axis(), 1.0);
    /// assert!((p.signed_distance(&Point3::new(3.0, 4.0, 3.0)) - 2.0).abs() < 1e-12);
    /// ```
    pub fn from_normal_distance(n: &Unit<Vector3<f64>>, d: f64) -> DualPlane {
        DualPlane::new(n.x, n.y, n.z, d)
    }

    /// The unit normal, if the plane is not degenerate.
    pub fn normal(self) -> Option<Unit<Vector3<f64>>> {
        Unit::try_new(Vector3::new(self.e1, self.e2, self.e3), 1e-300)
    }

    /// The signed distance `X · π / |n|` of a point from the plane.
    pub fn signed_distance(self, x: &Point3<f64>) -> f64 {
        let n = Vector3::new(self.e1, self.e2, self.e3).norm();
        ga::ScalarProduct::scalar_product(up(x), self).scalar / n
    }

    /// The orthogonal projection of a point onto the plane.
    pub fn project(self, x: &Point3<f64>) -> Point3<f64> {
        let n = Vector3::new(self.e1, self.e2, self.e3);
        let d = self.signed_distance(x);
        x - n.normalize() * d
    }

    /// The line where two dual planes meet, `π₁ ∧ π₂` (a dual line).
    pub fn meet(self, other: DualPlane) -> Line {
        self.outer(other)
    }
}

impl Line {
    /// The line through `a` with direction `n`: `L = n Ie − ei (a × n)`.
    ///
    /// ```
    /// use cga_robotics::cga::{up, Line};
    /// use nalgebra::{Point3, Vector3};
    /// let l = Line::from_point_direction(&Point3::new(0.0, 0.25, 0.0), &Vector3::x_axis());
    /// assert!(l.distance(&Point3::new(3.0, 0.25, 0.0)) < 1e-12);
    /// assert!((l.distance(&Point3::new(0.0, 1.25, 0.0)) - 1.0).abs() < 1e-12);
    /// ```
    pub fn from_point_direction(a: &Point3<f64>, n: &Vector3<f64>) -> Line {
        let (e12, e13, e23) = dual_direction(n);
        let m = a.coords.cross(n);
        Line::new(e12, e13, e23, m.x, m.y, m.z)
    }

    /// The line from `a` towards `b`.
    pub fn through(a: &Point3<f64>, b: &Point3<f64>) -> Line {
        Line::from_point_direction(a, &(b - a).normalize())
    }

    /// The paper's form `L = B + ei (x ⌋ B)` (eq. 27) for a point `x` on the line and the
    /// direction bivector `B = n Ie` given as `(e12, e13, e23)` coefficients.
    pub fn from_paper(x: &Point3<f64>, b: Line) -> Line {
        let ei = Point::new(0.0, 0.0, 0.0, 0.0, 1.0);
        let bb = Line::new(b.e12, b.e13, b.e23, 0.0, 0.0, 0.0);
        let xb = Point::from_direction(&x.coords).left_contraction(bb);
        let moment: PointPair = ei.outer(xb);
        Line::new(b.e12, b.e13, b.e23, moment.e1i, moment.e2i, moment.e3i)
    }

    /// The direction `n` (not normalised).
    pub fn direction(self) -> Vector3<f64> {
        Vector3::new(self.e23, -self.e13, self.e12)
    }

    /// The moment `m = a × n`.
    pub fn moment(self) -> Vector3<f64> {
        Vector3::new(self.e1i, self.e2i, self.e3i)
    }

    /// The point of the line closest to the origin, `n × m / |n|²`.
    pub fn closest_to_origin(self) -> Point3<f64> {
        let n = self.direction();
        Point3::from(n.cross(&self.moment()) / n.norm_squared())
    }

    /// The line rescaled to a unit direction (`L² = −1` when `n · m = 0`).
    pub fn normalized_line(self) -> Option<Line> {
        let n = self.direction().norm();
        (n > 0.0 && n.is_finite()).then(|| self.scale(1.0 / n))
    }

    /// The distance of a point from the line.
    pub fn distance(self, x: &Point3<f64>) -> f64 {
        let n = self.direction();
        (x.coords.cross(&n) - self.moment()).norm() / n.norm()
    }

    /// The orthogonal projection of a point onto the line.
    pub fn project(self, x: &Point3<f64>) -> Point3<f64> {
        let n = self.direction().normalize();
        let c = self.closest_to_origin();
        c + n * (x - c).dot(&n)
    }

    /// The common point of two lines that meet (coplanar, not parallel); `None` when
    /// they are parallel or skew by more than `tol` (their distance).
    pub fn meet(self, other: Line, tol: f64) -> Option<Point3<f64>> {
        let (n1, n2) = (self.direction(), other.direction());
        let c = n1.cross(&n2);
        let c2 = c.norm_squared();
        if c2 <= 1e-24 * n1.norm_squared() * n2.norm_squared() {
            return None;
        }
        let (p1, p2) = (self.closest_to_origin(), other.closest_to_origin());
        // Closest points p1 + s n1, p2 + t n2.
        let d = p2 - p1;
        let s = d.cross(&n2).dot(&c) / c2;
        let t = d.cross(&n1).dot(&c) / c2;
        let (x1, x2) = (p1 + n1 * s, p2 + n2 * t);
        ((x1 - x2).norm() <= tol).then(|| Point3::from((x1.coords + x2.coords) * 0.5))
    }

    /// The motor turning by `angle` about this (unit) line, right-handed about its
    /// direction: `M = exp(−θ/2 L) = cos(θ/2) − sin(θ/2) L` (paper eq. 9).
    pub fn motor(self, angle: f64) -> Motor {
        let (s, c) = (0.5 * angle).sin_cos();
        Motor::new(
            c,
            -s * self.e12,
            -s * self.e13,
            -s * self.e23,
            -s * self.e1i,
            -s * self.e2i,
            -s * self.e3i,
            0.0,
        )
    }
}

impl Rotor {
    /// The rotor `cos(θ/2) − sin(θ/2) n Ie` turning by `angle` about the unit axis `n`
    /// through the origin (right-hand rule).
    ///
    /// ```
    /// use cga_robotics::cga::{down, up, Rotor};
    /// use nalgebra::{Point3, Vector3};
    /// let r = Rotor::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
    /// let y = down(r >> up(&Point3::new(1.0, 0.0, 0.0))).unwrap();
    /// assert!((y - Point3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
    /// ```
    pub fn from_axis_angle(n: &Unit<Vector3<f64>>, angle: f64) -> Rotor {
        let (s, c) = (0.5 * angle).sin_cos();
        let (e12, e13, e23) = dual_direction(n);
        Rotor::new(c, -s * e12, -s * e13, -s * e23)
    }

    /// The rotor of a unit quaternion (same rotation).
    pub fn from_quaternion(q: &UnitQuaternion<f64>) -> Rotor {
        let q = q.quaternion();
        Rotor::new(q.w, -q.k, q.j, -q.i)
    }

    /// The unit quaternion of this (normalised) rotor.
    pub fn to_quaternion(self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            self.scalar,
            -self.e23,
            self.e13,
            -self.e12,
        ))
    }
}

impl Translator {
    /// The translator `1 − ½ t ei`, mapping `up(x)` to `up(x + t)`.
    pub fn from_vector(t: &Vector3<f64>) -> Translator {
        Translator::new(1.0, -0.5 * t.x, -0.5 * t.y, -0.5 * t.z)
    }

    /// The translation vector of a normalised translator.
    pub fn vector(self) -> Vector3<f64> {
        Vector3::new(-2.0 * self.e1i, -2.0 * self.e2i, -2.0 * self.e3i) / self.scalar
    }
}

impl PointPair {
    /// The direct (OPNS) point pair `X ∧ Y` of two points.
    pub fn from_points(x: &Point3<f64>, y: &Point3<f64>) -> PointPair {
        up(x).outer(up(y))
    }
}

impl Circle {
    /// The direct (OPNS) circle `X ∧ Y ∧ Z` through three points (a direct line when
    /// they are collinear).
    pub fn through(x: &Point3<f64>, y: &Point3<f64>, z: &Point3<f64>) -> Circle {
        up(x).outer(up(y)).outer(up(z))
    }
}

impl Sphere {
    /// The direct (OPNS) sphere `W ∧ X ∧ Y ∧ Z` through four points (a plane when they
    /// are coplanar).
    pub fn through(w: &Point3<f64>, x: &Point3<f64>, y: &Point3<f64>, z: &Point3<f64>) -> Sphere {
        up(w).outer(up(x)).outer(up(y)).outer(up(z))
    }
}

impl FlatPoint {
    /// The flat point `X ∧ ei` of a Euclidean point.
    pub fn from_point(x: &Point3<f64>) -> FlatPoint {
        let ei = Point::new(0.0, 0.0, 0.0, 0.0, 1.0);
        let fp: PointPair = up(x).outer(ei);
        FlatPoint::new(fp.e1i, fp.e2i, fp.e3i, fp.eoi)
    }
}

/// The commutator `½(A B − B A)` of two lines: the paper's line Jacobian column
/// (eq. 12). For lines it is again a line-type bivector.
pub fn line_commutator(a: Line, b: Line) -> Line {
    ga::Commutator::commutator(a, b)
}
