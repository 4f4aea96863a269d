//! The variable table: the single source of truth of an FMU.
//!
//! Each model declares one `static` slice of [`Var`] with [`variables!`](crate::variables). The C
//! API (value-reference dispatch and range checks), the generated `modelDescription.xml`, the
//! HTML documentation and the GUID are all derived from it. The value reference of a variable
//! equals its index in the table, which the macro assigns and checks at compile time.

/// Base type of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// Start value as declared in the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// What happens when an input is set outside its `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutOfRange {
    /// Reject with `fmi2Error` (parameters; inputs without a physical limit).
    Reject,
    /// Saturate to the limit and answer `fmi2Warning` (a physical stop, e.g. a spool at its end).
    Saturate,
}

/// One scalar variable of an FMU.
#[derive(Clone, Copy, Debug)]
pub struct Var {
    pub vr: u32,
    pub name: &'static str,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    /// SI unit, "" for dimensionless.
    pub unit: &'static str,
    /// Display unit (must be defined in [`super::units`]), "" for none.
    pub display_unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Value must be strictly greater than `min` (e.g. a mass or an area: min = 0 exclusive).
    pub min_exclusive: bool,
    pub out_of_range: OutOfRange,
    pub description: &'static str,
    /// For outputs: value references of the inputs this output depends on directly
    /// (direct feedthrough). Empty = depends on states only.
    pub depends_on: &'static [u32],
}

/// Physical envelope of a quantity by its SI unit: `(smallest positive, largest magnitude)`.
///
/// Every real parameter and input starts with `[-largest, largest]` (a strictly positive one with
/// `[smallest, largest]`), every real output with `[-largest, largest]`, so that no value of
/// 1e300 or 1e-300 reaches the equations and no output of that size is answered fmi2OK; a table
/// line narrows the range where the physics is known (`.range`, `.min`, `.max`). The bounds are
/// generous for any machine on the human scale (a 100 000 t mass, 1000 km, 1000 TPa), so that
/// idealised limits (an almost rigid part of 1e14 Pa, a radius of gyration of 1e5 m, a relative
/// tolerance of 1e-17 that makes an integrator fail) stay expressible.
const ENVELOPES: &[(&str, f64, f64)] = &[
    ("", 1e-18, 1e12),
    ("s", 1e-9, 1e7),
    ("m", 1e-9, 1e6),
    ("m/s", 1e-9, 1e3),
    ("m/s2", 1e-6, 1e4),
    ("m2", 1e-12, 1e3),
    ("m3", 1e-12, 1e3),
    ("m3/s", 1e-12, 1e2),
    ("m3/rad", 1e-12, 1e-1),
    ("rad", 1e-9, 1e6),
    ("rad/s", 1e-9, 1e5),
    ("rad/s2", 1e-9, 1e7),
    ("kg", 1e-6, 1e8),
    ("kg.m2", 1e-9, 1e13),
    ("kg/m3", 1e-3, 1e5),
    ("kg/m", 1e-6, 1e6),
    ("N", 1e-9, 1e10),
    ("N.m", 1e-9, 1e12),
    ("N/m", 1e-9, 1e14),
    ("N.s/m", 1e-9, 1e13),
    ("N.m/rad", 1e-9, 1e15),
    ("N.m.s/rad", 1e-9, 1e15),
    ("Pa", 1e-3, 1e15),
    ("Pa.s/m3", 1e-3, 1e18),
    ("J", 1e-9, 1e12),
    ("W", 1e-9, 1e10),
    ("Hz", 1e-9, 1e6),
    ("N.m2", 1e-9, 1e15),
    ("m/rad", 1e-12, 1e3),
    ("m3/Pa", 1e-24, 1e-3),
    ("m3/(s.Pa)", 1e-24, 1e-3),
    ("s/rad", 1e-9, 1e6),
    ("N.m.s", 1e-9, 1e12),
    ("N/s", 1e-9, 1e15),
    ("m4", 1e-12, 1e3),
];

/// Pressure outputs are gauge pressures: not below -2e5 Pa (twice absolute zero, -1e5 Pa) and
/// not above 100 MPa (beyond that any liquid-filled vessel would have burst).
pub const PRESSURE_OUTPUT_RANGE: (f64, f64) = (-2e5, 1e8);

/// Byte equality of two strings in a `const fn` (`==` is not const).
pub(super) const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// `(smallest positive, largest magnitude)` of a unit, `None` for a unit without an envelope.
pub const fn envelope(unit: &str) -> Option<(f64, f64)> {
    let mut i = 0;
    while i < ENVELOPES.len() {
        if same(ENVELOPES[i].0, unit) {
            return Some((ENVELOPES[i].1, ENVELOPES[i].2));
        }
        i += 1;
    }
    None
}

/// A number in a message: plain for ordinary magnitudes, exponent form for very large and very
/// small ones (`1e300`, not a 301-digit integer).
pub fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&a) {
        format!("{}", x)
    } else {
        format!("{:e}", x)
    }
}

impl Var {
    /// The unit's envelope as the default range of a parameter or an input.
    const fn enveloped(mut self) -> Var {
        if let Some((_, hi)) = envelope(self.unit) {
            self.min = Some(-hi);
            self.max = Some(hi);
        }
        self
    }

    const fn base(vr: u32, name: &'static str, kind: Kind, causality: Causality, variability: Variability, start: Start, unit: &'static str, description: &'static str) -> Var {
        Var {
            vr,
            name,
            kind,
            causality,
            variability,
            start,
            unit,
            display_unit: "",
            min: None,
            max: None,
            min_exclusive: false,
            out_of_range: OutOfRange::Reject,
            description,
            depends_on: &[],
        }
    }

