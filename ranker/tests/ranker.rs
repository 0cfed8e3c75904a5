//! The drift ranker: loss, padding, its heads and their explanations,
//! training on data whose order is known, and the model file.

use burn::prelude::*;
use ranker::dataset::{Dataset, Manifest, Sample, FORMAT};
use ranker::inference::network::{circular_pad_width, seeded_init, HeadKind, Ranker, COLUMNS, ROWS};
use ranker::inference::sector_head::{sector_class, SectorHead, SECTORS};
use ranker::training::loss::{pair_loss, pair_loss_value, triplet_loss, triplet_loss_value};
use ranker::training::{evaluate, split_by_scene, LossKind};
use ranker::{explain, grad_cam, train, DriftRanker, ModelError, RangeImage, TrainConfig, Trained};
use sim::Class;

fn vector(v: &[f32], device: &Device) -> Tensor<1> {
    Tensor::from_data(TensorData::new(v.to_vec(), [v.len()]), device)
}

fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().unwrap()
}

#[test]
fn loss_and_its_gradient_on_hand_picked_ranks() {
    let device = Device::flex().autodiff();
    // Triplet 1: 1 + 0.2 - 0.5 + (0.3-0.2)^2 + (0.3-0.5)^2 = 0.75.
    // With a = z_a - z_n and b = z_a - z_p the loss is
    // (a - 1/2)^2 + (b + 1/2)^2 + 1/2: never below 1/2 (beta = 1), the hinge
    // never opens, and triplet 2 sits at the minimum, a = 1/2, b = -1/2.
    let za = vector(&[0.3, 0.0], &device).require_grad();
    let zp = vector(&[0.5, 0.5], &device).require_grad();
    let zn = vector(&[0.2, -0.5], &device).require_grad();
    let loss = triplet_loss(za.clone(), zp.clone(), zn.clone(), 1.0);
    let l = values(loss.clone().without_autodiff());
    assert!((l[0] - 0.75).abs() < 1e-6 && (l[1] - 0.5).abs() < 1e-6, "{l:?}");
    assert!((triplet_loss_value(0.3, 0.5, 0.2, 1.0) - 0.75).abs() < 1e-12);
    let grads = loss.sum().backward();
    let (ga, gp, gn) =
        (values(za.grad(&grads).unwrap()), values(zp.grad(&grads).unwrap()), values(zn.grad(&grads).unwrap()));
    // dL/dza = 2(za - zn) + 2(za - zp); dL/dzp = -1 - 2(za - zp); dL/dzn = 1 - 2(za - zn).
    let close = |a: f32, b: f32| (a - b).abs() < 1e-5;
    assert!(close(ga[0], 0.2 - 0.4) && close(gp[0], -1.0 + 0.4) && close(gn[0], 1.0 - 0.2), "{ga:?} {gp:?} {gn:?}");
    assert!(close(ga[1], 0.0) && close(gp[1], 0.0) && close(gn[1], 0.0), "no gradient at the minimum");
}

