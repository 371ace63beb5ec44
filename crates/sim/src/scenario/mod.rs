//! A press scenario as people write it: TOML sections `[mortar]`, `[thickness]`,
//! `[controller]`, `[sensor]`, `[arm]` and `[run]`, every setting in the paper's units with the
//! unit in its name (`accel_mm_s2`), as files (`scenarios/*.toml`), CLI flags (`--set
//! sensor.rate_hz=100`) or Python keywords (`sensor_rate_hz=100`). Each section has its own
//! type and its own `to_si`, the one place its values become SI and are checked against what a
//! real press could have; [`Scenario::to_si`] composes them. Files written with the flat keys
//! of before (`sensor_rate_hz = 100`) are still read, with a deprecation note.

mod arm;
mod belief;
pub(crate) mod check;
mod controller;
pub mod keys;
mod mortar;
mod run;
mod sensor;
mod thickness;

pub use crate::plausible;
pub use arm::ArmSection;
pub use controller::{ControllerSection, ControllerSi};
pub use mortar::{MortarSection, MortarSi, PlantMortarKind};
pub use run::RunSection;
pub use sensor::{FaultSpec, SensorSection, SensorSi};
pub use thickness::{ThicknessDistribution, ThicknessSection, ThicknessSi};

use crate::config::{MortarConfig, SimConfig};
use crate::SimError;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// Everything a press needs, in sections, paper units at the edge. Defaults: the paper's
/// simulation settings (Sec. 3.4.2), taken from the control core's own `paper()` constructors,
/// with the load cell of Sec. 3.1.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// The controller's mortar law and the plant's.
    pub mortar: MortarSection,
    /// The mortar under a brick, the gap and the clearance.
    pub thickness: ThicknessSection,
    /// The press limits and the regulator.
    pub controller: ControllerSection,
    /// The load cell and its checks.
    pub sensor: SensorSection,
    /// The arm plant and the gripper.
    pub arm: ArmSection,
    /// Plant, seed and time limit.
    pub run: RunSection,
}

/// The scenario the main job (campaigns, the mismatch sweep) runs on unless told otherwise.
pub const MAIN_JOB_SCENARIO: &str = "twin";

/// The shipped scenario files, by name (`--config realistic` reads `scenarios/realistic.toml`
/// as it was built in).
pub const SHIPPED: [(&str, &str); 6] = [
    ("paper", include_str!("../../../../scenarios/paper.toml")),
    (
        "paper_experiment",
        include_str!("../../../../scenarios/paper_experiment.toml"),
    ),
    (
        "realistic",
        include_str!("../../../../scenarios/realistic.toml"),
    ),
    ("twin", include_str!("../../../../scenarios/twin.toml")),
    ("faults", include_str!("../../../../scenarios/faults.toml")),
    (
        "dead_cell",
        include_str!("../../../../scenarios/dead_cell.toml"),
    ),
];

fn parse_error(path: &str, reason: impl std::fmt::Display) -> SimError {
    SimError::Parse {
        path: path.to_string(),
        reason: reason.to_string(),
    }
}

