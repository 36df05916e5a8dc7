//! Shared helpers of the speed tests: a deterministic generator and generated long chains.

use cga_robotics::chain::{Body, Chain, Joint, JointKind, ToolFrame};
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

/// xorshift64*: deterministic and dependency-free.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    #[allow(dead_code)]
    pub fn vector(&mut self, n: usize, r: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-r, r)).collect()
    }
}

/// A generated serial chain of `n` joints (revolute about varying axes, every fifth one
/// prismatic), links 0.1 m long with small random masses and inertias.
pub fn generated_chain(n: usize, seed: u64) -> Chain {
    let mut rng = Rng(seed);
    let mut joints = Vec::with_capacity(n);
    let mut bodies = Vec::with_capacity(n);
    let mut origin = Point3::origin();
    for i in 0..n {
        let dir = Unit::new_normalize(Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(0.2, 1.0),
        ));
        let kind = if i % 5 == 4 {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        let rot = UnitQuaternion::from_euler_angles(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        joints.push(Joint {
            name: format!("j{i}"),
            kind,
            point: origin,
            direction: dir,
            limits: None,
            frame: Isometry3::from_parts(Translation3::from(origin.coords), rot),
            mimic: None,
        });
        let step = Vector3::new(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0.1);
        let d = [
            rng.uniform(1e-3, 2e-3),
            rng.uniform(1e-3, 2e-3),
            rng.uniform(1e-3, 2e-3),
        ];
        bodies.push(Body {
            name: format!("b{i}"),
            mass: rng.uniform(0.5, 1.5),
            com: origin + step * 0.5,
            inertia: Matrix3::from_diagonal(&Vector3::new(d[1] + d[2], d[0] + d[2], d[0] + d[1])),
        });
        origin += step;
    }
    Chain {
        name: format!("generated_{n}"),
        joints,
        bodies,
        tool: ToolFrame {
            name: "tool".into(),
            pose: Isometry3::from_parts(
                Translation3::from(origin.coords),
                UnitQuaternion::identity(),
            ),
            body: None,
        },
        parents: Vec::new(),
        frames: Vec::new(),
        base: None,
    }
}