#[test]
fn pair_loss_is_least_where_the_predicted_probability_is_the_target() {
    let device = Device::flex().autodiff();
    // d = z_less - z_more = 0.4 and -1; targets 0.9 and 0.5.
    let zl = vector(&[0.5, -0.5], &device).require_grad();
    let zm = vector(&[0.1, 0.5], &device).require_grad();
    let target = vector(&[0.9, 0.5], &device);
    let loss = pair_loss(zl.clone(), zm.clone(), target);
    let l = values(loss.clone().without_autodiff());
    let softplus = |d: f64| (1.0 + d.exp()).ln();
    assert!((l[0] as f64 - (softplus(0.4) - 0.9 * 0.4)).abs() < 1e-6, "{l:?}");
    assert!((pair_loss_value(0.5, 0.1, 0.9) - (softplus(0.4) - 0.36)).abs() < 1e-12);
    assert!((pair_loss_value(-0.5, 0.5, 0.5) - l[1] as f64).abs() < 1e-6);
    // dL/dz_less = sigmoid(d) - p, zero where sigmoid(d) = p.
    let grads = loss.sum().backward();
    let (gl, gm) = (values(zl.grad(&grads).unwrap()), values(zm.grad(&grads).unwrap()));
    let sigmoid = |d: f64| 1.0 / (1.0 + (-d).exp());
    assert!((gl[0] as f64 - (sigmoid(0.4) - 0.9)).abs() < 1e-6 && (gl[0] + gm[0]).abs() < 1e-6, "{gl:?} {gm:?}");
    let at_target = (0.9f64 / 0.1).ln();
    let near = |d: f64| pair_loss_value(d, 0.0, 0.9);
    assert!(near(at_target) < near(at_target - 0.01) && near(at_target) < near(at_target + 0.01));
    // Far out it stays finite (no overflow of exp).
    assert!(pair_loss_value(-800.0, 0.0, 1.0).is_finite() && (pair_loss_value(800.0, 0.0, 1.0)).abs() < 1e-9);
}

#[test]
fn circular_padding_wraps_the_first_and_last_columns_into_each_other() {
    let device = Device::flex();
    let w = 6;
    let data: Vec<f32> = (0..2 * w).map(|i| i as f32).collect();
    let x = Tensor::<4>::from_data(TensorData::new(data, [1, 1, 2, w]), &device);
    let padded = values(circular_pad_width(x, 2));
    let rows: Vec<&[f32]> = padded.chunks(w + 4).collect();
    assert_eq!(rows[0], &[4.0, 5.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 0.0, 1.0]);
    assert_eq!(rows[1], &[10.0, 11.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 6.0, 7.0]);
    // The network is round: its deep features at column 0 see the image's
    // last columns (through the circular padding), and not its middle.
    let model = Ranker::new(HeadKind::Sectors, &device);
    let deep_column_0 = |image: &[f32]| -> Vec<f32> {
        let x = Tensor::<4>::from_data(TensorData::new(image.to_vec(), [1, 1, ROWS, COLUMNS]), &device);
        values(model.features(x).narrow(3, 0, 1))
    };
    let base = vec![0.3f32; ROWS * COLUMNS];
    let (mut last, mut middle) = (base.clone(), base.clone());
    for r in 0..ROWS {
        last[r * COLUMNS + 1799] = 0.9;
        middle[r * COLUMNS + 900] = 0.9;
    }
    let at_base = deep_column_0(&base);
    assert_ne!(deep_column_0(&last), at_base, "column 1799 must reach deep column 0");
    assert_eq!(deep_column_0(&middle), at_base, "column 900 is outside deep column 0's field");
}

#[test]
fn gradcam_lights_up_what_the_head_looks_at() {
    let device = Device::flex();
    // Activations: two channels over 16 x 225, all ones. The head counts
    // channel 0 in deep columns 100..110 only.
    let (c, h, w) = (2, ROWS, COLUMNS / 8);
    let activations = Tensor::<4>::ones([1, c, h, w], &device);
    let mut mask = vec![0.0f32; c * h * w];
    for r in 0..h {
        for k in 100..110 {
            mask[r * w + k] = 1.0;
        }
    }
    let mask = Tensor::<4>::from_data(TensorData::new(mask, [1, c, h, w]), &device);
    let out = grad_cam(activations, |a| (a * mask.clone()).sum_dim(3).sum_dim(2).sum_dim(1).flatten::<1>(0, 3));
    assert_eq!(out.len(), 1);
    assert!((out[0].rank - (h * 10) as f32).abs() < 1e-3);
    // The gradient is spread over the channel, so the map is uniform where
    // channel 0 is active: everything. Make the activation itself local.
    let mut act = vec![0.0f32; c * h * w];
    for r in 0..h {
        for k in 95..115 {
            act[r * w + k] = 1.0;
        }
    }
    let activations = Tensor::<4>::from_data(TensorData::new(act, [1, c, h, w]), &device);
    let out = grad_cam(activations, |a| (a * mask.clone()).sum_dim(3).sum_dim(2).sum_dim(1).flatten::<1>(0, 3));
    let map = &out[0].map;
    assert_eq!(map.len(), ROWS * COLUMNS);
    // Deep columns 95..115 are image columns 760..920.
    let inside = (0..ROWS).map(|r| map[r * COLUMNS + 840]).fold(f32::INFINITY, f32::min);
    let outside = (0..ROWS).flat_map(|r| [map[r * COLUMNS + 100], map[r * COLUMNS + 1500]]).fold(0.0, f32::max);
    assert!(inside > 0.99 && outside < 1e-6, "inside {inside}, outside {outside}");
}

