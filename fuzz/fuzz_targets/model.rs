//! Any bytes as a ranker model file: `DriftRanker::from_bytes` refuses them
//! with an error naming the file, or gives a ranker whose ranks are finite.
#![no_main]

use std::path::Path;
use std::sync::Once;

use ranker::inference::range_image::{COLUMNS, ROWS};
use ranker::DriftRanker;
use libfuzzer_sys::fuzz_target;

static QUIET: Once = Once::new();

fuzz_target!(|data: &[u8]| {
    // The loader catches the panics of burn's decoder on a corrupt file;
    // libfuzzer's hook would abort at them before they are caught. A panic
    // that escapes the loader still aborts, at libfuzzer's own catch.
    QUIET.call_once(|| std::panic::set_hook(Box::new(|_| {})));
    if let Ok(ranker) = DriftRanker::from_bytes(data, Path::new("fuzz.bpk")) {
        assert!(ranker.rank(&[&vec![0.25; ROWS * COLUMNS]])[0].is_finite());
    }
});
