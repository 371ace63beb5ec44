//! The serialised forms of a [`Fault`] (one flat record tagged by the fault's name) and of a
//! [`Stage`] (its name), so a log, a table or Python reads names and numbers without knowing
//! Rust's enum layout.

use crate::io::{Fault, Signal, Stage};

impl serde::Serialize for Stage {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for Stage {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Name;
        impl serde::de::Visitor<'_> for Name {
            type Value = Stage;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a stage name")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Stage, E> {
                Stage::from_name(v).ok_or_else(|| E::unknown_variant(v, &STAGE_NAMES))
            }
        }
        d.deserialize_str(Name)
    }
}

/// The names of [`Stage::ALL`], for errors.
const STAGE_NAMES: [&str; 6] = {
    let mut names = [""; 6];
    let mut i = 0;
    while i < names.len() {
        names[i] = Stage::ALL[i].name();
        i += 1;
    }
    names
};

#[cfg(feature = "schemars")]
impl schemars::JsonSchema for Stage {
    fn schema_name() -> alloc::borrow::Cow<'static, str> {
        "Stage".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({ "type": "string", "enum": STAGE_NAMES })
    }
}

impl serde::Serialize for Fault {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        FaultRecord::from(*self).serialize(s)
    }
}

impl<'de> serde::Deserialize<'de> for Fault {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        FaultRecord::deserialize(d).map(Fault::from)
    }
}

/// [`Fault`] as serde writes it: `kind` is [`Fault::name`], the fields its numbers (SI units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schemars", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "schemars", schemars(rename = "Fault"))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultRecord {
    /// See [`Fault::NonFinite`] of [`Signal::Position`].
    NonFiniteX,
    /// See [`Fault::NonFinite`] of [`Signal::Force`].
    NonFiniteForce,
    /// See [`Fault::BadDt`].
    BadDt {
        /// δt received, s.
        dt: f64,
    },
    /// See [`Fault::OverForce`].
    OverForce {
        /// Force read, N.
        force: f64,
        /// Abort limit, N.
        limit: f64,
    },
    /// See [`Fault::TrackingError`].
    TrackingError {
        /// Position read, m.
        measured: f64,
        /// Where the last reference put the arm, m.
        expected: f64,
    },
    /// See [`Fault::NoContact`].
    NoContact {
        /// Distance travelled past the planned contact, m.
        depth: f64,
    },
    /// See [`Fault::SensorSaturated`].
    SensorSaturated {
        /// Force read, N.
        force: f64,
        /// 98 % of the sensor range, N.
        limit: f64,
    },
    /// See [`Fault::BadZero`].
    BadZero {
        /// Force read, N.
        force: f64,
        /// The zero it was expected at, N.
        zero: f64,
    },
    /// See [`Fault::ForceLost`].
    ForceLost {
        /// Force read, N.
        force: f64,
        /// Highest reading of the press, N.
        peak: f64,
    },
}

impl From<Fault> for FaultRecord {
    fn from(f: Fault) -> Self {
        match f {
            Fault::NonFinite(Signal::Position) => Self::NonFiniteX,
            Fault::NonFinite(Signal::Force) => Self::NonFiniteForce,
            Fault::BadDt(dt) => Self::BadDt { dt },
            Fault::OverForce { force, limit } => Self::OverForce { force, limit },
            Fault::TrackingError { measured, expected } => {
                Self::TrackingError { measured, expected }
            }
            Fault::NoContact { depth } => Self::NoContact { depth },
            Fault::SensorSaturated { force, limit } => Self::SensorSaturated { force, limit },
            Fault::BadZero { force, zero } => Self::BadZero { force, zero },
            Fault::ForceLost { force, peak } => Self::ForceLost { force, peak },
        }
    }
}

impl From<FaultRecord> for Fault {
    fn from(r: FaultRecord) -> Self {
        match r {
            FaultRecord::NonFiniteX => Self::NonFinite(Signal::Position),
            FaultRecord::NonFiniteForce => Self::NonFinite(Signal::Force),
            FaultRecord::BadDt { dt } => Self::BadDt(dt),
            FaultRecord::OverForce { force, limit } => Self::OverForce { force, limit },
            FaultRecord::TrackingError { measured, expected } => {
                Self::TrackingError { measured, expected }
            }
            FaultRecord::NoContact { depth } => Self::NoContact { depth },
            FaultRecord::SensorSaturated { force, limit } => Self::SensorSaturated { force, limit },
            FaultRecord::BadZero { force, zero } => Self::BadZero { force, zero },
            FaultRecord::ForceLost { force, peak } => Self::ForceLost { force, peak },
        }
    }
}

#[cfg(feature = "schemars")]
impl schemars::JsonSchema for Fault {
    fn schema_name() -> alloc::borrow::Cow<'static, str> {
        FaultRecord::schema_name()
    }
    fn json_schema(g: &mut schemars::SchemaGenerator) -> schemars::Schema {
        FaultRecord::json_schema(g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec::Vec;

    fn every_fault() -> [Fault; 10] {
        [
            Fault::NonFinite(Signal::Position),
            Fault::NonFinite(Signal::Force),
            Fault::BadDt(0.0),
            Fault::OverForce {
                force: 9.5,
                limit: 9.0,
            },
            Fault::TrackingError {
                measured: 1e-3,
                expected: 0.0,
            },
            Fault::NoContact { depth: 5e-4 },
            Fault::SensorSaturated {
                force: 196.0,
                limit: 196.0,
            },
            Fault::BadZero {
                force: 0.5,
                zero: 0.0,
            },
            Fault::ForceLost {
                force: 0.0,
                peak: 6.0,
            },
            Fault::BadDt(f64::MAX),
        ]
    }

    #[test]
    fn every_fault_is_tagged_by_its_name_and_reads_back() {
        let mut kinds = Vec::new();
        for f in every_fault() {
            let v = serde_json::to_value(f).unwrap();
            assert_eq!(v["kind"], f.name(), "{v}");
            assert_eq!(serde_json::from_value::<Fault>(v).unwrap(), f);
            kinds.push(f.name());
        }
        kinds.sort_unstable();
        kinds.dedup();
        assert_eq!(kinds.len(), 9, "every variant has its own kind");
    }

    #[test]
    fn stages_are_written_by_name_and_read_back() {
        // The names logs, Python and the C example write: spelt out, not read from `name`.
        let names = [
            "approach",
            "playback",
            "case1",
            "case2",
            "done",
            "safe_stop",
        ];
        assert_eq!(STAGE_NAMES, names);
        for (stage, name) in Stage::ALL.into_iter().zip(names) {
            assert_eq!(stage.name(), name);
            let v = serde_json::to_value(stage).unwrap();
            assert_eq!(v, name);
            assert_eq!(serde_json::from_value::<Stage>(v).unwrap(), stage);
        }
        assert!(serde_json::from_str::<Stage>("\"case3\"").is_err());
    }

    #[test]
    fn a_record_with_a_foreign_key_or_kind_is_refused() {
        let extra = r#"{"kind": "no_contact", "depth": 1e-3, "force": 2.0}"#;
        assert!(serde_json::from_str::<Fault>(extra).is_err());
        assert!(serde_json::from_str::<Fault>(r#"{"kind": "timeout"}"#).is_err());
    }
}