#[test]
fn a_pixel_reprojects_to_where_its_point_was() {
    let image = RangeImage::vlp16();
    for p in [[10.0f64, 3.0, -1.0], [-4.0, -7.0, 0.5], [0.5, 12.0, -2.0]] {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let (row, col) = image.pixel_of(p);
        let q = image.point_of(row, col, r);
        let gap = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)).sqrt();
        // Within half a pixel: 0.1 deg across, 1 deg up.
        assert!(gap < r * 0.01, "{p:?} -> ({row}, {col}) -> {q:?}");
        assert_eq!(image.pixel_of(q), (row, col));
        // The tables of `directions` give the same point, to the bit.
        assert_eq!(image.directions().point(row, col, r), q);
        assert_eq!(image.directions().point_of_pixel(row * COLUMNS + col, r), q);
    }
}

/// Mirroring the image is mirroring the world about the sensor's forward
/// axis: a point at (x, y, z) lands where (x, -y, z) did.
#[test]
fn the_mirrored_image_sees_the_mirrored_world() {
    let image = RangeImage::vlp16();
    let (rows, columns) = (image.rows, image.columns);
    for p in [[10.0f64, 3.0, -1.0], [-4.0, -7.0, 0.5], [0.5, 12.0, -2.0], [8.0, 0.01, 0.0]] {
        let mut pixels = vec![0.0f32; rows * columns];
        let (row, col) = image.pixel_of(p);
        pixels[row * columns + col] = 1.0;
        let mirrored = RangeImage::mirrored(&pixels, columns);
        assert_eq!(
            mirrored.iter().position(|&v| v == 1.0),
            Some(row * columns + image.pixel_of([p[0], -p[1], p[2]]).1)
        );
    }
}

/// Images whose order is known: a band whose brightness rises with the
/// offset index, and drift that falls with it.
fn synthetic(scenes: &[&str], stations: u32) -> Dataset {
    let mut data = Dataset::new(Manifest {
        format: FORMAT.into(),
        rows: ROWS,
        columns: COLUMNS,
        r_max_m: 45.0,
        horizon_m: 15.0,
        station_spacing_m: 2.0,
        offsets_m: vec![-2.0, -1.0, 0.0, 1.0, 2.0],
        command: "test".into(),
        shard: None,
        near_traffic_dropped: None,
        samples: Vec::new(),
    });
    let classes = vec![Class::Ground; ROWS * COLUMNS];
    for (si, scene) in scenes.iter().enumerate() {
        for station in 0..stations {
            for k in 0..5u32 {
                let mut image = vec![0.1f32; ROWS * COLUMNS];
                let start = (200 * station as usize + 37 * si) % (COLUMNS - 200);
                for r in 4..12 {
                    for c in start..start + 150 {
                        image[r * COLUMNS + c] = 0.15 + 0.17 * k as f32;
                    }
                }
                let sample = Sample {
                    scene: scene.to_string(),
                    offset_m: k as f64 - 2.0,
                    seed: 0,
                    station,
                    s_m: 2.0 * station as f64,
                    drift_m: 0.05 * (5 - k) as f64,
                    drift_rate: None,
                    error_xy_m: None,
                    edges: None,
                };
                data.push(sample, &image, &classes);
            }
        }
    }
    data
}

