//! What a real press can have: values outside these ranges are typing errors, not experiments.
//! Below both the scenario (which checks what people write) and the configuration (which
//! derives defaults from them), so neither reaches into the other.

/// Mortar thickness, mm.
pub const THICKNESS_MM: (f64, f64) = (0.05, 20.0);
/// Final joint gap, mm.
pub const GAP_MM: (f64, f64) = (0.0, 10.0);
/// Speeds, mm/s.
pub const SPEED_MM_S: (f64, f64) = (1e-4, 500.0);
/// Accelerations, mm/s².
pub const ACCEL_MM_S2: (f64, f64) = (1e-3, 1e5);
/// Forces (activation, abort, k_f, a desired peak force), N.
pub const FORCE_N: (f64, f64) = (1e-3, 1e4);
/// Control and sensor rates, Hz.
pub const RATE_HZ: (f64, f64) = (1.0, 1e5);
/// Mortar a, N·s/mm².
pub const MORTAR_A: (f64, f64) = (0.0, 1e3);
/// Mortar b, N/mm.
pub const MORTAR_B: (f64, f64) = (1e-4, 1e4);
/// Durations (press, settle, fault times), s.
pub const TIME_S: (f64, f64) = (0.0, 3600.0);
/// Mortar mismatch, a fraction: the plant's a and b stay positive only below its upper end,
/// which is excluded.
pub const MISMATCH: (f64, f64) = (0.0, 0.9);
