//! libFuzzer target: the input bytes decode into a sequence of FMI calls on one FMU of
//! `crane_fmu::models::ALL` (byte 0 picks it); decoding and checks are shared with the stable
//! test `tests/capi_sequence.rs` (`tests/fuzzing/mod.rs`). A failed check panics, which
//! libFuzzer reports as a crash with the reproducing input.
#![no_main]

#[path = "../../tests/fuzzing/mod.rs"]
mod fuzzing;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    fuzzing::run_input(data);
});
