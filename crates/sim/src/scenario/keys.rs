//! The flat key names of the scenarios before sections (`sensor_rate_hz`), and where each now
//! lives (`[sensor] rate_hz`). Python's keywords and the CLI's `--set` take them as well as the
//! sectioned `sensor.rate_hz`; a file written with them is still read, with a deprecation note.

/// The sections of a scenario file, in the order files list them.
pub const SECTIONS: [&str; 6] = ["mortar", "thickness", "controller", "sensor", "arm", "run"];

/// `(flat key, section, key in the section)` for every key.
pub const FLAT_KEYS: [(&str, &str, &str); 61] = [
    ("mortar_a_n_s_per_mm2", "mortar", "a_n_s_per_mm2"),
    ("mortar_b_n_per_mm", "mortar", "b_n_per_mm"),
    ("mortar_mismatch", "mortar", "mismatch"),
    ("plant_mortar", "mortar", "plant"),
    ("hunt_crossley_exponent", "mortar", "hunt_crossley_exponent"),
    ("relaxation_time_s", "mortar", "relaxation_time_s"),
    ("relaxation_equilibrium", "mortar", "relaxation_equilibrium"),
    ("relaxation_time2_s", "mortar", "relaxation_time2_s"),
    ("relaxation_weight2", "mortar", "relaxation_weight2"),
    ("relaxation_time_spread", "mortar", "relaxation_time_spread"),
    (
        "relaxation_equilibrium_spread",
        "mortar",
        "relaxation_equilibrium_spread",
    ),
    ("yield_speed_mm_s", "mortar", "yield_speed_mm_s"),
    ("mortar_softening_per_mm", "mortar", "softening_per_mm"),
    ("thickness_mm", "thickness", "nominal_mm"),
    ("thickness_distribution", "thickness", "distribution"),
    ("thickness_min_mm", "thickness", "min_mm"),
    ("thickness_max_mm", "thickness", "max_mm"),
    ("thickness_mean_mm", "thickness", "mean_mm"),
    ("thickness_std_mm", "thickness", "std_mm"),
    ("brick_thickness_mm", "thickness", "brick_mm"),
    ("gap_mm", "thickness", "gap_mm"),
    ("clearance_mm", "thickness", "clearance_mm"),
    ("v0_mm_s", "controller", "v0_mm_s"),
    ("vmin_mm_s", "controller", "vmin_mm_s"),
    ("vmax_mm_s", "controller", "vmax_mm_s"),
    ("accel_mm_s2", "controller", "accel_mm_s2"),
    ("rated_accel_mm_s2", "controller", "rated_accel_mm_s2"),
    ("k_f_n", "controller", "k_f_n"),
    ("activation_n", "controller", "activation_n"),
    ("creep_mm_s", "controller", "creep_mm_s"),
    ("abort_n", "controller", "abort_n"),
    ("overshoot_guard", "controller", "overshoot_guard"),
    (
        "tracking_tolerance_mm",
        "controller",
        "tracking_tolerance_mm",
    ),
    ("tracking_guard", "controller", "tracking_guard"),
    ("contact_margin_mm", "controller", "contact_margin_mm"),
    ("constant_speed_mm_s", "controller", "constant_speed_mm_s"),
    ("adaptive_k_f_n", "controller", "adaptive_k_f_n"),
    ("adaptive_memory_s", "controller", "adaptive_memory_s"),
    (
        "adaptive_stiffening_correlation",
        "controller",
        "adaptive_stiffening_correlation",
    ),
    ("control_hz", "controller", "control_hz"),
    (
        "controller_sensor_delay_ms",
        "controller",
        "sensor_delay_ms",
    ),
    (
        "controller_sensor_filter_hz",
        "controller",
        "sensor_filter_hz",
    ),
    ("controller_sensor_rate_hz", "controller", "sensor_rate_hz"),
    ("controller_sensor_noise_n", "controller", "sensor_noise_n"),
    ("sensor_resolution_n", "sensor", "resolution_n"),
    ("sensor_noise_n", "sensor", "noise_n"),
    ("sensor_bias_n", "sensor", "bias_n"),
    ("sensor_rate_hz", "sensor", "rate_hz"),
    ("sensor_delay_ms", "sensor", "delay_ms"),
    ("sensor_filter_hz", "sensor", "filter_hz"),
    ("sensor_filter_kind", "sensor", "filter_kind"),
    ("sensor_delay_jitter_ms", "sensor", "delay_jitter_ms"),
    ("sensor_range_n", "sensor", "range_n"),
    ("zero_tolerance_n", "sensor", "zero_tolerance_n"),
    ("sensor_debounce_ms", "sensor", "debounce_ms"),
    ("sensor_guard", "sensor", "guard"),
    ("faults", "sensor", "faults"),
    ("substep_ms", "arm", "substep_ms"),
    ("arm_integrator", "arm", "integrator"),
    ("model_error", "arm", "model_error"),
    ("settle_s", "arm", "settle_s"),
];

/// The keys of `[run]`, whose flat names are their own (`plant`, `seed`, `max_time_s`), and
/// the gripper's, which moved to `[arm]` under the same name.
pub const SAME_NAME: [(&str, &str); 4] = [
    ("plant", "run"),
    ("seed", "run"),
    ("max_time_s", "run"),
    ("gripper_stiffness_n_per_mm", "arm"),
];

/// Where a key given flat (`sensor_rate_hz`), dotted (`sensor.rate_hz`) or as its own name in
/// a section lives: `(section, key)`.
pub fn locate(key: &str) -> Option<(&'static str, String)> {
    if let Some((section, k)) = key.split_once('.') {
        let s = SECTIONS.into_iter().find(|s| *s == section)?;
        return Some((s, k.to_string()));
    }
    FLAT_KEYS
        .iter()
        .find(|(flat, _, _)| *flat == key)
        .map(|(_, s, k)| (*s, k.to_string()))
        .or_else(|| {
            SAME_NAME
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(k, s)| (*s, k.to_string()))
        })
}

/// The flat name of `section.key` (`thickness.nominal_mm` → `thickness_mm`): what Python's
/// keywords call it.
pub fn flat_name(dotted: &str) -> Option<&'static str> {
    let (section, key) = dotted.split_once('.')?;
    FLAT_KEYS
        .iter()
        .find(|(_, s, k)| *s == section && *k == key)
        .map(|(f, _, _)| *f)
        .or_else(|| {
            SAME_NAME
                .iter()
                .find(|(k, s)| *s == section && *k == key)
                .map(|(k, _)| *k)
        })
}
