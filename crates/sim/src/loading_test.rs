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

    /// What the adaptive strategy is told of a stiffening batch whose identified law is
    /// F = (a v + b) p, activating at `f_act` (N); `None` when the batch does not stiffen. The
    /// elastic part of K is K_e = K b / (b + a v), K less the identified law's viscous share at
    /// the test's speed v; the rest follows from F = K_e pⁿ at p_a = (f_act / K_e)^(1/n).
    pub fn power_prior(&self, a: f64, b: f64, f_act: f64) -> Option<PowerPrior> {
        if !self.stiffens() {
            return None;
        }
        let n = self.exponent;
        let k_e = self.k * b / (b + a * self.speed);
        let origin = (f_act.max(0.0) / k_e).powf(1.0 / n);
        let tangent = n * k_e * origin.powf(n - 1.0);
        let prior = PowerPrior {
            exponent: n,
            origin,
            stiffening: 0.5 * n * (n - 1.0) * k_e * origin.powf(n - 2.0),
            a: a * tangent / b,
            b: tangent,
        };
        let positive = [prior.origin, prior.stiffening, prior.b];
        let usable = n <= 3.0
            && positive.iter().all(|x| x.is_finite() && *x > 0.0)
            && prior.a.is_finite()
            && prior.a >= 0.0;
        usable.then_some(prior)
    }
}

/// The loading test's law as the adaptive strategy's prior (`trowel_fpc`'s power shape): its
/// stiffening from the penetration at activation on, and the identified law linearised there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerPrior {
    /// The exponent n.
    pub exponent: f64,
    /// The penetration at activation p_a, m.
    pub origin: f64,
    /// The stiffening q₀ = ½ n (n − 1) K_e p_aⁿ⁻², N/m²: half the elastic curvature there.
    pub stiffening: f64,
    /// The identified a scaled as b is, N·s/m².
    pub a: f64,
    /// The tangent stiffness at activation n K_e p_aⁿ⁻¹, N/m.
    pub b: f64,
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
        assert_eq!(straight.power_prior(3.05e5, 3.25e3, 0.5), None);
    }

    #[test]
    fn the_power_prior_is_the_elastic_law_at_the_activation_penetration() {
        // F = K p^1.5 and no viscous share (a = 0): p_a carries 1 N, b is F' there and q₀ half
        // F'', both by central differences of the law itself.
        let l = Loading {
            exponent: 1.5,
            exponent_sigma: 0.01,
            k: 1e5,
            speed: 1e-3,
        };
        let f = |p: f64| 1e5 * p.powf(1.5);
        let prior = l.power_prior(0.0, 3.25e3, 1.0).unwrap();
        let p_a = prior.origin;
        assert!((f(p_a) - 1.0).abs() < 1e-9);
        let h = 1e-3 * p_a;
        let slope = (f(p_a + h) - f(p_a - h)) / (2.0 * h);
        let half_curvature = 0.5 * (f(p_a + h) - 2.0 * f(p_a) + f(p_a - h)) / (h * h);
        assert!((prior.b - slope).abs() < 1e-6 * slope);
        assert!((prior.stiffening - half_curvature).abs() < 1e-5 * half_curvature);
        assert_eq!(prior.a, 0.0);
        // With a viscous share, K_e is K less it at the test's speed, and a scales as b.
        let (a, b) = (3.25e5, 3.25e3);
        let with_a = l.power_prior(a, b, 1.0).unwrap();
        let k_e = 1e5 * b / (b + a * 1e-3);
        assert!((k_e * with_a.origin.powf(1.5) - 1.0).abs() < 1e-9);
        assert!((with_a.a / with_a.b - a / b).abs() < 1e-9 * a / b);
    }
}
