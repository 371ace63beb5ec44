//! The Rust side of the C example's test: the same Fig. 9 press (F_d = 8 N, 2.5 mm, f64)
//! through `trowel_fpc::axis::run_axis_press`, printed in the format of
//! `examples/fig9_press.c`, so `scripts/test-firmware.sh` can compare the two outputs byte for
//! byte (`cargo run -p trowel-c --bin fig9_reference`). A binary, not an example, so building
//! it does not compile the dev-dependencies (cbindgen).

use trowel_fpc::axis::{run_axis_press, AxisScenario};
use trowel_fpc::{Feedback, PressConfig, PressParams, Stage};
use trowel_mortar::{plant::Rate, Identified};
use trowel_profile::{feedforward, reachability, PressLimits, Travel};

/// `%.17g` and the bits, as the C example prints a double.
fn line(name: &str, x: f64) {
    // `{:e}` with 16 digits after the point is C's %.17g for these magnitudes' bits; the hex
    // bits are what the comparison relies on.
    println!("{name} {} 0x{:016x}", g17(x), x.to_bits());
}

/// C's `%.17g` for finite doubles.
fn g17(x: f64) -> String {
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    let exp = x.abs().log10().floor() as i32;
    if (-5..17).contains(&exp) {
        let s = format!("{:.*}", (16 - exp).max(0) as usize, x);
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        s
    } else {
        let s = format!("{:.16e}", x);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        let e: i32 = e.parse().unwrap_or(0);
        format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = PressParams::new(PressConfig {
        f_d: 8.0,
        ..PressConfig::paper()
    })?;
    let mortar = Identified::<f64>::paper();
    let travel = Travel::from_contact(2.3e-3, 0.5e-3)?;
    let reach = reachability(&mortar, &PressLimits::paper(), &travel)?;
    let ff = feedforward(&mortar, &PressLimits::paper(), &travel, 8.0)?;
    let controller = Feedback::new(params, mortar);
    let s = run_axis_press(
        &controller,
        &mut Rate::new(mortar),
        &AxisScenario::with_thickness(2.5e-3),
        |_| {},
    );
    line("reach_low_n", reach.low);
    line("reach_high_n", reach.high);
    line("feedforward_v_s_m_s", ff.profile.v_s());
    line("f_max_n", s.f_max);
    line("position_error_m", s.position_error);
    println!("ticks {}", s.ticks);
    println!(
        "stage {}",
        if s.stage == Stage::Done {
            "done"
        } else {
            "not-done"
        }
    );
    println!(
        "unreachable {}",
        if s.unreachable.is_some() { "yes" } else { "no" }
    );
    Ok(())
}
