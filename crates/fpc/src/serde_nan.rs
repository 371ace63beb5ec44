//! NaN through serde as none. A press state marks a value not known yet with NaN: the last
//! position and reference before the first tick, the hold position before a stop, the reach of
//! a press that could not stop in time. JSON has no NaN: serde_json writes it as `null` and
//! refuses `null` for a number on the way back, so a running press's state did not round-trip.
//! These fields go as an option instead, none for NaN: a number is written as before, and
//! `null` now reads back as NaN (also from JSON written before). A state reads no NaN's
//! payload, so none is lost that matters. To read a state back bit for bit, enable
//! serde_json's `float_roundtrip` feature: its default parser may put a float an ulp off.

use crate::Real;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Writes `x` as an option: none for NaN.
pub(crate) fn serialize<T: Real + Serialize, S: Serializer>(
    x: &T,
    s: S,
) -> Result<S::Ok, S::Error> {
    if x.is_nan() {
        s.serialize_none()
    } else {
        s.serialize_some(x)
    }
}

/// Reads an option as a value: NaN for none.
pub(crate) fn deserialize<'de, T: Real + Deserialize<'de>, D: Deserializer<'de>>(
    d: D,
) -> Result<T, D::Error> {
    Ok(Option::<T>::deserialize(d)?.unwrap_or_else(T::nan))
}
