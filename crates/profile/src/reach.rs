//! Force reachability F_R = [F_low, F_high] (Eq. 6, 7, 10).

use crate::error::{check_finite, check_non_negative, check_positive, ProfileError};
use crate::{f_hat, PressLimits, Real, TrapezoidProfile};
use trowel_mortar::MortarModel;

/// The paper's nominal mortar thickness (Sec. 3.4.2), m.
pub const PAPER_THICKNESS: f64 = 2.3e-3;
/// The paper's final joint gap between the bricks (Sec. 3.4.2), m.
pub const PAPER_GAP: f64 = 0.5e-3;

/// Where a press starts and how far it has to go: the travel of the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Travel<T> {
    /// Penetration at the start, m (0 at first contact).
    pub p_start: T,
    /// Distance left to the target, m.
    pub distance: T,
    /// Contact force already on the brick at the start, N (0 at first contact).
    pub f_start: T,
}

impl<T: Real> Travel<T> {
    /// From first contact: mortar `thickness` and final joint `gap` (m) give a travel of
    /// thickness − gap. Validates thickness > 0 and 0 <= gap < thickness.
    pub fn from_contact(thickness: T, gap: T) -> Result<Self, ProfileError> {
        let thickness = check_positive("thickness", thickness)?;
        let gap = check_non_negative("gap", gap)?;
        if gap >= thickness {
            return Err(ProfileError::NonPositive {
                field: "thickness - gap",
                value: (thickness - gap).to_f64_lossless(),
            });
        }
        Ok(Self {
            p_start: T::zero(),
            distance: thickness - gap,
            f_start: T::zero(),
        })
    }

    /// Mid-press: penetration `p_start` and force `f_start` now, `distance` still to go.
    pub fn mid_press(p_start: T, distance: T, f_start: T) -> Result<Self, ProfileError> {
        Ok(Self {
            p_start: check_non_negative("p_start", p_start)?,
            distance: check_non_negative("distance", distance)?,
            f_start: check_finite("f_start", f_start)?,
        })
    }

    /// The paper's nominal press (Sec. 3.4.2): 2.3 mm of mortar, 0.5 mm final gap.
    pub fn paper() -> Self {
        Self {
            p_start: T::zero(),
            distance: T::lit(PAPER_THICKNESS - PAPER_GAP),
            f_start: T::zero(),
        }
    }
}

/// The reachable range of peak force and the cruise speeds at its ends (Eq. 7, 10).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach<T> {
    /// Lowest reachable peak force F_low = h_f(v_min), N.
    pub low: T,
    /// Highest reachable peak force F_high = h_f(v_s,max), N.
    pub high: T,
    /// Cruise speed at the low end, m/s.
    pub v_s_low: T,
    /// Cruise speed at the high end: v_max, or the largest that fits in the travel, m/s.
    pub v_s_high: T,
}

impl<T: Real> Reach<T> {
    /// Whether `f_d` lies in [low, high].
    #[inline]
    pub fn contains(&self, f_d: T) -> bool {
        f_d >= self.low && f_d <= self.high
    }
}

/// The largest cruise speed a trapezoid over `distance` can reach from `v0` at `a_m`: the
/// triangle peak √((2 A d + v0²)/2).
#[inline]
pub(crate) fn v_fit<T: Real>(v0: T, a_m: T, distance: T) -> T {
    let two = T::lit(2.0);
    ((two * a_m * distance + v0 * v0) / two).square_root()
}

/// F_R for `travel` under `limits` (Eq. 10): h_f is non-decreasing in v_s, so the ends of the
/// range are the slowest and fastest admissible cruise speeds. When v_max does not fit in the
/// travel, F_high is taken at the largest cruise speed that does.
pub fn reachability<T: Real, M: MortarModel<T>>(
    model: &M,
    limits: &PressLimits<T>,
    travel: &Travel<T>,
) -> Result<Reach<T>, ProfileError> {
    reachability_by(limits, travel, |profile| {
        travel.f_start + f_hat(model, profile)
    })
}

/// [`reachability`] with the peak force of a profile given by `peak` instead of a mortar
/// model's F_hat: for a controller whose prediction is not a [`MortarModel`] (one that knows
/// the mortar relaxes). `peak` must be non-decreasing in the cruise speed.
pub fn reachability_by<T: Real, F: Fn(&TrapezoidProfile<T>) -> T>(
    limits: &PressLimits<T>,
    travel: &Travel<T>,
    peak: F,
) -> Result<Reach<T>, ProfileError> {
    let v_s_high = limits
        .v_max
        .at_most(v_fit(limits.v0, limits.a_m, travel.distance));
    let v_s_low = limits.v_min.at_most(v_s_high);
    let at = |v_s: T| -> Result<T, ProfileError> {
        let profile =
            TrapezoidProfile::build(limits.v0, v_s, limits.a_m, travel.p_start, travel.distance)?;
        Ok(peak(&profile))
    };
    Ok(Reach {
        low: at(v_s_low)?,
        high: at(v_s_high)?,
        v_s_low,
        v_s_high,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::format;
    use trowel_mortar::Identified;

    #[test]
    fn paper_settings_give_5_96_and_9_73_newtons() {
        // Sec. 3.4.2: "the lowest and highest maximum contact forces ... are 5.96 N and 9.73 N".
        let r = reachability(
            &Identified::<f64>::paper(),
            &PressLimits::paper(),
            &Travel::paper(),
        )
        .unwrap();
        assert_eq!(format!("{:.2} {:.2}", r.low, r.high), "5.96 9.73");
        assert_eq!(r.v_s_low, 0.2e-3);
        assert_eq!(r.v_s_high, 8e-3);
    }

    #[test]
    fn reachability_matches_the_hand_derivation() {
        // By hand (paper units): F = b D + a ∫ v dp. At v_s = 8: ramps (8³−1)/300 + 8³/300 and
        // cruise 8 (1.8 − 0.315 − 0.32), so ∫ v dp = 12.7300 mm²/s.
        let high = 3.25 * 1.8 + 0.305 * ((512.0 - 1.0) / 300.0 + 512.0 / 300.0 + 8.0 * 1.165);
        // At v_s = 0.2: (1 − 0.008)/300 + 0.008/300 + 0.2 (1.8 − 0.0048 − 0.0002).
        let low = 3.25 * 1.8 + 0.305 * ((1.0 - 0.008) / 300.0 + 0.008 / 300.0 + 0.2 * 1.795);
        let r = reachability(
            &Identified::<f64>::paper(),
            &PressLimits::paper(),
            &Travel::paper(),
        )
        .unwrap();
        assert!(
            (r.low - low).abs() < 1e-12 && (r.high - high).abs() < 1e-12,
            "{r:?}"
        );
    }

    #[test]
    fn short_travel_caps_the_cruise_speed() {
        let travel = Travel::<f64>::from_contact(0.9e-3, 0.5e-3).unwrap();
        let r = reachability(&Identified::paper(), &PressLimits::paper(), &travel).unwrap();
        assert!((r.v_s_high - v_fit(1e-3, 0.1, 0.4e-3)).abs() < 1e-15);
        assert!(r.v_s_high < 8e-3 && r.low < r.high);
    }

    #[test]
    fn bad_travel_names_the_field() {
        assert!(matches!(
            Travel::<f64>::from_contact(0.4e-3, 0.5e-3),
            Err(ProfileError::NonPositive {
                field: "thickness - gap",
                ..
            })
        ));
        assert!(matches!(
            Travel::<f64>::from_contact(2.3e-3, -0.1e-3),
            Err(ProfileError::Negative { field: "gap", .. })
        ));
    }
}
