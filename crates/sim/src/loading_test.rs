//! The loading test: the hold test's press of the calibration brick (`hold_test.rs`), read while
//! it loads. At the baseline speed the identified law (Eq. 28) is a force proportional to the
//! penetration, so its loading curve is straight. A mortar that stiffens as it is squeezed
//! (a Hunt-Crossley pⁿ with n > 1) bends it upward. Fitting F = K (x − x₀)ⁿ to the readings, with
//! the contact x₀ free (the integrator only knows where the force began to rise), tells the
//! adaptive strategy whether the batch stiffens and by how much. The fit sees only readings
//! through the real chain, as a real loading test does.

use crate::config::{BrickStream, SimConfig};
use crate::hold_test::CalibrationPress;
use crate::SimError;

/// Readings below this are left out of the fit, N: near contact the noise dominates them.
const LOAD_MIN_N: f64 = 0.5;
/// The contacts x₀ tried, m: ±0.5 mm about first contact, in 5 µm steps.
const X0_SPAN: f64 = 5e-4;
const X0_STEPS: usize = 200;
/// The least n − 1 that counts as stiffening, whatever the fit's own uncertainty says: a gripper
/// or a sensor lag bends a curve by a few per cent.
pub const MIN_STIFFENING: f64 = 0.05;

/// What the loading test found: F = K (x − x₀)ⁿ at the baseline speed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Loading {
    /// The exponent n (1: the identified law's straight stiffness).
    pub exponent: f64,
    /// The fit's standard error of n.
    pub exponent_sigma: f64,
    /// K, N/mⁿ, at the baseline speed.
    pub k: f64,
    /// The baseline speed the brick was pressed at, m/s.
    pub speed: f64,
}

impl Loading {
    /// Whether the batch stiffens: n − 1 above both [`MIN_STIFFENING`] and three standard errors.
    pub fn stiffens(&self) -> bool {
        self.exponent - 1.0 > MIN_STIFFENING.max(3.0 * self.exponent_sigma)
    }

    /// The stiffening q₀ (N/m²) the adaptive strategy starts a press from: half the curvature
    /// F''(p) = n (n − 1) K_e pⁿ⁻² of the elastic part at the middle penetration of a press from
    /// `f_act` to `f_d` (N), where K_e = K b / (b + a v) is K less the identified law's viscous
    /// share at the test's speed. 0 when the batch does not stiffen.
    pub fn stiffening(&self, a: f64, b: f64, f_act: f64, f_d: f64) -> f64 {
        if !self.stiffens() {
            return 0.0;
        }
        let n = self.exponent;
        let at = |f: f64| (f.max(0.0) / self.k).powf(1.0 / n);
        let p_mid = 0.5 * (at(f_act) + at(f_d));
        let k_e = self.k * b / (b + a * self.speed);
        let q = 0.5 * n * (n - 1.0) * k_e * p_mid.powf(n - 2.0);
        if q.is_finite() {
            q
        } else {
            0.0
        }
    }
}

/// Presses `cfg`'s calibration brick (the hold test's,
/// [`crate::hold_test::CALIBRATION_BRICK`]) at the baseline speed to the nominal travel, reads
/// the load cell on its own noise stream, and fits the loading curve; `None` when too few
/// readings rise above [`LOAD_MIN_N`] to fit.
pub fn loading_test(cfg: &SimConfig) -> Result<Option<Loading>, SimError> {
    let mut press = CalibrationPress::new(cfg)?;
    let (v, dt) = (press.v, press.dt);
    let mut cell = press.zeroed_cell(cfg, BrickStream::Loading, 0.0);
    let press_ticks = (press.travel / v / dt).round() as usize;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    let mut last = f64::NAN;
    for k in 1..=press_ticks {
        let position = v * dt * k as f64;
        let f = press.contact.step(position, dt);
        let raw = cell.read(k as f64 * dt, f);
        let r = cell.contact_force(raw, 0.0, 0.0);
        if r.is_finite() && r != last {
            last = r;
            if r > LOAD_MIN_N {
                x.push(position);
                y.push(r);
            }
        }
    }
    Ok(
        fit_power_law(&x, &y).map(|(exponent, exponent_sigma, k)| Loading {
            exponent,
            exponent_sigma,
            k,
            speed: v,
        }),
    )
}

