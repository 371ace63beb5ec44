//! Identification of the shipped arm in the spirit of Sec. 3.2 / Table 2: base parameters, an
//! optimised Fourier excitation, noisy simulated measurements, least squares (and, with
//! `--features sdp`, the physically consistent fit), and per-joint RMSE on a held-out trajectory.
//! Run: `cargo run --release -p trowel-robot --features sdp --example identify`.

use trowel_robot::identification::*;
use trowel_robot::{arm, RobotError};

fn main() -> Result<(), RobotError> {
    let (model, _) = arm::model_with_brick()?;
    let base = base_parameters(&model, 60, 3)?;
    println!(
        "standard parameters: {}, base parameters: {} (condition {:.1} on random states)",
        model.n_params(),
        base.rank,
        base.condition
    );
    let cfg = ExcitationConfig {
        iterations: 300,
        ..ExcitationConfig::default()
    };
    let (traj, cond) = optimize_excitation(&model, &base, &cfg)?;
    println!(
        "excitation: K = {}, ω_f = 2π·{:.1} rad/s, condition number {cond:.1}",
        traj.harmonics(),
        traj.omega_f / std::f64::consts::TAU
    );
    let train = simulate_measurements(&model, &traj, 200.0, 2.0, &MeasurementNoise::default())?;
    let (val, _) = optimize_excitation(
        &model,
        &base,
        &ExcitationConfig {
            iterations: 0,
            seed: 99,
            ..cfg
        },
    )?;
    let clean = MeasurementNoise {
        q_sigma: 0.0,
        tau_sigma: [0.0, 0.0],
        cutoff_hz: 0.0,
        ..MeasurementNoise::default()
    };
    let held_out = simulate_measurements(&model, &val, 200.0, 1.0, &clean)?;
    let ls = least_squares(&model, &base, &train)?;
    let (pred, truth) = ls.predict(&model, &base, &held_out)?;
    let rmse = rmse_per_joint(6, &pred, &truth);
    println!(
        "\nheld-out torque RMSE (N·m)   joint 1   joint 2   joint 3   joint 4   joint 5   joint 6"
    );
    println!(
        "least squares            {}",
        rmse.iter().map(|x| format!("{x:>9.4}")).collect::<String>()
    );
    #[cfg(feature = "sdp")]
    {
        use trowel_rng::Draw;
        let truth_pi = trowel_robot::model_parameters(&model);
        let mut rng = trowel_rng::seeded(21);
        let prior = nalgebra::DVector::from_iterator(
            truth_pi.len(),
            truth_pi.iter().map(|x| x * rng.range(0.7, 1.3)),
        );
        let pc = physically_consistent(&model, &train, &prior, 1e-4)?;
        // The full physically consistent π predicts through its base projection β = π_I + K π_D.
        let fit = BaseFit {
            beta: base.project(&pc.pi),
            rmse: pc.rmse.clone(),
        };
        let (pc_pred, _) = fit.predict(&model, &base, &held_out)?;
        let rmse = rmse_per_joint(6, &pc_pred, &truth);
        println!(
            "physically consistent    {}   ({} IPM iterations)",
            rmse.iter().map(|x| format!("{x:>9.4}")).collect::<String>(),
            pc.iterations
        );
    }
    println!("\n(Table 2 of the paper, real robot: 2.6772 2.8364 2.7827 0.5486 0.4570 0.5061)");
    Ok(())
}
