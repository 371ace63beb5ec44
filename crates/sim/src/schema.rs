//! JSON Schemas of the shapes trowel's results take (feature `schema`), generated from the Rust
//! types with schemars: Python's `TypedDict`s are tested against them, so a field added, renamed
//! or retyped on one side and not the other fails a test.

use serde_json::Value;

/// `(name, schema)` of every result shape the bindings hand out, named as in `trowel.types`.
pub fn json_schemas() -> Vec<(&'static str, Value)> {
    fn of<T: schemars::JsonSchema>() -> Value {
        serde_json::to_value(schemars::schema_for!(T)).unwrap_or(Value::Null)
    }
    vec![
        ("PressSummary", of::<crate::PressSummary>()),
        ("PressFault", of::<crate::PressFault>()),
        ("Calibration", of::<crate::Calibration>()),
        ("Relaxation", of::<crate::hold_test::Relaxation>()),
        ("CellStats", of::<crate::CellStats>()),
        ("BrickReach", of::<crate::reach::BrickReach>()),
        ("ReachBound", of::<crate::ReachBound>()),
        ("CampaignPress", of::<crate::CampaignPress>()),
        ("CampaignResult", of::<crate::CampaignResult>()),
        ("PressRow", of::<crate::row::PressRow>()),
        ("BondModel", of::<crate::bond::BondModel>()),
        ("BondPrediction", of::<crate::bond::BondPrediction>()),
        ("TargetCell", of::<crate::plant_fit::TargetCell>()),
        ("FittedKey", of::<crate::plant_fit::FittedKey>()),
        ("Residual", of::<crate::plant_fit::Residual>()),
        ("FitReport", of::<crate::plant_fit::FitReport>()),
    ]
}
