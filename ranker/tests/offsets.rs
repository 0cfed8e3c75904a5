//! The offset ranker: its head's scores are sums of pixel contributions,
//! training learns which candidate a picture favours, and its file is its
//! own (refused as a drift ranker's and the other way round).

use burn::prelude::*;
use ranker::dataset::{Dataset, Manifest, Sample, FORMAT};
use ranker::evaluation::choice::choices;
use ranker::inference::network::{seeded_init, HeadKind, Ranker, COLUMNS, ROWS};
use ranker::inference::offset_head::{OffsetHead, CANDIDATES};
use ranker::training::{offsets, split_by_scene};
use ranker::{train, DriftRanker, Label, ModelError, OffsetRanker, TrainConfig, Trained, OFFSET_CANDIDATES_M};
use sim::Class;

/// Stations whose least drift is toward the side a bright band is on: at
/// even stations the band is on the left and the drift falls toward the
/// left candidates, at odd ones the other way. Every image of a station
/// (one per candidate, two seeds) shows the band, a little brighter the
/// nearer the ego is to it.
fn sided(scenes: &[&str], stations: u32) -> Dataset {
    let mut data = Dataset::new(Manifest {
        format: FORMAT.into(),
        rows: ROWS,
        columns: COLUMNS,
        r_max_m: 45.0,
        horizon_m: 20.0,
        station_spacing_m: 4.0,
        offsets_m: OFFSET_CANDIDATES_M.to_vec(),
        command: "test".into(),
        shard: None,
        near_traffic_dropped: None,
        samples: Vec::new(),
    });
    let classes = vec![Class::Ground; ROWS * COLUMNS];
    for (si, scene) in scenes.iter().enumerate() {
        for station in 0..stations {
            let left = station % 2 == 0;
            for seed in 0..2u64 {
                for (k, &offset_m) in OFFSET_CANDIDATES_M.iter().enumerate() {
                    let mut image = vec![0.1f32; ROWS * COLUMNS];
                    // Columns 0..899 are the left half.
                    let start = if left { 300 } else { 1200 } + (37 * si + 11 * station as usize) % 200;
                    let toward = if left { k } else { CANDIDATES - 1 - k };
                    for r in 4..12 {
                        for c in start..start + 150 {
                            image[r * COLUMNS + c] = 0.5 + 0.05 * toward as f32;
                        }
                    }
                    let drift_m = 0.05 + 0.02 * (CANDIDATES - 1 - toward) as f64 + 0.001 * seed as f64;
                    let sample = Sample {
                        scene: scene.to_string(),
                        offset_m,
                        seed,
                        station,
                        s_m: 4.0 * station as f64,
                        drift_m,
                        drift_rate: None,
                        error_xy_m: None,
                        edges: None,
                    };
                    data.push(sample, &image, &classes);
                }
            }
        }
    }
    data
}

#[test]
fn the_offset_head_scores_each_candidate_as_a_sum_of_contributions() {
    let device = Device::flex();
    let head = seeded_init(3, &device, || OffsetHead::new(8, &device));
    let (c, h, w) = (8, ROWS, COLUMNS / 8);
    let a: Vec<f32> = (0..c * h * w).map(|i| ((i * 2654435761usize) % 1000) as f32 / 500.0 - 1.0).collect();
    let activations = Tensor::<4>::from_data(TensorData::new(a, [1, c, h, w]), &device);
    let z: Vec<f32> = head.forward(activations.clone()).into_data().try_to_vec::<f32>().unwrap();
    assert_eq!(z.len(), CANDIDATES);
    let parts: Vec<f32> = head.contributions(activations).into_data().try_to_vec::<f32>().unwrap();
    for (k, zk) in z.iter().enumerate() {
        let sum: f32 = parts[k * h * w..(k + 1) * h * w].iter().sum();
        assert!((zk - sum).abs() < 1e-4 * (1.0 + zk.abs()), "candidate {k}: z {zk}, sum {sum}");
    }
}

/// Trained on stations whose best side the picture shows, the head picks
/// that side on scenes it never saw, and its choices take the headroom.
#[test]
fn training_learns_which_side_the_picture_favours() {
    let data = sided(&["a", "b"], 8);
    let (train_scenes, val_scenes) = split_by_scene(&data.scenes(), 0, 0.5);
    let config = TrainConfig { epochs: 10, head: HeadKind::Offsets, learning_rate: 1e-2, ..TrainConfig::default() };
    let train_st = data.stations(&train_scenes, &config.stations()).unwrap();
    let val_st = data.stations(&val_scenes, &config.stations()).unwrap();
    let untrained = OffsetRanker::new(&Ranker::seeded(HeadKind::Offsets, 0, &Device::flex()));
    let before = offsets::evaluate(&untrained, &data, &val_st);
    let Trained { model, epochs, .. } = train(&data, &train_st, &val_st, &config, &mut |_| {});
    assert_eq!(epochs.len(), 10);
    let ranker = OffsetRanker::new(&model);
    let after = offsets::evaluate(&ranker, &data, &val_st);
    // Every image (one per candidate) asks for all 10 pairs of its station.
    assert_eq!(after.pairs, val_st.len() * CANDIDATES * 10);
    assert!(after.pair_accuracy >= 0.9 && after.loss < before.loss, "held-out {after:?} (untrained {before:?})");
    let z = offsets::scores(&ranker, &data, &val_st);
    let report = choices(&data, &z, Label::Drift);
    assert_eq!(report.images, val_st.len() * CANDIDATES);
    assert!(report.oracle < report.centre && report.headroom_share > 0.9, "{report:?}");
    // Both sides are chosen: the choice reads the picture, not a bias.
    let (left, right) = (report.chosen_share[CANDIDATES - 1], report.chosen_share[0]);
    assert!(left > 0.3 && right > 0.3, "{report:?}");
}

#[test]
fn an_offset_model_file_is_its_own() {
    let dir = std::env::temp_dir().join(format!("drbench-offsets-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let device = Device::flex();
    let image: Vec<f32> = (0..ROWS * COLUMNS).map(|i| ((i * 7919) % 1000) as f32 / 1000.0).collect();
    let offsets_path = dir.join("offsets.bpk");
    let model = Ranker::seeded(HeadKind::Offsets, 4, &device);
    DriftRanker::save(&model, &offsets_path).unwrap();
    let loaded = OffsetRanker::load(&offsets_path).unwrap();
    assert_eq!(loaded.scores(&[&image]), OffsetRanker::new(&model).scores(&[&image]));
    // An offset model is no drift ranker, and a drift ranker no offset model.
    let e = DriftRanker::load(&offsets_path).unwrap_err();
    assert!(matches!(e, ModelError::Invalid { .. }) && e.to_string().contains("offsets.bpk"), "{e}");
    let sectors_path = dir.join("sectors.bpk");
    DriftRanker::save(&Ranker::seeded(HeadKind::Sectors, 4, &device), &sectors_path).unwrap();
    let e = OffsetRanker::load(&sectors_path).unwrap_err();
    assert!(matches!(e, ModelError::Invalid { .. }) && e.to_string().contains("sectors.bpk"), "{e}");
    let truncated = dir.join("truncated.bpk");
    std::fs::write(&truncated, &std::fs::read(&offsets_path).unwrap()[..1000]).unwrap();
    assert!(matches!(OffsetRanker::load(&truncated), Err(ModelError::Invalid { .. })));
    assert!(matches!(OffsetRanker::load(&dir.join("nope.bpk")), Err(ModelError::Missing { .. })));
    // The built-in model loads.
    assert!(OffsetRanker::load_or_built_in(None).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}
