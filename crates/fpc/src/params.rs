//! Press parameters: a plain configuration, validated once into [`PressParams`].

use crate::Real;
use core::fmt;
use trowel_profile::{PressLimits, ProfileError, PAPER_GAP, PAPER_THICKNESS};

/// The paper's nominal travel from first contact to x_d, m.
const PAPER_TRAVEL: f64 = PAPER_THICKNESS - PAPER_GAP;

/// The share of the load cell's range from which a reading counts as saturated.
const SATURATION: f64 = 0.98;

/// Everything a press strategy needs, in SI units, before validation. Defaults are the paper's
/// simulation settings (Sec. 3.4.2); [`PressConfig::paper_experiment`] gives its experiment's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressConfig<T> {
    /// Target position x_d on the press axis, m (default 0: the axis is measured from it).
    pub x_d: T,
    /// Desired peak contact force F_d, N (default 8 N).
    pub f_d: T,
    /// Approach and contact velocity v0, m/s (default 1 mm/s).
    pub v0: T,
    /// Lowest cruise speed v_min, m/s (default 0.2 mm/s).
    pub v_min: T,
    /// Highest pressing speed v_max, m/s (default 8 mm/s).
    pub v_max: T,
    /// Maximum acceleration and deceleration A_m, m/s² (default 100 mm/s²).
    pub a_m: T,
    /// Rated acceleration A_r of Case 1, m/s² (default 80 mm/s²).
    pub a_r: T,
    /// Force-regulating coefficient k_f of the tanh law, N (default 1 N).
    pub k_f: T,
    /// Contact force that activates force-position control, N (default 0.5 N).
    pub f_activation: T,
    /// Lowest speed of Case 2 so a press always reaches x_d, m/s (default 0.05 mm/s).
    pub v_creep: T,
    /// Contact force that aborts the press, N (default 20 N).
    pub f_abort: T,
    /// Control period δt, s (default 1 ms); ticks may vary up to 10 δt.
    pub dt: T,
    /// Never command a position past x_d (default on; off reproduces Table 1 exactly).
    pub overshoot_guard: bool,
    /// Where the press starts, x_0, m: the reference holds here if a fault comes before any
    /// position was read (default x_d − (2.3 − 0.5) mm − 0.2 mm, the paper's nominal press).
    pub x_start: T,
    /// Planned first contact x_d − (thickness − gap), m (default −1.8 mm: 2.3 mm of mortar,
    /// 0.5 mm gap).
    pub x_contact: T,
    /// Travel past `x_contact` with no reading above `f_activation` before the press stops
    /// with `NoContact`, m; at most x_d − x_contact (default 0.5 mm).
    pub contact_margin: T,
    /// Largest plausible distance between the position read and the last reference, m
    /// (default 0.05 mm: the paper's arm repeats to 0.02 mm; a stale frame is one tick's motion,
    /// below 8 µm). Must exceed v_max δt.
    pub tracking_tolerance: T,
    /// Check every position against the last reference and move the reference by at most one
    /// tick's motion (default on; off runs Eq. 22 as printed, x̃ = x_c + v_r δt).
    pub tracking_guard: bool,
    /// Range of the load cell, N: 98 % of it counts as saturated (default 200 N, an assumption:
    /// the paper names its Hypersen HPS-FT060E cell and its 0.08 N resolution, not its range).
    pub sensor_range: T,
    /// The reading at rest before contact, N (default 0: the driver zeroes the cell).
    pub f_zero: T,
    /// Largest plausible distance of a reading from `f_zero` before contact, N (default 0.32 N:
    /// four resolutions of the paper's cell); below `f_activation`.
    pub zero_tolerance: T,
    /// How long a load-cell fault (saturation, a bad zero, a lost force) must last before the
    /// press stops, s (default 30 ms: three samples of a 100 Hz cell, so one bad sample is
    /// bridged).
    pub sensor_debounce: T,
    /// Run the load-cell checks (default on; off presses on whatever the cell reads, as the
    /// paper does).
    pub sensor_guard: bool,
}