/// A dataset's identity is its data: the command that made it (whose paths
/// differ from clone to clone) does not change it, an image or a class does.
#[test]
fn the_dataset_hash_is_of_the_data_not_of_the_command() {
    let data = synthetic(&["a"], 1);
    let (sample, image, classes) = (data.manifest.samples[0].clone(), data.image(0), data.classes(0).to_vec());
    let hash = |image: &[f32], classes: &[Class], command: &str| {
        let mut d = synthetic(&[], 0);
        d.manifest.command = command.into();
        d.push(sample.clone(), image, classes);
        d.hash()
    };
    let here = hash(&image, &classes, "drbench dataset a.yaml");
    assert_eq!(hash(&image, &classes, "drbench dataset /elsewhere/a.yaml"), here);
    let mut brighter = image.clone();
    brighter[0] += 0.1;
    let mut poles = classes.clone();
    poles[0] = Class::Pole;
    assert_ne!(hash(&brighter, &classes, "drbench dataset a.yaml"), here);
    assert_ne!(hash(&image, &poles, "drbench dataset a.yaml"), here);
}

/// A merge keeps every part's images in order and how each was made, and
/// refuses parts whose labels cannot rank together or that share a scene.
#[test]
fn datasets_merge_in_order_and_refuse_what_does_not_belong_together() {
    let part = |scenes: &[&str], dropped: Option<usize>, command: &str| {
        let mut d = synthetic(scenes, 2);
        d.manifest.near_traffic_dropped = dropped;
        d.manifest.command = command.into();
        d
    };
    let (a, b) = (part(&["a"], Some(3), "made a"), part(&["b", "c"], Some(4), "made b"));
    let expected: Vec<Vec<f32>> = (0..a.len()).map(|i| a.image(i)).chain((0..b.len()).map(|i| b.image(i))).collect();
    let samples = [a.manifest.samples.clone(), b.manifest.samples.clone()].concat();
    let merged = Dataset::merge(vec![("A".into(), a), ("B".into(), b)], "drbench dataset-merge A B").unwrap();
    assert_eq!(merged.manifest.samples, samples);
    assert_eq!((0..merged.len()).map(|i| merged.image(i)).collect::<Vec<_>>(), expected);
    assert_eq!(merged.manifest.near_traffic_dropped, Some(7));
    assert_eq!(merged.manifest.command, "drbench dataset-merge A B (merging A: made a; B: made b)");
    // A part that did not count its images near traffic leaves the total unknown.
    let merged =
        Dataset::merge(vec![("A".into(), part(&["a"], Some(3), "")), ("B".into(), part(&["b"], None, ""))], "");
    assert_eq!(merged.unwrap().manifest.near_traffic_dropped, None);

    let refused = |b: Dataset| match Dataset::merge(vec![("A".into(), part(&["a"], None, "")), ("B".into(), b)], "") {
        Err(e) => e.to_string(),
        Ok(_) => panic!("merged"),
    };
    let mut longer = part(&["b"], None, "");
    longer.manifest.horizon_m = 20.0;
    let message = refused(longer);
    assert!(message.starts_with("B/manifest.json") && message.contains("horizon_m is 20, A's is 15"), "{message}");
    let mut fewer_offsets = part(&["b"], None, "");
    fewer_offsets.manifest.offsets_m.pop();
    assert!(refused(fewer_offsets).starts_with("B/manifest.json"));
    let message = refused(part(&["b", "a"], None, ""));
    assert!(message.starts_with("B/manifest.json") && message.contains("scene a is in A too"), "{message}");
}

