//! One press as one flat, typed row: the per-press table of a campaign. Its columns are
//! defined once, here, and the Parquet writer (`table.rs`), Python's `trowel.table` and the
//! JSON Schema all read them from [`PressRow::COLUMNS`] and serde.

use crate::campaign::CampaignPress;
use crate::plant::PlantMortar;
use crate::press::PressSummary;
use serde::Serialize;

/// The physical type of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ColumnKind {
    /// A signed 64-bit integer.
    Int64,
    /// An unsigned 64-bit integer.
    #[serde(rename = "uint64")]
    UInt64,
    /// A double.
    Float64,
    /// A double that may be missing (null).
    NullableFloat64,
    /// A boolean.
    Bool,
    /// A UTF-8 string.
    Utf8,
}

/// One column: its name (with its unit) and type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Column {
    /// Name, the unit as its suffix.
    pub name: &'static str,
    /// Physical type.
    pub kind: ColumnKind,
}

/// One value of a row, typed as its column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// See [`ColumnKind::Int64`].
    Int64(i64),
    /// See [`ColumnKind::UInt64`].
    UInt64(u64),
    /// See [`ColumnKind::Float64`].
    Float64(f64),
    /// See [`ColumnKind::NullableFloat64`].
    NullableFloat64(Option<f64>),
    /// See [`ColumnKind::Bool`].
    Bool(bool),
    /// See [`ColumnKind::Utf8`].
    Utf8(&'a str),
}

/// A Rust type that is a column's value.
trait ColumnValue {
    const KIND: ColumnKind;
    fn cell(&self) -> Cell<'_>;
}

impl ColumnValue for i64 {
    const KIND: ColumnKind = ColumnKind::Int64;
    fn cell(&self) -> Cell<'_> {
        Cell::Int64(*self)
    }
}
impl ColumnValue for u64 {
    const KIND: ColumnKind = ColumnKind::UInt64;
    fn cell(&self) -> Cell<'_> {
        Cell::UInt64(*self)
    }
}
impl ColumnValue for f64 {
    const KIND: ColumnKind = ColumnKind::Float64;
    fn cell(&self) -> Cell<'_> {
        Cell::Float64(*self)
    }
}
impl ColumnValue for Option<f64> {
    const KIND: ColumnKind = ColumnKind::NullableFloat64;
    fn cell(&self) -> Cell<'_> {
        Cell::NullableFloat64(*self)
    }
}
impl ColumnValue for bool {
    const KIND: ColumnKind = ColumnKind::Bool;
    fn cell(&self) -> Cell<'_> {
        Cell::Bool(*self)
    }
}
impl ColumnValue for String {
    const KIND: ColumnKind = ColumnKind::Utf8;
    fn cell(&self) -> Cell<'_> {
        Cell::Utf8(self)
    }
}

/// Defines [`PressRow`], its [`PressRow::COLUMNS`] and [`PressRow::cells`] from one list, so
/// the struct, the schema and the writer cannot disagree.
macro_rules! press_row {
    ($( #[doc = $doc:literal] $name:ident : $ty:ty ),* $(,)?) => {
        /// One press of a campaign as a table row (SI units but where the name says mm).
        #[derive(Debug, Clone, PartialEq, Serialize)]
        #[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
        pub struct PressRow {
            $( #[doc = $doc] pub $name: $ty, )*
        }

        impl PressRow {
            /// The columns, in order.
            pub const COLUMNS: &'static [Column] = &[
                $( Column { name: stringify!($name), kind: <$ty as ColumnValue>::KIND }, )*
            ];

            /// The row's values in the order of [`PressRow::COLUMNS`].
            pub fn cells(&self) -> Vec<Cell<'_>> {
                vec![ $( self.$name.cell(), )* ]
            }
        }
    };
}

press_row! {
    /// Brick index.
    brick: u64,
    /// The brick's own seed.
    seed: u64,
    /// Strategy name.
    method: String,
    /// Desired peak force, N.
    f_d_n: f64,
    /// Mortar thickness, mm.
    thickness_mm: f64,
    /// The plant mortar's law (`identified`, `relaxing`, `relaxing2`, `hunt_crossley`, `papanastasiou`).
    mortar_law: String,
    /// a of the identified, relaxing and Papanastasiou laws, N·s/m².
    mortar_a_n_s_per_m2: Option<f64>,
    /// b of the identified, relaxing and Papanastasiou laws, N/m.
    mortar_b_n_per_m: Option<f64>,
    /// τ of the relaxing laws (the first arm of `relaxing2`), s.
    mortar_tau_s: Option<f64>,
    /// ρ of the relaxing laws.
    mortar_ratio: Option<f64>,
    /// k of the Hunt-Crossley law, N/mⁿ.
    mortar_k: Option<f64>,
    /// c of the Hunt-Crossley law, N·s/mⁿ⁺¹.
    mortar_c: Option<f64>,
    /// n of the Hunt-Crossley law.
    mortar_n: Option<f64>,
    /// Yield speed v_y of the Papanastasiou law, m/s.
    mortar_v_y_m_s: Option<f64>,
    /// τ of the second arm of the two-arm relaxing law, s.
    mortar_tau2_s: Option<f64>,
    /// Share of the relaxing part in that arm.
    mortar_weight2: Option<f64>,
    /// Peak true contact force, N.
    f_max_n: f64,
    /// Final brick position minus target, mm.
    position_error_mm: f64,
    /// Time from first contact to the end of the press, s.
    duration_s: f64,
    /// Whether the controller reported F_d outside its reach (its own verdict after the press).
    unreach: bool,
    /// The range the controller reported when it did, low end, N (null otherwise).
    unreach_low_n: Option<f64>,
    /// The range the controller reported when it did, high end, N (null otherwise).
    unreach_high_n: Option<f64>,
    /// Diagnostic: the reach on the brick's true mortar, ideal sensor, low end, N (null for open-loop methods and outside campaigns); filters nothing.
    oracle_reach_low_n: Option<f64>,
    /// Diagnostic: the same reach, high end, N.
    oracle_reach_high_n: Option<f64>,
    /// Whether the press ended at the target.
    completed: bool,
    /// The faults that stopped it, by name (`over_force`, `timeout`, …), `;`-separated.
    faults: String,
    /// The same faults in words, `; `-separated.
    fault_messages: String,
}

