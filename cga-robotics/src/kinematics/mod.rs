//! Kinematics of a kinematic tree (a serial chain is one): placements by motor products,
//! then Jacobians, and every named frame.
//!
//! [`placements`](forward_kinematics::placements) composes the joint motors;
//! [`forward_kinematics`](forward_kinematics::forward_kinematics) adds the tool frame,
//! point and line; [`update_axes_and_coms`](forward_kinematics::update_axes_and_coms)
//! moves every joint axis and centre of mass; [`compute_jacobians`](jacobian::compute_jacobians)
//! builds the paper's point and line Jacobians and the geometric Jacobian from them;
//! [`frames`] gives any frame's placement, velocity, acceleration and Jacobian.

pub(crate) mod bodies;
pub mod center_of_mass;
pub mod forward_kinematics;
pub mod frames;
pub mod jacobian;
mod sincos;