#[test]
fn training_learns_an_order_that_is_there() {
    let data = synthetic(&["a", "b"], 6);
    let (train_scenes, val_scenes) = split_by_scene(&data.scenes(), 0, 0.5);
    assert_eq!((train_scenes.len(), val_scenes.len()), (1, 1));
    for (loss, head) in [
        (LossKind::Ranking, HeadKind::Sectors),
        (LossKind::Paper, HeadKind::Sectors),
        (LossKind::Ranking, HeadKind::Dense),
    ] {
        // Two Adam steps an epoch here: at the default 1e-3 the sector head,
        // whose rank is a weighted mean of pixel scores, moves too little in
        // 24 steps (held-out pair accuracy 0.9 but loss 0.692 against 0.693
        // untrained), so the test takes larger steps.
        let config = TrainConfig { epochs: 12, loss, head, learning_rate: 1e-2, ..TrainConfig::default() };
        let train_st = data.stations(&train_scenes, &config.stations()).unwrap();
        let val_st = data.stations(&val_scenes, &config.stations()).unwrap();
        assert_eq!(train_st.iter().map(|s| s.triplets.len()).sum::<usize>(), 60, "6 stations x C(5,3)");
        assert_eq!(train_st.iter().map(|s| s.pairs.len()).sum::<usize>(), 60, "6 stations x C(5,2)");
        let untrained = evaluate(&DriftRanker::new(&Ranker::new(head, &Device::flex())), &data, &val_st, &config);
        let Trained { model, epochs: reports, .. } = train(&data, &train_st, &val_st, &config, &mut |_| {});
        assert_eq!(reports.len(), 12);
        let trained = evaluate(&DriftRanker::new(&model), &data, &val_st, &config);
        // Chance for the order z_p > z_a > z_n of three ranks is 1/6, for a pair 1/2.
        let (a, u) = (trained, untrained);
        assert!(a.accuracy >= 0.8 && a.pair_accuracy >= 0.9, "{loss:?}, {head:?}: held-out {a:?} (untrained {u:?})");
        assert!(a.loss < u.loss, "{loss:?}, {head:?}: {a:?} {u:?}");
    }
}