    /// A fixed real parameter (set before initialisation).
    pub const fn param(vr: u32, name: &'static str, start: f64, unit: &'static str, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Real, Causality::Parameter, Variability::Fixed, Start::Real(start), unit, description).enveloped()
    }
    /// A real parameter that may also be changed between communication steps.
    pub const fn tunable(vr: u32, name: &'static str, start: f64, unit: &'static str, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Real, Causality::Parameter, Variability::Tunable, Start::Real(start), unit, description).enveloped()
    }
    pub const fn bool_param(vr: u32, name: &'static str, start: bool, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Boolean, Causality::Parameter, Variability::Fixed, Start::Boolean(start), "", description)
    }
    pub const fn int_param(vr: u32, name: &'static str, start: i32, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Integer, Causality::Parameter, Variability::Fixed, Start::Integer(start), "", description)
    }
    /// A parameter computed by the FMU from other parameters.
    pub const fn calculated(vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Real, Causality::CalculatedParameter, Variability::Fixed, Start::None, unit, description)
    }
    /// A continuous real input with its start value.
    pub const fn input(vr: u32, name: &'static str, start: f64, unit: &'static str, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Real, Causality::Input, Variability::Continuous, Start::Real(start), unit, description).enveloped()
    }
    /// A continuous real output, with its physical range (the unit's envelope; gauge
    /// pressures [`PRESSURE_OUTPUT_RANGE`]): outside it a step or a get answers fmi2Warning.
    pub const fn output(vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Var {
        let v = Var::base(vr, name, Kind::Real, Causality::Output, Variability::Continuous, Start::None, unit, description).enveloped();
        if same(unit, "Pa") {
            v.range(PRESSURE_OUTPUT_RANGE.0, PRESSURE_OUTPUT_RANGE.1)
        } else {
            v
        }
    }
    /// A discrete boolean output.
    pub const fn bool_output(vr: u32, name: &'static str, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Boolean, Causality::Output, Variability::Discrete, Start::None, "", description)
    }
    pub const fn time(vr: u32) -> Var {
        Var::base(vr, "time", Kind::Real, Causality::Independent, Variability::Continuous, Start::None, "s", "Simulation time")
    }

    pub const fn display(mut self, unit: &'static str) -> Var {
        self.display_unit = unit;
        self
    }
    pub const fn min(mut self, v: f64) -> Var {
        self.min = Some(v);
        self.min_exclusive = false;
        self
    }
    pub const fn max(mut self, v: f64) -> Var {
        self.max = Some(v);
        self
    }
    pub const fn range(self, lo: f64, hi: f64) -> Var {
        self.min(lo).max(hi)
    }
    /// Strictly positive (mass, area, volume, bulk modulus, ...): at least the smallest value
    /// of the unit's envelope (> 0 for a unit without one).
    pub const fn positive(mut self) -> Var {
        match envelope(self.unit) {
            Some((lo, _)) => {
                self.min = Some(lo);
                self.min_exclusive = false;
            }
            None => {
                self.min = Some(0.0);
                self.min_exclusive = true;
            }
        }
        self
    }
    pub const fn saturating(mut self) -> Var {
        self.out_of_range = OutOfRange::Saturate;
        self
    }
    pub const fn depends(mut self, vrs: &'static [u32]) -> Var {
        self.depends_on = vrs;
        self
    }

    /// Check a candidate value against the declared range. `Ok(v)` is the value to store (possibly
    /// saturated, with `true` meaning "was saturated"), `Err(msg)` names the variable.
    pub fn check_value(&self, v: f64) -> Result<(f64, bool), String> {
        if !v.is_finite() {
            return Err(format!("{} = {} is not a finite number", self.name, v));
        }
        if !self.in_range(v) {
            return self.out_of_range(v);
        }
        Ok((v, false))
    }

    /// Is `v` inside the declared `[min, max]` (`(min, max]` with an exclusive minimum)?
    #[inline]
    pub fn in_range(&self, v: f64) -> bool {
        let lo_bad = match self.min {
            Some(lo) => (self.min_exclusive && v <= lo) || v < lo,
            None => false,
        };
        let hi_bad = matches!(self.max, Some(hi) if v > hi);
        !(lo_bad || hi_bad)
    }

    /// The declared range as text: `[0.001, 1e+12] Pa`, `(0, 0.01]`, `> 0 kg`.
    pub fn range_text(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let open = if self.min_exclusive { "(" } else { "[" };
        match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("{}{}, {}]{}", open, fmt_num(lo), fmt_num(hi), unit),
            (Some(lo), None) if self.min_exclusive => format!("> {}{}", fmt_num(lo), unit),
            (Some(lo), None) => format!(">= {}{}", fmt_num(lo), unit),
            (None, Some(hi)) => format!("<= {}{}", fmt_num(hi), unit),
            (None, None) => "any finite value".into(),
        }
    }

    fn out_of_range(&self, v: f64) -> Result<(f64, bool), String> {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        if self.out_of_range == OutOfRange::Saturate && self.causality == Causality::Input {
            let s = v.clamp(self.min.unwrap_or(f64::NEG_INFINITY), self.max.unwrap_or(f64::INFINITY));
            return Ok((s, true));
        }
        let shown = if self.kind == Kind::Integer { format!("{}", v as i64) } else { fmt_num(v) };
        Err(format!("{} = {}{} is outside its physical range {}", self.name, shown, unit, self.range_text()))
    }
}
