//! Declaring a variable table: [`variables!`](crate::variables) writes an FMU's
//! [`Var`] table and its named value-reference constants (`vr::X`) from one list.
//!
//! The value reference of a variable is its position in the list (the FMI layer dispatches by
//! index), so no number is written by hand. Value references are the FMU's interface: append new
//! variables at the end, never insert or reorder (the committed `modelDescription/*.xml` and the
//! GUID would change, and `tests/tables.rs` says so).
//!
//! The table's structure is checked when the crate compiles ([`table_fault`], a `const fn`):
//! value reference = position, unique names, a start value exactly where FMI 2.0 requires one
//! and of the variable's type, `min <= max`, dependencies only of outputs on inputs. What needs
//! the unit tables or a start value's range stays in the run-time
//! [`ModelInfo::check_table`](super::model::ModelInfo::check_table).

use super::vars::{same, Causality, Kind, Start, Var};

/// Declares `pub mod vr` (one `u32` constant per name, numbered by position) and
/// `pub static VARIABLES: &[Var]` from one list, and checks the table at compile time.
///
/// Each entry is `NAME: constructor(arguments).builder(...)...`, where `constructor` is one of
/// the [`Var`] constructors without its value-reference argument (the macro passes `vr::NAME`):
///
/// ```ignore
/// crate::variables! {
///     TIME: time(),
///     U: input("u", 0.0, "", "Input, copied to y"),
///     Y: output("y", "", "Output y = u").depends(&[vr::U]),
/// }
/// ```
///
/// A block of several variables written once elsewhere (a port) is one entry
/// `[NAME1, NAME2, ...]: path::to::block(arguments)`: `block` is a `const fn` that takes the
/// value reference of the block's first variable, then `arguments`, and returns `[Var; n]` with
/// consecutive value references; `n` must equal the number of names.
#[macro_export]
macro_rules! variables {
    ($( $($name:ident)? $([$($block:ident),+ $(,)?])? : $($ctor:ident)::+ ( $($arg:expr),* $(,)? ) $(. $method:ident ( $($marg:expr),* $(,)? ) )* ),+ $(,)?) => {
        /// Positions in the variable table: the value references.
        #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
        #[repr(u32)]
        enum VariablePosition { $( $($name,)? $($($block,)+)? )+ __COUNT }

        /// Value references, numbered by position in the variable table.
        pub mod vr {
            $( $(pub const $name: u32 = super::VariablePosition::$name as u32;)? $($(pub const $block: u32 = super::VariablePosition::$block as u32;)+)? )+
        }

        const VARIABLE_TABLE: [$crate::fmi::vars::Var; VariablePosition::__COUNT as usize] = $crate::fmi::declare::flatten(&[
            $( $crate::__variables_entry!([$($name)?] [$($($block)+)?] $($ctor)::+ ( $($arg),* ) $(. $method ( $($marg),* ) )*), )+
        ]);
        const _: () = $crate::fmi::declare::assert_well_formed(&VARIABLE_TABLE);

        pub static VARIABLES: &[$crate::fmi::vars::Var] = &VARIABLE_TABLE;
    };
}

/// One entry of [`variables!`] as a slice: a single variable or a block.
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_entry {
    ([$name:ident] [] $ctor:ident ( $($arg:expr),* ) $(. $method:ident ( $($marg:expr),* ) )*) => {
        &[$crate::fmi::vars::Var::$ctor(vr::$name, $($arg),*) $(. $method ( $($marg),* ) )*]
    };
    ([] [$first:ident $($more:ident)*] $($ctor:ident)::+ ( $($arg:expr),* )) => {
        &$($ctor)::+(vr::$first, $($arg),*)
    };
}

/// The entries of [`variables!`] in one array; a block that returns more or fewer variables
/// than it names stops the compilation.
pub const fn flatten<const N: usize>(parts: &[&[Var]]) -> [Var; N] {
    let mut out = [Var::time(0); N];
    let (mut k, mut i) = (0, 0);
    while i < parts.len() {
        let mut j = 0;
        while j < parts[i].len() {
            assert!(k < N, "variables!: a block returns more variables than it names");
            out[k] = parts[i][j];
            k += 1;
            j += 1;
        }
        i += 1;
    }
    assert!(k == N, "variables!: a block returns fewer variables than it names");
    out
}

/// The first structural fault of a table: `(index of the variable, what is wrong)`.
pub const fn table_fault(vars: &[Var]) -> Option<(usize, &'static str)> {
    let mut i = 0;
    while i < vars.len() {
        let v = &vars[i];
        if v.vr as usize != i {
            return Some((i, "value reference differs from its position in the table"));
        }
        let mut j = 0;
        while j < i {
            if same(vars[j].name, v.name) {
                return Some((i, "duplicate variable name"));
            }
            j += 1;
        }
        let needs_start = matches!(v.causality, Causality::Parameter | Causality::Input);
        if needs_start == matches!(v.start, Start::None) {
            return Some((i, "start value presence is wrong for its causality"));
        }
        match (v.kind, v.start) {
            (_, Start::None) | (Kind::Real, Start::Real(_)) | (Kind::Integer, Start::Integer(_)) | (Kind::Boolean, Start::Boolean(_)) | (Kind::String, Start::String(_)) => {}
            _ => return Some((i, "start value has the wrong type")),
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            if !(lo <= hi) {
                return Some((i, "min > max"));
            }
        }
        let mut d = 0;
        while d < v.depends_on.len() {
            let to = v.depends_on[d] as usize;
            if !matches!(v.causality, Causality::Output) || to >= vars.len() || !matches!(vars[to].causality, Causality::Input) {
                return Some((i, "dependency must be of an output on an input"));
            }
            d += 1;
        }
        i += 1;
    }
    None
}

/// Stops the compilation (in a `const`) on the first fault of [`table_fault`], naming the
/// variable and the fault.
pub const fn assert_well_formed(vars: &[Var]) {
    if let Some((i, fault)) = table_fault(vars) {
        let mut buf = [0u8; 256];
        panic!("{}", join(&mut buf, &["variable table: ", vars[i].name, ": ", fault]));
    }
}

/// `parts` joined in `buf` (cut at its length): a message for a compile-time panic, which
/// formats one `&str` only.
const fn join<'a>(buf: &'a mut [u8; 256], parts: &[&str]) -> &'a str {
    let (mut k, mut p) = (0, 0);
    while p < parts.len() {
        let b = parts[p].as_bytes();
        let mut i = 0;
        while i < b.len() && k < buf.len() {
            buf[k] = b[i];
            k += 1;
            i += 1;
        }
        p += 1;
    }
    match core::str::from_utf8(buf.split_at(k).0) {
        Ok(s) => s,
        Err(_) => "variable table is malformed",
    }
}

