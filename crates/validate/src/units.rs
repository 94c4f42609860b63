//! The printed units a claim may name, each with its factor to SI and its dimension.
//!
//! Ours is always SI; a claim's printed value and its `{ abs = … }` tolerance are in the
//! printed unit and are scaled by [`Unit::to_si`] before any comparison with a value in SI.
//! Every unit here is a pure scale (no offsets such as °C), so converting a difference and
//! converting a value are the same multiplication.

use std::f64::consts::PI;

/// What a unit measures: two claims of one `[[check]]` must measure the same thing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// A pure number (`-`, `%`): counts, ratios.
    Number,
    /// m.
    Length,
    /// Angles are kept apart from pure numbers, so that a check cannot compare degrees with
    /// a count.
    Angle,
    /// s.
    Time,
    /// m/s.
    Velocity,
    /// m/s².
    Acceleration,
    /// rad/s.
    AngularVelocity,
    /// rad/s².
    AngularAcceleration,
    /// Hz.
    Frequency,
    /// N.
    Force,
    /// Pa.
    Pressure,
    /// kg.
    Mass,
    /// m².
    Area,
    /// m³.
    Volume,
    /// Mass per length (bars).
    LinearDensity,
}

/// A known unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// As written in `paper.toml`.
    pub name: &'static str,
    /// SI value of one of this unit.
    pub to_si: f64,
    /// What it measures.
    pub dimension: Dimension,
}

const fn u(name: &'static str, to_si: f64, dimension: Dimension) -> Unit {
    Unit {
        name,
        to_si,
        dimension,
    }
}

/// Every unit, in the order `--help` and error hints list them.
pub const UNITS: &[Unit] = &[
    u("-", 1.0, Dimension::Number),
    u("%", 0.01, Dimension::Number),
    u("m", 1.0, Dimension::Length),
    u("cm", 1e-2, Dimension::Length),
    u("mm", 1e-3, Dimension::Length),
    u("km", 1e3, Dimension::Length),
    u("rad", 1.0, Dimension::Angle),
    u("deg", PI / 180.0, Dimension::Angle),
    u("s", 1.0, Dimension::Time),
    u("ms", 1e-3, Dimension::Time),
    u("min", 60.0, Dimension::Time),
    u("m/s", 1.0, Dimension::Velocity),
    u("mm/s", 1e-3, Dimension::Velocity),
    u("m/s^2", 1.0, Dimension::Acceleration),
    u("mm/s^2", 1e-3, Dimension::Acceleration),
    u("rad/s", 1.0, Dimension::AngularVelocity),
    u("deg/s", PI / 180.0, Dimension::AngularVelocity),
    u("rpm", 2.0 * PI / 60.0, Dimension::AngularVelocity),
    u("rad/s^2", 1.0, Dimension::AngularAcceleration),
    u("deg/s^2", PI / 180.0, Dimension::AngularAcceleration),
    u("Hz", 1.0, Dimension::Frequency),
    u("N", 1.0, Dimension::Force),
    u("kN", 1e3, Dimension::Force),
    u("Pa", 1.0, Dimension::Pressure),
    u("kPa", 1e3, Dimension::Pressure),
    u("MPa", 1e6, Dimension::Pressure),
    u("GPa", 1e9, Dimension::Pressure),
    u("kg", 1.0, Dimension::Mass),
    u("g", 1e-3, Dimension::Mass),
    u("m^2", 1.0, Dimension::Area),
    u("mm^2", 1e-6, Dimension::Area),
    u("m^3", 1.0, Dimension::Volume),
    u("kg/m", 1.0, Dimension::LinearDensity),
    u("g/m", 1e-3, Dimension::LinearDensity),
    // A number printed without its unit: each reading's `ours` is the number in the unit
    // that reading assumes (the reading's name says which).
    u("unstated", 1.0, Dimension::Number),
];

/// The unit written `name` (exact spelling: `mm/s^2`, `Hz`).
pub fn unit(name: &str) -> Option<Unit> {
    UNITS.iter().copied().find(|u| u.name == name)
}

/// The unit names, for hints.
pub fn names() -> String {
    UNITS.iter().map(|u| u.name).collect::<Vec<_>>().join(" ")
}

impl Unit {
    /// A value in this unit, in SI.
    pub fn si(self, x: f64) -> f64 {
        x * self.to_si
    }

    /// A value in SI, in this unit.
    pub fn from_si(self, x: f64) -> f64 {
        x / self.to_si
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_units_convert_to_si() {
        // 12.5 mm is 0.0125 m; 90 deg is pi/2 rad; 3 MPa is 3e6 Pa; 60 rpm is 2 pi rad/s.
        assert!((unit("mm").unwrap().si(12.5) - 0.0125).abs() < 1e-15);
        assert!((unit("deg").unwrap().si(90.0) - PI / 2.0).abs() < 1e-15);
        assert_eq!(unit("MPa").unwrap().si(3.0), 3e6);
        assert!((unit("rpm").unwrap().si(60.0) - 2.0 * PI).abs() < 1e-14);
        assert!((unit("mm/s^2").unwrap().from_si(0.25) - 250.0).abs() < 1e-12);
        assert!((unit("deg").unwrap().from_si(PI) - 180.0).abs() < 1e-12);
    }

    #[test]
    fn the_contract_units_are_all_known_and_nothing_else_is() {
        for name in [
            "-", "m", "mm", "deg", "rad", "s", "m/s", "mm/s", "mm/s^2", "rad/s", "rad/s^2", "Hz",
            "N", "Pa", "MPa", "kg",
        ] {
            assert!(unit(name).is_some(), "{name}");
        }
        for name in ["", "M", "mm/s2", "degree", "hz"] {
            assert!(unit(name).is_none(), "{name}");
        }
        let mut seen = std::collections::HashSet::new();
        assert!(
            UNITS.iter().all(|u| seen.insert(u.name)),
            "a unit listed twice"
        );
    }
}
