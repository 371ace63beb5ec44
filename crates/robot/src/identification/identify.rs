//! One entry point for identification: the method by name, the base parameters found for it,
//! and the fit it names, so a caller (the Python binding, a CLI) only chooses and converts.

use super::base::{base_parameters, BaseParameters, BASE_STATES};
use super::fit::least_squares;
use super::measure::Samples;
use crate::{Model, RobotError};
use nalgebra::DVector;

/// How [`identify`] fits the dynamics. Parse one from its [`Method::name`] with `str::parse`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Method {
    /// Ordinary least squares on the base parameters ([`super::least_squares`]).
    #[default]
    LeastSquares,
    /// Least squares on the full parameters with every body realisable and friction
    /// non-negative (`physically_consistent`); needs the `sdp` feature.
    PhysicallyConsistent,
}

impl Method {
    /// Every method, in the order [`Method::NAMES`] lists them.
    pub const ALL: [Method; 2] = [Method::LeastSquares, Method::PhysicallyConsistent];

    /// The names `str::parse` accepts, one per method: the Python API's `method=` strings.
    pub const NAMES: [&'static str; 2] = [
        Method::LeastSquares.name(),
        Method::PhysicallyConsistent.name(),
    ];

    /// The method's snake_case name.
    pub const fn name(self) -> &'static str {
        match self {
            Method::LeastSquares => "least_squares",
            Method::PhysicallyConsistent => "physically_consistent",
        }
    }

    /// Whether this build can run the method: `PhysicallyConsistent` needs the `sdp` feature.
    pub const fn is_available(self) -> bool {
        match self {
            Method::LeastSquares => true,
            Method::PhysicallyConsistent => cfg!(feature = "sdp"),
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = RobotError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| RobotError::UnknownName {
                what: "identification method",
                name: s.to_string(),
                known: &Method::NAMES,
            })
    }
}

/// Settings of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifySettings {
    /// Which fit.
    pub method: Method,
    /// Random states of the base-parameter QR ([`super::base_parameters`]).
    pub base_states: usize,
    /// Seed of those states.
    pub seed: u64,
    /// The parameters π (regressor order) a physically consistent fit is pulled toward, e.g.
    /// CAD values; `None` takes the model's own ([`crate::model_parameters`]). Least squares
    /// ignores it.
    pub prior: Option<DVector<f64>>,
    /// Weight λ of that pull, relative to the mean diagonal of WᵀW/N (least squares ignores it).
    pub weight: f64,
}

impl Default for IdentifySettings {
    fn default() -> Self {
        Self {
            method: Method::LeastSquares,
            base_states: BASE_STATES,
            seed: 1,
            prior: None,
            // Small enough that the data decide every direction they see.
            weight: 1e-4,
        }
    }
}

/// The result of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// The method that produced it.
    pub method: Method,
    /// The base parameters β is expressed in (β = π_I + K π_D).
    pub base: BaseParameters,
    /// The estimate of β, one per column in `base.independent`.
    pub beta: DVector<f64>,
    /// Per-joint RMSE of the fit on its own samples, N·m.
    pub rmse: Vec<f64>,
    /// The full parameters π (regressor order), every body realisable: physically consistent
    /// fits only.
    pub pi: Option<DVector<f64>>,
}

impl Identification {
    /// Torques predicted at `samples` (their `tau` is not read), stacked joint-fastest, N·m.
    pub fn predict(&self, model: &Model, samples: &Samples) -> Result<DVector<f64>, RobotError> {
        super::predict(model, &self.base.independent, &self.beta, samples)
    }
}

/// Identifies `model`'s dynamics from `samples` by `settings.method`: finds the base
/// parameters, then fits β by least squares, or π under the physical-consistency constraints
/// and projects it onto β. A method this build lacks is an error before any work is done.
pub fn identify(
    model: &Model,
    samples: &Samples,
    settings: &IdentifySettings,
) -> Result<Identification, RobotError> {
    let base = || base_parameters(model, settings.base_states, settings.seed);
    match settings.method {
        Method::LeastSquares => {
            let base = base()?;
            let fit = least_squares(model, &base, samples)?;
            Ok(Identification {
                method: settings.method,
                base,
                beta: fit.beta,
                rmse: fit.rmse,
                pi: None,
            })
        }
        #[cfg(feature = "sdp")]
        Method::PhysicallyConsistent => {
            let base = base()?;
            let own;
            let prior = match &settings.prior {
                Some(p) => p,
                None => {
                    own = crate::model_parameters(model);
                    &own
                }
            };
            let fit = super::physically_consistent(model, samples, prior, settings.weight)?;
            Ok(Identification {
                method: settings.method,
                beta: base.project(&fit.pi),
                base,
                rmse: fit.rmse,
                pi: Some(fit.pi),
            })
        }
        #[cfg(not(feature = "sdp"))]
        Method::PhysicallyConsistent => Err(RobotError::MissingFeature {
            what: "identification method `physically_consistent`",
            feature: "sdp",
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_method_parses_from_its_name_and_nothing_else_does() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
            assert_eq!(m.to_string(), m.name());
        }
        assert_eq!(Method::NAMES, ["least_squares", "physically_consistent"]);
        let err = "ordinary".parse::<Method>().unwrap_err();
        assert_eq!(
            err,
            RobotError::UnknownName {
                what: "identification method",
                name: "ordinary".into(),
                known: &Method::NAMES,
            }
        );
        let msg = err.to_string();
        assert!(
            msg.contains("`ordinary`") && Method::NAMES.iter().all(|n| msg.contains(n)),
            "{msg}"
        );
        // Names are exact: no case folding, no trimming.
        assert!("Least_Squares".parse::<Method>().is_err());
        assert!(" least_squares".parse::<Method>().is_err());
    }

    #[test]
    fn the_default_is_least_squares_which_every_build_has() {
        assert_eq!(IdentifySettings::default().method, Method::LeastSquares);
        assert!(Method::LeastSquares.is_available());
        assert_eq!(
            Method::PhysicallyConsistent.is_available(),
            cfg!(feature = "sdp")
        );
    }
}