impl Scenario {
    /// A shipped scenario by name (`paper`, `paper_experiment`, `realistic`, `twin`, `faults`,
    /// `dead_cell`).
    pub fn named(name: &str) -> Result<Scenario, SimError> {
        let (_, text) =
            SHIPPED
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| {
                    SimError::UnknownName {
                what: "scenario",
                given: name.to_string(),
                known:
                    "paper, paper_experiment, realistic, twin, faults, dead_cell, or a TOML file",
            }
                })?;
        Ok(Scenario::parse(text, &format!("scenarios/{name}.toml"))?.0)
    }

    /// A shipped scenario by name, or else a TOML file at that path.
    pub fn load(name_or_path: &str) -> Result<Scenario, SimError> {
        Ok(Scenario::load_noting(name_or_path)?.0)
    }

    /// As [`Scenario::load`], with the flat keys the file used, if any: a caller shows the
    /// deprecation note ([`deprecation_note`]).
    pub fn load_noting(name_or_path: &str) -> Result<(Scenario, Vec<String>), SimError> {
        if SHIPPED.iter().any(|(n, _)| *n == name_or_path) {
            Ok((Scenario::named(name_or_path)?, Vec::new()))
        } else {
            let path = std::path::Path::new(name_or_path);
            let text = std::fs::read_to_string(path).map_err(|e| SimError::read(path, e))?;
            Scenario::parse(&text, &path.display().to_string())
        }
    }

    /// The realistic scenario (`scenarios/realistic.toml`): the paper's experiment settings on a
    /// plant that differs from the controller's model as real mortar, load cells and grippers
    /// do. The main job runs on it.
    pub fn realistic() -> Scenario {
        // The file is part of the build and checked by a test; an error here is a build defect.
        Scenario::named("realistic").unwrap_or_default()
    }

    /// Reads a TOML scenario; unknown keys and mistyped values are errors. The values are
    /// checked when used: by [`Scenario::to_si`] for a press, [`Scenario::nominal_press`] for the
    /// reachability query.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Scenario, SimError> {
        let text = std::fs::read_to_string(path).map_err(|e| SimError::read(path, e))?;
        Ok(Scenario::parse(&text, &path.display().to_string())?.0)
    }

    /// Parses TOML text as a scenario (keys and types; values are checked when used).
    pub fn from_toml_str(text: &str) -> Result<Scenario, SimError> {
        Ok(Scenario::parse(text, "scenario")?.0)
    }

    /// Parses `text` (sectioned, or flat keys of before), checks it, and lists the flat keys.
    fn parse(text: &str, path: &str) -> Result<(Scenario, Vec<String>), SimError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| parse_error(path, e))?;
        let json = serde_json::to_value(table).map_err(|e| parse_error(path, e))?;
        let Value::Object(top) = json else {
            return Err(parse_error(path, "a scenario is a table of keys"));
        };
        let mut sections = Map::new();
        let mut flat = Vec::new();
        for (key, value) in top {
            if keys::SECTIONS.contains(&key.as_str()) {
                let Value::Object(entries) = value else {
                    return Err(parse_error(
                        path,
                        format!("`{key}` must be a [{key}] table"),
                    ));
                };
                for (k, v) in entries {
                    put(&mut sections, &key, &k, v).map_err(|r| parse_error(path, r))?;
                }
            } else {
                let (section, k) = keys::locate(&key).ok_or_else(|| SimError::UnknownName {
                    what: "scenario key",
                    given: key.clone(),
                    known: "the keys of scenarios/README.md, in their sections",
                })?;
                put(&mut sections, section, &k, value).map_err(|r| parse_error(path, r))?;
                flat.push(key);
            }
        }
        let s: Scenario =
            serde_json::from_value(Value::Object(sections)).map_err(|e| parse_error(path, e))?;
        Ok((s, flat))
    }

    /// This scenario with the keys of `overrides` replaced (values as in a scenario file):
    /// a key may be flat (`sensor_rate_hz`, as Python's keywords are), dotted
    /// (`sensor.rate_hz`), or a section name with a table of its keys. Checked like a file: an
    /// unknown key is an error that names it (values are checked when used, as a file's are).
    pub fn with_overrides(&self, overrides: &Map<String, Value>) -> Result<Scenario, SimError> {
        let mut value = serde_json::to_value(self).map_err(|e| parse_error("scenario", e))?;
        let Value::Object(sections) = &mut value else {
            return Err(parse_error("scenario", "a scenario is a table of keys"));
        };
        let unknown = |key: &str| SimError::UnknownName {
            what: "scenario key",
            given: key.to_string(),
            known: "the keys of scenarios/README.md, flat or as section.key",
        };
        for (key, v) in overrides {
            if keys::SECTIONS.contains(&key.as_str()) {
                let Value::Object(entries) = v else {
                    return Err(parse_error(key, "a section takes a table of its keys"));
                };
                for (k, x) in entries {
                    replace(sections, key, k, x.clone())
                        .ok_or_else(|| unknown(&format!("{key}.{k}")))?;
                }
                continue;
            }
            let (section, k) = keys::locate(key).ok_or_else(|| unknown(key))?;
            replace(sections, section, &k, v.clone()).ok_or_else(|| unknown(key))?;
        }
        serde_json::from_value(value).map_err(|e| parse_error("scenario", e))
    }

    /// The nominal press (Eq. 6-12) with only what it uses validated: `[thickness]`, `[mortar]`
    /// and the four limits of `[controller]`. A setting the query does not use (the creep
    /// speed, the load cell) cannot make it fail.
    pub fn nominal_press(&self) -> Result<crate::config::NominalPress, SimError> {
        let thickness = self.thickness.to_si()?;
        let mortar = self.mortar.to_si(&thickness)?;
        Ok(crate::config::NominalPress {
            model: mortar.model,
            limits: self.controller.limits()?,
            travel: trowel_profile::Travel::from_contact(thickness.nominal, thickness.gap)?,
            thickness: thickness.nominal,
            gap: thickness.gap,
        })
    }

    /// The validated SI configuration: each section's own `to_si`, in the order they depend on
    /// each other (thickness, mortar, control rate, sensor, controller, arm, run); the
    /// controller's parameters are validated by the control core itself.
    pub fn to_si(&self) -> Result<SimConfig, SimError> {
        let thickness = self.thickness.to_si()?;
        let mortar = self.mortar.to_si(&thickness)?;
        let control_hz = self.controller.control_hz()?;
        let sensor = self.sensor.to_si(control_hz)?;
        let belief = self.controller.belief(&sensor, control_hz)?;
        let controller = self
            .controller
            .to_si(&thickness, &mortar, &belief, &sensor)?;
        let (arm, gripper) = self.arm.to_si(controller.press.dt)?;
        Ok(SimConfig {
            mortar: MortarConfig {
                model: mortar.model,
                law: mortar.law,
                nominal_thickness: thickness.nominal,
                gap: thickness.gap,
                clearance: thickness.clearance,
                thickness: thickness.draw,
                mismatch: mortar.mismatch,
                softening: mortar.softening,
            },
            press: controller.press,
            constant_speed: controller.constant_speed,
            adaptive_k_f: controller.adaptive_k_f,
            adaptive_memory: controller.adaptive_memory,
            adaptive_stiffening_correlation: controller.adaptive_stiffening_correlation,
            sensor: sensor.config,
            belief,
            arm,
            gripper,
            max_time: self.run.max_time()?,
            plant: self.run.plant,
            seed: self.run.seed,
        })
    }

    /// A desired peak force checked like every scenario force, N.
    pub fn check_force(field: &'static str, f_d_n: f64) -> Result<f64, SimError> {
        check::range(field, f_d_n, plausible::FORCE_N, " N")
    }
}

