//! The paper's 5-DOF arm under the block-control super-twisting pose controller.
//!
//! Builds the arm and the controller, starts 0.2 rad per joint away from the exact inverse
//! kinematics of the reference at `t = 0` (about 12 cm and 34° off), runs the closed loop for
//! 10 s (1 kHz control, RK4 plant) and prints the pose errors.
//!
//! ```text
//! cargo run --release -p cga-robotics --example arm_controller
//! ```

use cga_robotics::control::{
    pose_ik, Controller, Reference, SuperTwistingController, SuperTwistingGains, PAPER_IK_SEED_DEG,
};
use cga_robotics::model::Model;
use cga_robotics::simulation::{simulate, SimulationOptions};

fn main() {
    let model = Model::paper_arm();
    let reference = Reference::paper(); // x_ref = [7 cos 2t, 24, 14 + 5 sin 2t] cm
    let gains = SuperTwistingGains::default(); // k1, σ = 80, ρ = 0.5, Σ = 6, λ = 1e-3

    // Start: the exact IK solution at t = 0, plus 0.2·(1, −1, 1, −1, 1) rad.
    let seed: Vec<f64> = PAPER_IK_SEED_DEG.iter().map(|d| d.to_radians()).collect();
    let target: [f64; 6] = reference.eval(0.0).x.into();
    let mut q0 = pose_ik(&model, &target, &seed).expect("the reference is reachable");
    for (i, q) in q0.iter_mut().enumerate() {
        *q += if i % 2 == 0 { 0.2 } else { -0.2 };
    }

    let mut controller = SuperTwistingController::new(&model, gains, reference);
    let opts = SimulationOptions::default(); // 10 s, 1 ms
    let start = std::time::Instant::now();
    let run = simulate(&model, &mut controller, &q0, &[0.0; 5], &opts).expect("valid options");
    let wall = start.elapsed();

    println!("controller: {}", controller.name());
    println!("t (s)   e_pos (cm)   e_ang (deg)   |tau| max (N m)");
    for k in (0..run.len()).step_by(1000) {
        let tau = run.tau[k].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        println!(
            "{:5.1}   {:10.3e}   {:11.3e}   {:8.3}",
            run.t[k], run.e_pos[k], run.e_ang[k], tau
        );
    }
    let summary = run.summarize(0.02, 0.03);
    println!("\n{summary}");
    println!(
        "\nsimulated 10 s in {:.1} ms of wall time",
        wall.as_secs_f64() * 1e3
    );
}
