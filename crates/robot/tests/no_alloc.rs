//! After `Data::new`, the algorithms allocate nothing: a counting global allocator watches.

use trowel_alloc_counter::count;
use trowel_robot::*;

#[test]
fn algorithms_allocate_nothing_after_data_new() {
    let (model, brick) = arm::model_with_brick().unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, -0.4, 0.9, 0.2, 0.6, -0.3];
    let v = [0.2, 0.1, -0.3, 0.5, -0.2, 0.1];
    let a = [1.0, -0.5, 0.3, 0.0, 2.0, -1.0];
    let ((), n) = count(|| {
        for _ in 0..10 {
            forward_kinematics(&model, &mut data, &q).unwrap();
            update_frame_placements(&model, &mut data);
            frame_jacobian(&model, &mut data, &q, brick, JacobianFrame::World).unwrap();
            rnea(&model, &mut data, &q, &v, &a).unwrap();
            nonlinear_effects(&model, &mut data, &q, &v).unwrap();
            gravity(&model, &mut data, &q).unwrap();
            crba(&model, &mut data, &q).unwrap();
            aba(&model, &mut data, &q, &v, &a).unwrap();
            friction(&model, &mut data, &v, 1e-3).unwrap();
            joint_torque_regressor(&model, &mut data, &q, &v, &a).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations");
    assert_eq!(count(|| Box::new(1u8)).1, 1, "the counter works");
}