impl<T: Real> PressConfig<T> {
    /// The paper's simulation settings (Sec. 3.4.2) with the guards on; the speeds and A_m are
    /// [`PressLimits::paper`]'s.
    pub fn paper() -> Self {
        let limits = PressLimits::<T>::paper();
        Self {
            x_d: T::zero(),
            f_d: T::lit(8.0),
            v0: limits.v0,
            v_min: limits.v_min,
            v_max: limits.v_max,
            a_m: limits.a_m,
            a_r: T::lit(0.08),
            k_f: T::one(),
            f_activation: T::lit(0.5),
            v_creep: T::lit(0.05e-3),
            f_abort: T::lit(20.0),
            dt: T::lit(1e-3),
            overshoot_guard: true,
            x_start: T::lit(-PAPER_TRAVEL - 0.2e-3),
            x_contact: T::lit(-PAPER_TRAVEL),
            contact_margin: T::lit(0.5e-3),
            tracking_tolerance: T::lit(0.05e-3),
            tracking_guard: true,
            sensor_range: T::lit(200.0),
            f_zero: T::zero(),
            zero_tolerance: T::lit(0.32),
            sensor_debounce: T::lit(0.03),
            sensor_guard: true,
        }
    }

    /// The paper's experiment settings (Sec. 3.5): A_m 20 mm/s², A_r 10 mm/s², k_f 2 N.
    pub fn paper_experiment() -> Self {
        Self {
            a_m: PressLimits::<T>::paper_experiment().a_m,
            a_r: T::lit(0.01),
            k_f: T::lit(2.0),
            v_creep: T::lit(0.02e-3),
            ..Self::paper()
        }
    }
}

