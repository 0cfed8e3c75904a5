//! Any bytes as a ranker dataset's manifest, with image and class files of
//! the size it asks for (up to 4 samples, their bytes from the input):
//! `Dataset::load` refuses them with an error naming the file, or gives a
//! dataset whose labels and triplets can be computed.
#![no_main]

use ranker::dataset::{CLASSES, IMAGES, MANIFEST};
use ranker::inference::range_image::{COLUMNS, ROWS};
use ranker::Dataset;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let end = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let (manifest, pixels) = (&data[..end], &data[end..]);
    // The files a manifest of n samples needs, filled from the rest of the input.
    let samples = serde_json::from_slice::<serde_json::Value>(manifest)
        .ok()
        .and_then(|v| v.get("samples")?.as_array().map(Vec::len))
        .filter(|&n| n <= 4)
        .unwrap_or(0);
    let fill = |len: usize| -> Vec<u8> {
        if pixels.is_empty() {
            vec![0; len]
        } else {
            pixels.iter().copied().cycle().take(len).collect()
        }
    };
    let dir = std::env::temp_dir().join(format!("drbench-fuzz-dataset-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(MANIFEST), manifest).unwrap();
    std::fs::write(dir.join(IMAGES), fill(samples * ROWS * COLUMNS * 2)).unwrap();
    std::fs::write(dir.join(CLASSES), fill(samples * ROWS * COLUMNS)).unwrap();
    if let Ok(data) = Dataset::load(&dir) {
        assert!(data.labels().iter().all(|l| l.is_finite()));
        let stations = data.triplets(&data.scenes(), 0.0);
        assert!(stations.iter().flatten().all(|t| t.anchor.max(t.positive).max(t.negative) < data.len()));
    }
});
