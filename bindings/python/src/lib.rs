//! The `trowel._trowel` extension: conversions and one-line delegations to the Rust crates,
//! numpy in and out. Errors map onto Python's exception tree in `errors.rs`; everything a
//! function decides about bricklaying lives in the crate it calls.
#![forbid(unsafe_code)]
#![allow(missing_docs)] // Python-facing: documented in python/trowel/_trowel.pyi.

mod campaign;
mod convert;
mod errors;
mod mortar;
mod plant_fit;
mod press;
mod robot;

use pyo3::prelude::*;

#[pymodule]
fn _trowel(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("TrowelError", py.get_type::<errors::TrowelError>())?;
    m.add(
        "ConvergenceError",
        py.get_type::<errors::ConvergenceError>(),
    )?;
    m.add_class::<mortar::IdentifiedMortar>()?;
    m.add_class::<mortar::HuntCrossleyMortar>()?;
    m.add_class::<mortar::MortarRls>()?;
    m.add_function(wrap_pyfunction!(mortar::fit_mortar_arrays, m)?)?;
    m.add_class::<press::Profile>()?;
    m.add_function(wrap_pyfunction!(press::reachability, m)?)?;
    m.add_function(wrap_pyfunction!(press::feedforward, m)?)?;
    m.add_class::<press::PressController>()?;
    m.add_function(wrap_pyfunction!(press::simulate_press, m)?)?;
    m.add_function(wrap_pyfunction!(press::calibrate_cell, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::campaign, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::campaign_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::campaign_result, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::press_rows, m)?)?;
    m.add_function(wrap_pyfunction!(plant_fit::calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(plant_fit::calibrate_point, m)?)?;
    m.add_function(wrap_pyfunction!(plant_fit::bond_strength, m)?)?;
    let schemas = pyo3::types::PyDict::new(py);
    for (name, schema) in trowel_sim::schema::json_schemas() {
        schemas.set_item(name, convert::to_py(py, &schema)?)?;
    }
    m.add("JSON_SCHEMAS", schemas)?;
    m.add(
        "PRESS_COLUMNS",
        convert::to_py(py, &trowel_sim::row::PressRow::COLUMNS)?,
    )?;
    m.add_class::<robot::Robot>()?;
    m.add("IDENTIFY_DEFAULTS", robot::identify_defaults(py)?)?;
    m.add("PAPER", press::paper(py)?)?;
    let main_job = convert::to_py(py, &trowel_sim::CampaignSpec::paper())?;
    main_job.set_item("scenario", trowel_sim::scenario::MAIN_JOB_SCENARIO)?;
    m.add("MAIN_JOB", main_job)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "HAS_SDP",
        trowel_robot::identification::Method::PhysicallyConsistent.is_available(),
    )?;
    Ok(())
}