/// The note to show for a file that used flat keys: where each now lives.
pub fn deprecation_note(path: &str, flat: &[String]) -> Option<String> {
    if flat.is_empty() {
        return None;
    }
    let moved: Vec<String> = flat
        .iter()
        .filter_map(|k| keys::locate(k).map(|(s, n)| format!("{k} → [{s}] {n}")))
        .collect();
    Some(format!(
        "note: {path} uses flat keys, which are deprecated; write them in sections ({})",
        moved.join(", ")
    ))
}

/// Puts `value` at `[section] key`, refusing a key given twice.
fn put(
    sections: &mut Map<String, Value>,
    section: &str,
    key: &str,
    value: Value,
) -> Result<(), String> {
    let entry = sections
        .entry(section.to_string())
        .or_insert_with(|| Value::Object(Map::new()));
    if let Value::Object(m) = entry {
        if m.insert(key.to_string(), value).is_some() {
            return Err(format!("[{section}] {key} is given twice"));
        }
    }
    Ok(())
}

/// Replaces `[section] key` if the section has that key.
fn replace(
    sections: &mut Map<String, Value>,
    section: &str,
    key: &str,
    value: Value,
) -> Option<()> {
    let slot = sections.get_mut(section)?.as_object_mut()?.get_mut(key)?;
    *slot = value;
    Some(())
}

#[cfg(test)]
mod tests;
