//! Dynamic identification (Sec. 3.2, Eq. 24-26): base parameters by pivoted QR, Fourier
//! excitation optimised for the condition number, simulated measurements with filtering, and
//! least-squares or physically consistent estimation, chosen by [`Method`] in [`identify`].

mod base;
mod excitation;
mod fit;
mod identify;
mod measure;
mod qr;
#[cfg(feature = "sdp")]
mod sdp;

pub use base::{base_parameters, BaseParameters, BASE_STATES};
pub use excitation::{
    optimize_excitation, plan_excitation, Excitation, ExcitationConfig, FourierTrajectory,
    TrajectorySamples,
};
pub use fit::{least_squares, predict, rmse_per_joint, BaseFit};
pub use identify::{identify, Identification, IdentifySettings, Method};
pub use measure::{filtfilt_butterworth2, simulate_measurements, MeasurementNoise, Samples};
#[cfg(feature = "sdp")]
pub use sdp::{physically_consistent, ConsistentFit};
