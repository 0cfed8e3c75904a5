//! Any bytes as a ranker model file: `DriftRanker::load` refuses them with
//! an error naming the file, or gives a ranker whose ranks are finite.
#![no_main]

use std::sync::Once;

use libfuzzer_sys::fuzz_target;

static QUIET: Once = Once::new();

fuzz_target!(|data: &[u8]| {
    // The loader catches the panics of burn's decoder on a corrupt file;
    // libfuzzer's hook would abort at them before they are caught. A panic
    // that escapes the loader still aborts, at libfuzzer's own catch.
    QUIET.call_once(|| std::panic::set_hook(Box::new(|_| {})));
    let path = std::env::temp_dir().join(format!("drbench-fuzz-model-{}.bpk", std::process::id()));
    std::fs::write(&path, data).unwrap();
    if let Ok(ranker) = agents::drndef::DriftRanker::load(&path) {
        let image = vec![0.25; agents::drndef::range_image::ROWS * agents::drndef::range_image::COLUMNS];
        assert!(ranker.rank(&[&image])[0].is_finite());
    }
});