#[test]
fn a_saved_model_reloads_to_identical_outputs_and_bad_files_are_refused() {
    let dir = std::env::temp_dir().join(format!("drbench-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let device = Device::flex();
    let path = dir.join("ranker.bpk");
    let image: Vec<f32> = (0..ROWS * COLUMNS).map(|i| ((i * 7919) % 1000) as f32 / 1000.0).collect();
    // Either head; the file tells which by the parameters it holds.
    for head in [HeadKind::Dense, HeadKind::Sectors] {
        let model = Ranker::new(head, &device);
        DriftRanker::save(&model, &path).unwrap();
        let before = DriftRanker::new(&model).explain(&image);
        let loaded = DriftRanker::load(&path).unwrap();
        assert_eq!(loaded.head_kind(), head);
        assert_eq!(before, loaded.explain(&image));
    }
    // The same weights give the same file (burn's random parameter ids are
    // left out of it).
    let twin = |seed: u64, name: &str| {
        let path = dir.join(name);
        DriftRanker::save(&Ranker::seeded(HeadKind::Sectors, seed, &device), &path).unwrap();
        std::fs::read(path).unwrap()
    };
    let reference = twin(11, "a.bpk");
    assert_eq!(twin(11, "b.bpk"), reference);
    assert_ne!(twin(12, "b.bpk"), reference);
    // Whatever runs beside: burn's generator is one per process, and another
    // thread building networks meanwhile must not move a seeded init.
    let beside = std::thread::spawn(|| (0..40).for_each(|_| drop(Ranker::new(HeadKind::Dense, &Device::flex()))));
    for _ in 0..40 {
        assert!(twin(11, "b.bpk") == reference, "a seeded init moved by another thread's draws");
    }
    beside.join().unwrap();
    // The shipped model has the sector head, the training default.
    assert_eq!(DriftRanker::load_or_built_in(None).unwrap().head_kind(), HeadKind::Sectors);

    let missing = DriftRanker::load(&dir.join("nope.bpk")).unwrap_err();
    assert!(matches!(missing, ModelError::Missing { .. }) && missing.to_string().contains("nope.bpk"), "{missing}");
    let bytes = std::fs::read(&path).unwrap();
    let truncated = dir.join("truncated.bpk");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let e = DriftRanker::load(&truncated).unwrap_err();
    assert!(matches!(e, ModelError::Invalid { .. }) && e.to_string().contains("truncated.bpk"), "{e}");
    let garbage = dir.join("garbage.bpk");
    std::fs::write(&garbage, b"not a model at all").unwrap();
    assert!(matches!(DriftRanker::load(&garbage), Err(ModelError::Invalid { .. })));
    // Another network's weights.
    let other = dir.join("other.bpk");
    // (Drawn under the generator's lock, so as not to draw between another
    // test's seed and its init.)
    seeded_init(1, &device, || burn::nn::LinearConfig::new(3, 2).init(&device)).save_file(&other).unwrap();
    let e = DriftRanker::load(&other).unwrap_err();
    assert!(matches!(e, ModelError::Invalid { .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The sector head's rank is the sum of its pixels' contributions, which is
/// what its map shows, and a sector weighs the same as its mirror image.
#[test]
fn the_sector_head_is_a_sum_of_mirror_symmetric_contributions() {
    assert_eq!((0..COLUMNS / 8).filter(|&j| sector_class(j) == 0).count(), COLUMNS / 8 / SECTORS);
    for j in 0..COLUMNS / 8 {
        assert_eq!(sector_class(j), sector_class(COLUMNS / 8 - 1 - j), "deep column {j}");
    }
    // Image column 900 looks straight ahead: deep column 112, sector class 0.
    assert_eq!(sector_class(900 / 8), 0);

    let device = Device::flex();
    let head = seeded_init(3, &device, || SectorHead::new(8, &device));
    let (c, h, w) = (8, ROWS, COLUMNS / 8);
    let a: Vec<f32> = (0..c * h * w).map(|i| ((i * 2654435761usize) % 1000) as f32 / 500.0 - 1.0).collect();
    let activations = Tensor::<4>::from_data(TensorData::new(a.clone(), [1, c, h, w]), &device);
    let z = values(head.forward(activations.clone()))[0];
    let total: f32 = values(head.contributions(activations)).iter().sum();
    assert!((z - total).abs() < 1e-4 * (1.0 + z.abs()), "z {z}, sum of contributions {total}");
    // The activations mirrored along the width (deep column j -> w - 1 - j).
    let mirrored: Vec<f32> = a.chunks(w).flat_map(|row| row.iter().rev().copied()).collect();
    let mirrored = Tensor::<4>::from_data(TensorData::new(mirrored, [1, c, h, w]), &device);
    let zm = values(head.forward(mirrored))[0];
    assert!((z - zm).abs() < 1e-4 * (1.0 + z.abs()), "z {z}, mirrored {zm}");
}

/// `explain` on a sector-head network takes the head's own contributions
/// (no GradCAM): the same rank as `rank`, and a map within 0..1.
#[test]
fn a_sector_head_network_explains_its_own_rank() {
    let device = Device::flex();
    let model = Ranker::seeded(HeadKind::Sectors, 11, &device).valid();
    let image: Vec<f32> = (0..ROWS * COLUMNS).map(|i| ((i * 7919) % 1000) as f32 / 2000.0).collect();
    let ranker = DriftRanker::new(&model);
    let x = ranker.input(&[&image]);
    let e = explain(&model, x).remove(0);
    assert!((e.rank - ranker.rank(&[&image])[0]).abs() < 1e-5);
    assert_eq!(e.map.len(), ROWS * COLUMNS);
    assert!(e.map.iter().all(|v| (0.0..=1.0).contains(v)));
}
