//! Robot arm model and rigid-body dynamics for trowel (Zhou et al. 2025, Sec. 3.1-3.2).
//!
//! An immutable [`Model`] built once from URDF and a [`Data`] workspace the algorithms write
//! into, so a control loop allocates nothing after `Data::new`:
//!
//! ```
//! use trowel_robot::{rnea, Data, Model};
//! let model = trowel_robot::arm::model().unwrap();
//! let mut data = Data::new(&model);
//! let q = [0.0, -0.5, 1.0, 0.0, 0.5, 0.0];
//! let tau = rnea(&model, &mut data, &q, &[0.0; 6], &[0.0; 6]).unwrap();
//! assert!(tau[1].abs() > 1.0); // the shoulder holds the arm against gravity
//! ```
//!
//! Algorithms follow the field's names: [`forward_kinematics`], [`frame_jacobian`], [`rnea`],
//! [`crba`], [`nonlinear_effects`], [`gravity`], [`aba`], [`friction`], and
//! [`joint_torque_regressor`] (Eq. 25). Spatial vectors are [linear; angular].
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod aba;
pub mod arm;
mod check;
pub mod control;
mod crba;
mod data;
mod error;
mod friction;
pub mod identification;
pub mod ik;
mod kinematics;
mod model;
pub mod planning;
mod regressor;
mod rnea;
pub mod spatial;
mod urdf;

pub use aba::{aba, aba_from_kinematics, aba_with_armature};
pub use crba::crba;
pub use data::{AbaData, Data, DynamicsData, KinematicsData, RegressorData};
pub use error::{IoError, RobotError};
pub use friction::{friction, friction_linearised};
pub use kinematics::{
    forward_kinematics, frame_jacobian, frame_jacobian_from_kinematics, frame_placement,
    update_frame_placements, JacobianFrame,
};
pub use model::{Frame, FrameId, Friction, Joint, JointKind, JointLimits, Model};
pub use regressor::{joint_torque_regressor, model_parameters, with_parameters, PARAMS_PER_BODY};
pub use rnea::{gravity, nonlinear_effects, rnea, rnea_with_external};