impl PressRow {
    /// The row of campaign press `p`.
    pub fn of(p: &CampaignPress) -> PressRow {
        let mut row = Self::of_press(p.brick, p.seed, &p.summary);
        row.oracle_reach_low_n = p.oracle_reach.map(|r| r.low);
        row.oracle_reach_high_n = p.oracle_reach.map(|r| r.high);
        row
    }

    /// The row of a press outside a campaign (a single press, a sweep point, a wall brick),
    /// without the oracle's diagnostic reach.
    pub fn of_press(brick: u64, seed: u64, s: &PressSummary) -> PressRow {
        // The law's parameters in the columns' order: a, b, τ, ρ, k, c, n, v_y, τ2, w2.
        let mut m = [None; 10];
        let mut set = |values: &[(usize, f64)]| values.iter().for_each(|&(i, v)| m[i] = Some(v));
        let law = match s.mortar {
            PlantMortar::Identified { a, b } => {
                set(&[(0, a), (1, b)]);
                "identified"
            }
            PlantMortar::Relaxing { a, b, tau, ratio } => {
                set(&[(0, a), (1, b), (2, tau), (3, ratio)]);
                "relaxing"
            }
            PlantMortar::HuntCrossley { k, c, n } => {
                set(&[(4, k), (5, c), (6, n)]);
                "hunt_crossley"
            }
            PlantMortar::Relaxing2 {
                a,
                b,
                tau,
                tau2,
                weight2,
                ratio,
            } => {
                set(&[
                    (0, a),
                    (1, b),
                    (2, tau),
                    (3, ratio),
                    (8, tau2),
                    (9, weight2),
                ]);
                "relaxing2"
            }
            PlantMortar::Papanastasiou { a, b, v_y } => {
                set(&[(0, a), (1, b), (7, v_y)]);
                "papanastasiou"
            }
        };
        let names: Vec<&str> = s.faults.iter().map(|f| f.name()).collect();
        let words: Vec<String> = s.faults.iter().map(ToString::to_string).collect();
        PressRow {
            brick,
            seed,
            method: s.method.name().to_string(),
            f_d_n: s.f_d_n,
            thickness_mm: s.thickness_mm,
            mortar_law: law.to_string(),
            mortar_a_n_s_per_m2: m[0],
            mortar_b_n_per_m: m[1],
            mortar_tau_s: m[2],
            mortar_ratio: m[3],
            mortar_k: m[4],
            mortar_c: m[5],
            mortar_n: m[6],
            mortar_v_y_m_s: m[7],
            mortar_tau2_s: m[8],
            mortar_weight2: m[9],
            f_max_n: s.f_max_n,
            position_error_mm: s.position_error_mm,
            duration_s: s.duration_s,
            unreach: s.unreachable.is_some(),
            unreach_low_n: s.unreachable.map(|r| r.0),
            unreach_high_n: s.unreachable.map(|r| r.1),
            oracle_reach_low_n: None,
            oracle_reach_high_n: None,
            completed: s.completed,
            faults: names.join(";"),
            fault_messages: words.join("; "),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_writes_the_columns_in_their_order() {
        let p = CampaignPress {
            brick: 3,
            seed: u64::MAX,
            oracle_reach: Some(crate::reach::BrickReach {
                low: 6.5,
                high: 9.5,
            }),
            summary: crate::press::PressSummary {
                method: crate::Method::Feedback,
                f_d_n: 8.0,
                thickness_mm: 2.3,
                mortar: PlantMortar::HuntCrossley {
                    k: 1.0,
                    c: 2.0,
                    n: 1.5,
                },
                f_max_n: 7.9,
                position_error_mm: 0.0,
                final_velocity_mm_s: 0.0,
                duration_s: 1.0,
                faults: vec![crate::PressFault::Timeout { max_time_s: 10.0 }],
                unreachable: Some((8.5, 9.5)),
                completed: false,
            },
            trace: Vec::new(),
        };
        let row = PressRow::of(&p);
        let json = serde_json::to_string(&row).unwrap();
        let mut at = 0;
        for c in PressRow::COLUMNS {
            let key = format!("\"{}\":", c.name);
            let found = json[at..]
                .find(&key)
                .unwrap_or_else(|| panic!("{} missing", c.name));
            at += found + key.len();
        }
        assert_eq!(row.cells().len(), PressRow::COLUMNS.len());
        assert_eq!(row.cells()[1], Cell::UInt64(u64::MAX));
        assert_eq!(row.mortar_k, Some(1.0));
        assert_eq!(row.mortar_a_n_s_per_m2, None);
        assert_eq!(row.faults, "timeout");
        // What the controller reported, and the oracle's diagnostic, are separate columns.
        assert!(row.unreach);
        assert_eq!(
            (row.unreach_low_n, row.unreach_high_n),
            (Some(8.5), Some(9.5))
        );
        assert_eq!(
            (row.oracle_reach_low_n, row.oracle_reach_high_n),
            (Some(6.5), Some(9.5))
        );
    }
}