/// Why a [`PressConfig`] was rejected: the field and its value, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamError {
    /// A field was NaN or infinite.
    NonFinite(&'static str),
    /// A field that must be positive was not.
    NonPositive {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A field exceeded (or reached, where it must stay strictly below) another.
    MustBeBelow {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The field it must stay below.
        limit_field: &'static str,
        /// That field's value.
        limit: f64,
    },
    /// A profile could not be built (feedforward planning).
    Profile(ProfileError),
    /// A mortar model was rejected.
    Model(trowel_mortar::ModelError),
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NonFinite(field) => write!(f, "`{field}` is not finite"),
            Self::NonPositive { field, value } => write!(f, "`{field}` must be > 0, got {value}"),
            Self::MustBeBelow {
                field,
                value,
                limit_field,
                limit,
            } => {
                write!(
                    f,
                    "`{field}` ({value}) must be below `{limit_field}` ({limit})"
                )
            }
            Self::Profile(e) => write!(f, "{e}"),
            Self::Model(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for ParamError {}

impl From<ProfileError> for ParamError {
    fn from(e: ProfileError) -> Self {
        Self::Profile(e)
    }
}

/// A validated [`PressConfig`]: strategies trust it and never check again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressParams<T> {
    cfg: PressConfig<T>,
    /// 1/A_r and 1/k_f, derived once so the control step multiplies instead of dividing.
    pub(crate) inv_a_r: T,
    pub(crate) inv_k_f: T,
    /// 98 % of the load cell's range, N: a reading from here on counts as saturated.
    pub(crate) f_saturated: T,
    /// How long the press counts as at rest for the zero check, s: two debounce periods.
    pub(crate) t_at_rest: T,
}

fn positive<T: Real>(field: &'static str, x: T) -> Result<T, ParamError> {
    if !x.is_finite() {
        Err(ParamError::NonFinite(field))
    } else if x > T::zero() {
        Ok(x)
    } else {
        Err(ParamError::NonPositive {
            field,
            value: x.to_f64_lossless(),
        })
    }
}

fn below<T: Real>(
    field: &'static str,
    x: T,
    limit_field: &'static str,
    limit: T,
    or_equal: bool,
) -> Result<(), ParamError> {
    if x < limit || (or_equal && x == limit) {
        Ok(())
    } else {
        Err(ParamError::MustBeBelow {
            field,
            value: x.to_f64_lossless(),
            limit_field,
            limit: limit.to_f64_lossless(),
        })
    }
}

impl<T: Real> PressParams<T> {
    /// Validates every field once: positive speeds, accelerations, forces and period;
    /// v_creep <= v_min < v_max; v0 <= v_max; A_r <= A_m; f_activation < F_d < f_abort;
    /// v_creep <= A_m δt, so the last step from creep to rest stays within A_m;
    /// x_start <= x_contact < x_d; 0 < contact_margin <= x_d − x_contact; v_max δt <
    /// tracking_tolerance; f_activation below 98 % of sensor_range; 0 < zero_tolerance <
    /// f_activation.
    pub fn new(cfg: PressConfig<T>) -> Result<Self, ParamError> {
        if !cfg.x_d.is_finite() {
            return Err(ParamError::NonFinite("x_d"));
        }
        positive("f_d", cfg.f_d)?;
        positive("v0", cfg.v0)?;
        positive("v_min", cfg.v_min)?;
        positive("v_max", cfg.v_max)?;
        positive("a_m", cfg.a_m)?;
        positive("a_r", cfg.a_r)?;
        positive("k_f", cfg.k_f)?;
        positive("f_activation", cfg.f_activation)?;
        positive("v_creep", cfg.v_creep)?;
        positive("f_abort", cfg.f_abort)?;
        positive("dt", cfg.dt)?;
        below("v_min", cfg.v_min, "v_max", cfg.v_max, false)?;
        below("v0", cfg.v0, "v_max", cfg.v_max, true)?;
        below("v_creep", cfg.v_creep, "v_min", cfg.v_min, true)?;
        below("v_creep", cfg.v_creep, "a_m * dt", cfg.a_m * cfg.dt, true)?;
        below("a_r", cfg.a_r, "a_m", cfg.a_m, true)?;
        below("f_activation", cfg.f_activation, "f_d", cfg.f_d, false)?;
        below("f_d", cfg.f_d, "f_abort", cfg.f_abort, false)?;
        for (field, x) in [
            ("x_start", cfg.x_start),
            ("x_contact", cfg.x_contact),
            ("f_zero", cfg.f_zero),
        ] {
            if !x.is_finite() {
                return Err(ParamError::NonFinite(field));
            }
        }
        below("x_start", cfg.x_start, "x_contact", cfg.x_contact, true)?;
        below("x_contact", cfg.x_contact, "x_d", cfg.x_d, false)?;
        positive("contact_margin", cfg.contact_margin)?;
        below(
            "contact_margin",
            cfg.contact_margin,
            "x_d - x_contact",
            cfg.x_d - cfg.x_contact,
            true,
        )?;
        positive("tracking_tolerance", cfg.tracking_tolerance)?;
        below(
            "v_max * dt",
            cfg.v_max * cfg.dt,
            "tracking_tolerance",
            cfg.tracking_tolerance,
            false,
        )?;
        positive("sensor_range", cfg.sensor_range)?;
        let saturated = cfg.sensor_range * T::lit(SATURATION);
        // F_d above the range is left to the saturation check: the press stops with it.
        below(
            "f_activation",
            cfg.f_activation,
            "98 % of sensor_range",
            saturated,
            false,
        )?;
        positive("zero_tolerance", cfg.zero_tolerance)?;
        below(
            "zero_tolerance",
            cfg.zero_tolerance,
            "f_activation",
            cfg.f_activation,
            false,
        )?;
        if !cfg.sensor_debounce.is_finite() {
            return Err(ParamError::NonFinite("sensor_debounce"));
        }
        if !(cfg.sensor_debounce >= T::zero()) {
            return Err(ParamError::NonPositive {
                field: "sensor_debounce",
                value: cfg.sensor_debounce.to_f64_lossless(),
            });
        }
        Ok(Self {
            cfg,
            inv_a_r: T::one() / cfg.a_r,
            f_saturated: saturated,
            t_at_rest: cfg.sensor_debounce * T::lit(2.0),
            inv_k_f: T::one() / cfg.k_f,
        })
    }

    /// The validated configuration.
    #[inline]
    pub fn config(&self) -> &PressConfig<T> {
        &self.cfg
    }

    /// The profile limits (v0, v_min, v_max, A_m), already valid.
    #[inline]
    pub fn limits(&self) -> PressLimits<T> {
        PressLimits {
            v0: self.cfg.v0,
            v_min: self.cfg.v_min,
            v_max: self.cfg.v_max,
            a_m: self.cfg.a_m,
        }
    }

    /// The same parameters aiming at another desired force, validated again.
    pub fn with_f_d(&self, f_d: T) -> Result<Self, ParamError> {
        Self::new(PressConfig { f_d, ..self.cfg })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejects(edit: impl FnOnce(&mut PressConfig<f64>)) -> ParamError {
        let mut cfg = PressConfig::paper();
        edit(&mut cfg);
        PressParams::new(cfg).unwrap_err()
    }

    #[test]
    fn paper_settings_are_valid() {
        assert!(PressParams::new(PressConfig::<f64>::paper()).is_ok());
        assert!(PressParams::new(PressConfig::<f32>::paper_experiment()).is_ok());
    }

    #[test]
    fn each_bad_field_is_named_with_its_value() {
        assert_eq!(
            rejects(|c| c.a_m = -0.1),
            ParamError::NonPositive {
                field: "a_m",
                value: -0.1
            }
        );
        assert_eq!(
            rejects(|c| c.a_r = 0.0),
            ParamError::NonPositive {
                field: "a_r",
                value: 0.0
            }
        );
        assert_eq!(
            rejects(|c| c.k_f = 0.0),
            ParamError::NonPositive {
                field: "k_f",
                value: 0.0
            }
        );
        assert_eq!(
            rejects(|c| c.v0 = f64::INFINITY),
            ParamError::NonFinite("v0")
        );
        assert_eq!(rejects(|c| c.x_d = f64::NAN), ParamError::NonFinite("x_d"));
        assert_eq!(
            rejects(|c| c.v_min = 8e-3),
            ParamError::MustBeBelow {
                field: "v_min",
                value: 8e-3,
                limit_field: "v_max",
                limit: 8e-3
            }
        );
        assert_eq!(
            rejects(|c| c.v0 = 9e-3),
            ParamError::MustBeBelow {
                field: "v0",
                value: 9e-3,
                limit_field: "v_max",
                limit: 8e-3
            }
        );
        assert!(matches!(
            rejects(|c| c.a_r = 0.2),
            ParamError::MustBeBelow { field: "a_r", .. }
        ));
        assert!(matches!(
            rejects(|c| c.f_abort = 7.0),
            ParamError::MustBeBelow { field: "f_d", .. }
        ));
        assert_eq!(
            rejects(|c| c.contact_margin = 2e-3),
            ParamError::MustBeBelow {
                field: "contact_margin",
                value: 2e-3,
                limit_field: "x_d - x_contact",
                limit: 1.8e-3
            }
        );
        assert!(matches!(
            rejects(|c| c.tracking_tolerance = 5e-6),
            ParamError::MustBeBelow {
                field: "v_max * dt",
                limit_field: "tracking_tolerance",
                ..
            }
        ));
        assert!(matches!(
            rejects(|c| c.sensor_range = 0.5),
            ParamError::MustBeBelow {
                field: "f_activation",
                limit_field: "98 % of sensor_range",
                ..
            }
        ));
        assert!(matches!(
            rejects(|c| c.x_start = -1e-3),
            ParamError::MustBeBelow {
                field: "x_start",
                ..
            }
        ));
        assert!(matches!(
            rejects(|c| c.zero_tolerance = 0.6),
            ParamError::MustBeBelow {
                field: "zero_tolerance",
                ..
            }
        ));
        assert!(matches!(
            rejects(|c| c.v_creep = 0.15e-3),
            ParamError::MustBeBelow {
                field: "v_creep",
                limit_field: "a_m * dt",
                ..
            }
        ));
    }
}
