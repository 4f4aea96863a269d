//! The variable table: the single source of truth of an FMU.
//!
//! Each model declares one `static` slice of [`Var`]. The C API (value-reference dispatch and
//! range checks), the generated `modelDescription.xml`, the HTML documentation and the GUID are
//! all derived from it. The value reference of a variable equals its index in the table, which
//! [`ModelInfo::check_table`](super::model::ModelInfo::check_table) enforces.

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

impl Var {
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
        Var::base(vr, name, Kind::Real, Causality::Parameter, Variability::Fixed, Start::Real(start), unit, description)
    }
    /// A real parameter that may also be changed between communication steps.
    pub const fn tunable(vr: u32, name: &'static str, start: f64, unit: &'static str, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Real, Causality::Parameter, Variability::Tunable, Start::Real(start), unit, description)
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
        Var::base(vr, name, Kind::Real, Causality::Input, Variability::Continuous, Start::Real(start), unit, description)
    }
    /// A continuous real output.
    pub const fn output(vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Var {
        Var::base(vr, name, Kind::Real, Causality::Output, Variability::Continuous, Start::None, unit, description)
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
        self
    }
    pub const fn max(mut self, v: f64) -> Var {
        self.max = Some(v);
        self
    }
    pub const fn range(self, lo: f64, hi: f64) -> Var {
        self.min(lo).max(hi)
    }
    /// Strictly positive (mass, area, volume, bulk modulus, ...).
    pub const fn positive(mut self) -> Var {
        self.min = Some(0.0);
        self.min_exclusive = true;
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
        let lo_bad = match self.min {
            Some(lo) => (self.min_exclusive && v <= lo) || v < lo,
            None => false,
        };
        let hi_bad = matches!(self.max, Some(hi) if v > hi);
        if !(lo_bad || hi_bad) {
            return Ok((v, false));
        }
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let range = match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("[{}, {}]{}", lo, hi, unit),
            (Some(lo), None) if self.min_exclusive => format!("> {}{}", lo, unit),
            (Some(lo), None) => format!(">= {}{}", lo, unit),
            (None, Some(hi)) => format!("<= {}{}", hi, unit),
            (None, None) => unreachable!(),
        };
        if self.out_of_range == OutOfRange::Saturate && self.causality == Causality::Input {
            let s = v.clamp(self.min.unwrap_or(f64::NEG_INFINITY), self.max.unwrap_or(f64::INFINITY));
            return Ok((s, true));
        }
        Err(format!("{} = {}{} is outside its physical range {}", self.name, v, unit, range))
    }
}
