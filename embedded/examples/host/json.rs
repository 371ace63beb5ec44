//! The one JSON object, with serde: its shape (the keys `scripts/firmware.sh` and
//! `scripts/test-firmware.sh` read) and its layout (`{"key": value, ...}` on one line, numbers
//! in Rust's own formats), which stay what they were when the JSON was written by hand.

use serde::ser::Error as _;
use serde::{Serialize, Serializer};
use serde_json::ser::Formatter;
use serde_json::value::RawValue;
use std::io::{self, Write};

/// Writes `value` and a newline to stdout.
pub fn print(value: &impl Serialize) -> Result<(), String> {
    let mut out = io::stdout().lock();
    write(&mut out, value).map_err(|e| format!("writing the JSON: {e}"))?;
    writeln!(out).map_err(|e| format!("writing the JSON: {e}"))
}

fn write(out: &mut impl Write, value: &impl Serialize) -> serde_json::Result<()> {
    value.serialize(&mut serde_json::Serializer::with_formatter(out, Layout))
}

/// serde_json's compact output with a space after every `:` and `,`, and floats in Rust's `{}`
/// form: `8` and `0.00012`, where serde_json would write `8.0` and `1.2e-4`.
struct Layout;

impl Formatter for Layout {
    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if first {
            Ok(())
        } else {
            w.write_all(b", ")
        }
    }
    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.begin_array_value(w, first)
    }
    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }
    fn write_f32<W: ?Sized + Write>(&mut self, w: &mut W, value: f32) -> io::Result<()> {
        write!(w, "{value}")
    }
    fn write_f64<W: ?Sized + Write>(&mut self, w: &mut W, value: f64) -> io::Result<()> {
        write!(w, "{value}")
    }
}

/// A number with `DIGITS` decimals (`{:.N}`: `1.575`, `7.820`). Not finite, it is `null`, as
/// serde_json writes any float that is not a JSON number.
pub struct Fixed<const DIGITS: usize>(pub f64);

impl<const DIGITS: usize> Serialize for Fixed<DIGITS> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if !self.0.is_finite() {
            return s.serialize_f64(self.0);
        }
        let text = format!("{:.*}", DIGITS, self.0);
        RawValue::from_string(text)
            .map_err(S::Error::custom)?
            .serialize(s)
    }
}

/// An object whose keys keep the order they were pushed in.
pub struct Map<V>(pub Vec<(&'static str, V)>);

impl<V: Serialize> Serialize for Map<V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(k, v)| (k, v)))
    }
}

impl<V> FromIterator<(&'static str, V)> for Map<V> {
    fn from_iter<I: IntoIterator<Item = (&'static str, V)>>(iter: I) -> Self {
        Self(iter.into_iter().collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Sample {
        name: &'static str,
        f_d_n: f64,
        f_max_n: f32,
        small: f64,
        ratio: Fixed<3>,
        cycles: Fixed<0>,
        nan: Fixed<1>,
        draws: Map<[u32; 2]>,
        empty: Map<u32>,
        none: Option<u32>,
    }

    #[test]
    fn the_layout_is_the_hand_written_one() {
        let sample = Sample {
            name: "feedback",
            f_d_n: 8.0,
            f_max_n: 7.999_325_8,
            small: 1.2e-4,
            ratio: Fixed(7.82),
            cycles: Fixed(929.5),
            nan: Fixed(f64::NAN),
            draws: [("approach", [39, 464]), ("case1", [9, 640])]
                .into_iter()
                .collect(),
            empty: Map(Vec::new()),
            none: None,
        };
        let mut out = Vec::new();
        write(&mut out, &sample).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "{\"name\": \"feedback\", \"f_d_n\": 8, \"f_max_n\": 7.9993258, \"small\": 0.00012, \
             \"ratio\": 7.820, \"cycles\": 930, \"nan\": null, \
             \"draws\": {\"approach\": [39, 464], \"case1\": [9, 640]}, \"empty\": {}, \"none\": null}"
        );
    }
}