/// Fits y = K (x − x₀)ⁿ: for each x₀ on a grid, n and ln K by least squares on the logarithms;
/// the x₀ whose curve leaves the least squared error in y wins. Returns (n, its standard error,
/// K), or `None` with fewer than 10 points.
pub fn fit_power_law(x: &[f64], y: &[f64]) -> Option<(f64, f64, f64)> {
    if x.len() < 10 || x.len() != y.len() {
        return None;
    }
    let x_first = x.iter().copied().fold(f64::INFINITY, f64::min);
    let n_pts = x.len() as f64;
    let w: Vec<f64> = y.iter().map(|&yi| yi.ln()).collect();
    let w_mean = w.iter().sum::<f64>() / n_pts;
    let mut best: Option<(f64, f64, f64, f64)> = None;
    for g in 0..=X0_STEPS {
        let x0 = -X0_SPAN + 2.0 * X0_SPAN * g as f64 / X0_STEPS as f64;
        if x0 >= x_first {
            break;
        }
        let u: Vec<f64> = x.iter().map(|&xi| (xi - x0).ln()).collect();
        let u_mean = u.iter().sum::<f64>() / n_pts;
        let (mut suu, mut suw) = (0.0, 0.0);
        for (&ui, &wi) in u.iter().zip(&w) {
            suu += (ui - u_mean) * (ui - u_mean);
            suw += (ui - u_mean) * (wi - w_mean);
        }
        if !(suu > 0.0) {
            continue;
        }
        let n = suw / suu;
        let ln_k = w_mean - n * u_mean;
        let k = ln_k.exp();
        let sse: f64 = x
            .iter()
            .zip(y)
            .map(|(&xi, &yi)| (yi - k * (xi - x0).powf(n)).powi(2))
            .sum();
        let sse_log: f64 = u
            .iter()
            .zip(&w)
            .map(|(&ui, &wi)| (wi - ln_k - n * ui).powi(2))
            .sum();
        let sigma = (sse_log / (n_pts - 2.0) / suu).sqrt();
        if sse.is_finite() && best.is_none_or(|b| sse < b.0) {
            best = Some((sse, n, sigma, k));
        }
    }
    best.map(|(_, n, sigma, k)| (n, sigma, k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fit_recovers_a_power_law_with_an_unknown_contact() {
        // y = 2e4 (x − 0.12 mm)^1.4 above 0.5 N, with ±0.02 N of deterministic ripple: the fit
        // must find n within its own 3σ and within 0.02, and the contact offset is not given.
        let (k, n, x0) = (2e4_f64, 1.4, 1.2e-4);
        let mut x = Vec::new();
        let mut y = Vec::new();
        for i in 0..400 {
            let xi = 2e-4 + 2e-3 * i as f64 / 400.0;
            let yi = k * (xi - x0).powf(n) + 0.02 * (i as f64 * 0.7).sin();
            if yi > LOAD_MIN_N {
                x.push(xi);
                y.push(yi);
            }
        }
        let (n_fit, sigma, _) = fit_power_law(&x, &y).unwrap();
        assert!((n_fit - n).abs() < 0.02, "n {n_fit}");
        assert!(
            (n_fit - n).abs() < 3.0 * sigma + 0.01,
            "n {n_fit} ± {sigma}"
        );
        // A straight line through the same span does not stiffen.
        let y1: Vec<f64> = x.iter().map(|&xi| 3.25e3 * (xi - x0)).collect();
        let (n1, s1, k1) = fit_power_law(&x, &y1).unwrap();
        let straight = Loading {
            exponent: n1,
            exponent_sigma: s1,
            k: k1,
            speed: 1e-3,
        };
        assert!((n1 - 1.0).abs() < 1e-6, "n {n1}");
        assert!(!straight.stiffens());
        assert_eq!(straight.stiffening(3.05e5, 3.25e3, 0.5, 8.0), 0.0);
    }

    #[test]
    fn the_prior_stiffening_is_half_the_curvature_at_the_middle_penetration() {
        // F = K p^1.5 and no viscous share (a = 0): q₀ is half F'' at p_mid, halfway between the
        // penetrations of 1 N and 9 N, by a central difference.
        let l = Loading {
            exponent: 1.5,
            exponent_sigma: 0.01,
            k: 1e5,
            speed: 1e-3,
        };
        let f = |p: f64| 1e5 * p.powf(1.5);
        let (p1, p9) = (
            (1.0f64 / 1e5).powf(1.0 / 1.5),
            (9.0f64 / 1e5).powf(1.0 / 1.5),
        );
        let p_mid = 0.5 * (p1 + p9);
        let h = 1e-3 * p_mid;
        let q = 0.5 * (f(p_mid + h) - 2.0 * f(p_mid) + f(p_mid - h)) / (h * h);
        assert!((l.stiffening(0.0, 3.25e3, 1.0, 9.0) - q).abs() < 1e-5 * q);
        // The viscous share at the test's speed is taken off K.
        let with_a = l.stiffening(3.25e5, 3.25e3, 1.0, 9.0);
        assert!((with_a - q * 3.25e3 / (3.25e3 + 3.25e5 * 1e-3)).abs() < 1e-5 * q);
    }
}
