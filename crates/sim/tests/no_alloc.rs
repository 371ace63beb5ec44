//! The control tick of a whole arm press allocates nothing: strategy step, press line IK, joint
//! controller with feedforward, and the ABA substeps with contact.

use trowel_alloc_counter::count;
use trowel_fpc::{Feedback, Measurement, PressStrategy, Stage};
use trowel_sim::plant::{target_pose, ArmPlant};
use trowel_sim::{BrickSpec, Scenario};

#[test]
fn an_arm_press_control_loop_allocates_nothing() {
    let cfg = Scenario::default().to_si().unwrap();
    let brick = BrickSpec {
        thickness: 2.5e-3,
        ..cfg.brick(1).unwrap()
    };
    let mut plant = ArmPlant::new(&cfg, &brick, target_pose()).unwrap();
    let fb = Feedback::new(cfg.press_params(8.0).unwrap(), cfg.mortar().model);
    let mut state = fb.initial_state();
    let dt = 1e-3;
    let (ticks, n) = count(|| {
        let mut ticks = 0;
        for _ in 0..5000 {
            let ps = plant.state();
            let out = fb.step(
                &mut state,
                &Measurement {
                    x: ps.x,
                    f_c: ps.f_contact,
                    dt,
                },
            );
            plant.tick(&out.command, ps.f_contact, dt).unwrap();
            ticks += 1;
            if out.stage == Stage::Done {
                break;
            }
        }
        ticks
    });
    assert!(
        ticks > 500 && state.stage == Stage::Done,
        "{ticks} ticks, {:?}",
        state.stage
    );
    assert_eq!(n, 0, "{n} allocations over {ticks} ticks");
}
