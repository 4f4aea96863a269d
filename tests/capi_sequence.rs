//! Short deterministic run of the byte-driven C-API call-sequence fuzzer (`tests/fuzzing`),
//! over every FMU of the crate, on stable Rust: fixed seeds plus the committed libFuzzer corpus
//! (`fuzz/corpus/capi_sequence`). The long run is libFuzzer: `scripts/fuzz_long.sh`.
//! `CRANE_SEQ_FUZZ_SEEDS` sets the number of seeded inputs per FMU (default 60).

mod fuzzing;

use crane_fmu::models::ALL;
use fuzzing::{run_input, seeded_input, valid_sequence_input, Stats};

#[test]
fn byte_driven_call_sequences_follow_the_state_machine_on_every_fmu() {
    let n: u64 = std::env::var("CRANE_SEQ_FUZZ_SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(60);
    let mut total = Stats::default();
    for (k, info) in ALL.iter().enumerate() {
        let mut st = run_input(&valid_sequence_input(k));
        for seed in 0..n {
            let len = 16 + (seed as usize * 37) % 700;
            st += run_input(&seeded_input(k, seed ^ ((k as u64) << 32), len));
        }
        assert!(st.steps_ok > 0, "{}: no step ever succeeded: the fuzzer does not reach stepping", info.model_name);
        assert!(st.errors > 0, "{}: no call was refused: the fuzzer does not reach the error paths", info.model_name);
        println!(
            "{}: {} sequences, {} calls ({} fmi2Error, {} fmi2Warning, {} fmi2Discard, {} successful steps), 0 crashes",
            info.model_name, st.sequences, st.calls, st.errors, st.warnings, st.discards, st.steps_ok
        );
        total += st;
    }
    println!("all FMUs: {} sequences, {} calls, 0 crashes", total.sequences, total.calls);
}

#[test]
fn committed_corpus_replays_cleanly() {
    // CRANE_CORPUS_DIR replays another corpus (e.g. fuzz/work_corpus after a libFuzzer run).
    let dir = match std::env::var_os("CRANE_CORPUS_DIR") {
        Some(d) => std::path::PathBuf::from(d),
        None => std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/capi_sequence"),
    };
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {}", dir.display(), e)).map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= ALL.len(), "corpus has {} inputs, expected at least one per FMU", files.len());
    let mut total = Stats::default();
    let mut seen = vec![false; ALL.len()];
    let mut per_fmu = vec![Stats::default(); ALL.len()];
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let k = data.first().map(|&b0| b0 as usize % ALL.len()).unwrap_or(0);
        seen[k] = true;
        let st = run_input(&data);
        per_fmu[k] += st;
        total += st;
    }
    assert!(seen.iter().all(|&s| s), "corpus misses an FMU");
    for (info, st) in ALL.iter().zip(&per_fmu) {
        println!("corpus {}: {} inputs, {} calls, {} successful steps", info.model_name, st.sequences, st.calls, st.steps_ok);
    }
    println!("corpus: {} inputs, {} calls, 0 crashes", total.sequences, total.calls);
}

/// Regenerate the seed corpus: `cargo test --release --test capi_sequence -- --ignored write_seed_corpus`.
#[test]
#[ignore]
fn write_seed_corpus() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/capi_sequence");
    std::fs::create_dir_all(&dir).unwrap();
    for (k, info) in ALL.iter().enumerate() {
        std::fs::write(dir.join(format!("valid_{}", info.identifier)), valid_sequence_input(k)).unwrap();
        for seed in 0..3u64 {
            std::fs::write(dir.join(format!("seed{}_{}", seed, info.identifier)), seeded_input(k, 1000 + seed, 400)).unwrap();
        }
    }
}
