//! SI units and display units in `modelDescription.xml` (FMI 2.0, section 2.2.2
//! `UnitDefinitions`): the mechanism only. The models supply their table ([`Domain`], referenced
//! by every `ModelInfo`), so a new unit never edits this layer.
//!
//! Inside the crate every value is SI. Display units exist only in `modelDescription.xml`:
//! `display = factor * value + offset`.

/// An SI unit with its base-unit exponents (kg, m, s, A, K, mol, cd, rad).
pub struct Unit {
    pub name: &'static str,
    pub exponents: [i32; 8],
}

impl Unit {
    /// A unit of mass, length, time and angle exponents only.
    pub const fn mechanical(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
        Unit { name, exponents: [kg, m, s, 0, 0, 0, 0, rad] }
    }
}

pub struct DisplayUnit {
    pub name: &'static str,
    /// The SI unit it displays.
    pub unit: &'static str,
    pub factor: f64,
}

/// What the generic layer needs of a model's domain: the units its variables may use, their
/// display units, and the words describing its discrete events (the description of the
/// `logEvents` log category).
pub struct Domain {
    pub units: &'static [Unit],
    /// In the order the XML lists them under their unit.
    pub display_units: &'static [DisplayUnit],
    pub events: &'static str,
}

impl Domain {
    pub fn unit(&self, name: &str) -> Option<&'static Unit> {
        self.units.iter().find(|u| u.name == name)
    }

    pub fn display_unit(&self, name: &str) -> Option<&'static DisplayUnit> {
        self.display_units.iter().find(|d| d.name == name)
    }
}
