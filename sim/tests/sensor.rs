//! The VLP-16 model against geometry whose answer is known.

use std::path::Path;

use sim::ground::Ground;
use sim::lidar::SweepInput;
use sim::shapes::{Class, Primitive, Shape};
use sim::{Control, Lidar, LidarConfig, Pose3, Scene, World};

fn noiseless() -> LidarConfig {
    LidarConfig::default().ideal()
}

fn scene(yaml: &str) -> Scene {
    Scene::from_yaml(yaml, Path::new("test.yaml")).unwrap_or_else(|e| panic!("{e}"))
}

/// A sweep over the flat plane z = 0, whose answers are exact.
fn sweep(lidar: &Lidar, statics: &[Primitive], road: &sim::Road, path: &[Pose3], frame: u64) -> sim::Scan {
    let ground = Ground::flat();
    lidar.sweep(&SweepInput {
        statics,
        traffic: &[],
        road,
        ground: &ground,
        ego_path: path,
        t0: 0.0,
        frame,
        seeds: [1, 2],
    })
}

fn straight_road() -> sim::Road {
    sim::Road::new(vec![sim::road::Piece::Straight { length: 200.0 }], 14.0, 4, 0.15, 3.0)
}

#[test]
fn box_ahead_gives_exact_ranges_rows_and_columns() {
    let cfg = noiseless();
    let lidar = Lidar::new(cfg);
    // A wall 2 m thick, its face at x = 10, 6 m wide, 0..20 m high.
    let statics = [Primitive {
        shape: Shape::Cuboid {
            center: glam::Vec3::new(11.0, 0.0, 10.0),
            half: glam::Vec3::new(1.0, 3.0, 10.0),
            yaw: 0.0,
        },
        class: Class::Wall,
    }];
    let still = [Pose3::default(), Pose3::default()];
    let scan = sweep(&lidar, &statics, &straight_road(), &still, 1);
    let mut hits = 0;
    for ring in 0..16 {
        let e = cfg.elevation(ring);
        assert!((e.to_degrees() - (15.0 - 2.0 * ring as f64)).abs() < 1e-9);
        for col in 0..1800 {
            let a = cfg.azimuth(col);
            let i = scan.index(ring, col);
            let y_at_face = 10.0 * a.tan();
            let dir_x = e.cos() * a.cos();
            let z_at_face = 1.75 + 10.0 * e.tan() / a.cos();
            let expect_wall = dir_x > 0.0 && y_at_face.abs() < 3.0 && z_at_face > 0.0;
            if expect_wall {
                hits += 1;
                assert_eq!(scan.class[i], Class::Wall, "ring {ring} col {col}");
                let r = 10.0 / dir_x;
                assert!((scan.range[i] as f64 - r).abs() < 1e-3, "ring {ring} col {col}: {} vs {r}", scan.range[i]);
                let p = scan.points[i];
                assert!((p[0] as f64 - 10.0).abs() < 1e-3 && (p[1] as f64 - y_at_face).abs() < 1e-3);
                assert_eq!(cfg.column_of((p[1] as f64).atan2(p[0] as f64)), col);
            } else {
                assert_ne!(scan.class[i], Class::Wall, "ring {ring} col {col}");
            }
            // Behind the sensor the beams below level meet the plane z = 0.
            if dir_x < -0.5 && e < -0.05 {
                assert_eq!(scan.class[i], Class::Ground, "ring {ring} col {col}");
                let r = 1.75 / (-e).sin();
                assert!((scan.range[i] as f64 - r).abs() < 1e-3, "ring {ring} col {col}: {} vs {r}", scan.range[i]);
            }
        }
    }
    // The wall spans atan(3/10) either side of ahead, about 167 columns; the
    // three lowest beams (-11, -13, -15 deg) meet the ground before it.
    assert!(hits > 13 * 160 && hits < 13 * 170, "{hits} wall returns");
    // Column 900 looks straight ahead, columns below it to the left.
    assert!(cfg.azimuth(900).abs() < 0.002 && cfg.azimuth(899) > 0.0 && cfg.azimuth(900) < 0.0);
}

#[test]
fn pole_returns_lie_on_its_surface_within_the_noise() {
    let s = scene("seed: 5\nroad: { pieces: [ { straight: 100 } ] }\nego: { run_length: 50 }\nobjects:\n  - pole: { radius: 0.15 }\n    at: { s: 15, d: 5 }\n");
    let world = World::new(&s, 0);
    let scan = world.initial_scan();
    let sigma = s.lidar.range_noise_sigma;
    let (px, py) = s.road.to_xy(15.0, 5.0);
    let mut n = 0;
    for i in (0..scan.range.len()).filter(|&i| scan.class[i] == Class::Pole) {
        let w = scan.world_point(i);
        let off = (w[0] - px).hypot(w[1] - py) - 0.15;
        // The range error projects onto the radius by at most 1.
        assert!(off.abs() < 5.0 * sigma, "point {i} is {off} m off the pole's surface");
        n += 1;
    }
    assert!(n > 50, "only {n} pole returns");
}

#[test]
fn canopies_vary_between_scans_while_solid_returns_repeat() {
    // Rays, not beams: the foliage model alone, without mixed pixels.
    let s = scene(
        "seed: 5\nroad: { pieces: [ { straight: 100 } ] }\nego: { run_length: 50 }\nsensor: { beam_divergence: 0 }\nobjects:\n  - tree: { foliage_density: 0.6 }\n    at: { s: 14, d: 7 }\n  - pole: {}\n    at: { s: 12, d: -8 }\n",
    );
    let world = World::new(&s, 0);
    let p = world.ego_body();
    let a = world.sweep(&[p, p], 0.0, 1);
    let b = world.sweep(&[p, p], 0.1, 2);
    let sigma = s.lidar.range_noise_sigma;
    let (mut canopy, mut solid) = (Vec::new(), Vec::new());
    for i in 0..a.range.len() {
        if a.class[i] == b.class[i] && a.has_return(i) && b.has_return(i) {
            let diff = (a.range[i] - b.range[i]).abs() as f64;
            match a.class[i] {
                Class::Canopy => canopy.push(diff),
                Class::Pole | Class::Trunk => solid.push(diff),
                _ => {}
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(canopy.len() > 30 && solid.len() > 30, "{} canopy, {} solid", canopy.len(), solid.len());
    assert!(
        solid.iter().all(|&d| d < 6.0 * sigma),
        "solid returns moved by up to {:?}",
        solid.iter().cloned().fold(0.0, f64::max)
    );
    assert!(mean(&canopy) > 10.0 * sigma, "canopy returns only changed by {} m on average", mean(&canopy));
    // Some rays pass through the canopy in one scan and stop in it in the other.
    let switched =
        (0..a.range.len()).filter(|&i| (a.class[i] == Class::Canopy) != (b.class[i] == Class::Canopy)).count();
    assert!(switched > 10, "{switched}");
}

#[test]
fn motion_during_the_sweep_bends_a_wall_as_predicted() {
    let cfg = noiseless();
    let lidar = Lidar::new(cfg);
    // A wide wall across the road 20 m ahead, face at x = 20.
    let statics = [Primitive {
        shape: Shape::Cuboid {
            center: glam::Vec3::new(20.5, 0.0, 5.0),
            half: glam::Vec3::new(0.5, 30.0, 5.0),
            yaw: 0.0,
        },
        class: Class::Wall,
    }];
    let v = 10.0; // m/s, forward
    let path = [Pose3::default(), Pose3 { x: v * cfg.period, ..Pose3::default() }];
    let scan = sweep(&lidar, &statics, &straight_road(), &path, 1);
    let ring = 8; // -1 deg
    let mut slope_samples = Vec::new();
    for col in 700..1100 {
        let i = scan.index(ring, col);
        assert_eq!(scan.class[i], Class::Wall);
        // In the sensor frame at firing time the face is nearer by v t ...
        let t = scan.column_time[col] as f64;
        let x = scan.points[i][0] as f64;
        assert!((x - (20.0 - v * t)).abs() < 2e-3, "col {col}: x {x}, predicted {}", 20.0 - v * t);
        // ... and through the ground-truth pose it is back on the face.
        assert!((scan.world_point(i)[0] - 20.0).abs() < 2e-3);
        slope_samples.push((t, x));
    }
    // Seen in one frame the wall is sheared: x falls with firing time at -v.
    let n = slope_samples.len() as f64;
    let (mt, mx) = slope_samples.iter().fold((0.0, 0.0), |a, s| (a.0 + s.0 / n, a.1 + s.1 / n));
    let slope = slope_samples.iter().map(|s| (s.0 - mt) * (s.1 - mx)).sum::<f64>()
        / slope_samples.iter().map(|s| (s.0 - mt).powi(2)).sum::<f64>();
    assert!((slope + v).abs() < 0.05 * v, "slope {slope}");
}

#[test]
fn a_sweep_is_the_same_on_one_thread_and_on_two() {
    let s =
        Scene::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/traffic_occluded_side.yaml"))).unwrap();
    let mut world = World::new(&s, 3);
    for _ in 0..20 {
        world.step(Control { accel: 1.0, steer: 0.0 });
    }
    let p = world.ego_body();
    let q = Pose3 { x: p.x + 0.3, ..p };
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| world.sweep(&[p, q], 2.0, 21));
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| world.sweep(&[p, q], 2.0, 21));
    assert_eq!(one, two);
    assert!(one.class.contains(&Class::Vehicle), "traffic should be in view");
    // Another frame draws other noise.
    let other = world.sweep(&[p, q], 2.0, 22);
    assert_ne!(one.range, other.range);
}

#[test]
fn dropouts_and_noise_follow_the_configured_rates() {
    let s = scene("seed: 9\nroad: { pieces: [ { straight: 100 } ] }\nego: { run_length: 50 }\nsensor: { dropout_probability: 0.1, beam_divergence: 0, detection_range: 1e6 }\n");
    let world = World::new(&s, 0);
    let scan = world.initial_scan();
    let ground: Vec<usize> = (0..scan.range.len()).filter(|&i| scan.ring_of(i) >= 9).collect();
    let lost = ground.iter().filter(|&&i| !scan.has_return(i)).count() as f64 / ground.len() as f64;
    assert!((lost - 0.1).abs() < 0.02, "dropout rate {lost}");
    // Ground returns: range error against the ray's exact intersection
    // with the ground.
    let cfg = s.lidar;
    let errs: Vec<f64> = ground
        .iter()
        .filter(|&&i| scan.class[i] == Class::Ground)
        .map(|&i| {
            let (e, a) = (cfg.elevation(scan.ring_of(i)), cfg.azimuth(scan.column_of(i)));
            let pose = scan.column_pose[scan.column_of(i)];
            let o = pose.to_world([0.0; 3]);
            let tip = pose.to_world([e.cos() * a.cos(), e.cos() * a.sin(), e.sin()]);
            let v = |k: usize| (tip[k] - o[k]) as f32;
            let origin = glam::Vec3::new(o[0] as f32, o[1] as f32, o[2] as f32);
            let t = world.ground.cast(origin, glam::Vec3::new(v(0), v(1), v(2)), 200.0).unwrap();
            scan.range[i] as f64 - t as f64
        })
        .collect();
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    assert!((rms - cfg.range_noise_sigma).abs() < 0.15 * cfg.range_noise_sigma, "rms {rms}");
}

#[test]
fn the_nearest_canopies_stop_a_ray_whatever_their_order() {
    let lidar = Lidar::new(noiseless());
    // Twelve dense crowns in a line ahead at 5, 10, ... 60 m, listed
    // farthest first: more than a ray keeps, so the far ones must give way.
    let statics: Vec<Primitive> = (1..=12)
        .rev()
        .map(|k| Primitive {
            shape: Shape::Canopy { center: glam::Vec3::new(5.0 * k as f32, 0.0, 1.75), radius: 1.0, density: 1000.0 },
            class: Class::Canopy,
        })
        .collect();
    let still = [Pose3::default(), Pose3::default()];
    let scan = sweep(&lidar, &statics, &straight_road(), &still, 1);
    let i = scan.index(7, 900); // +1 deg, straight ahead
    assert_eq!(scan.class[i], Class::Canopy);
    assert!((scan.range[i] - 4.0).abs() < 0.05, "stopped at {} m, not in the nearest crown", scan.range[i]);
}

#[test]
fn low_tree_crowns_occlude_the_level_beams_poles_do_not() {
    // A tree whose crown hangs down to 1.2 m, and a pole, both 6 m to the left.
    let s = scene(
        "seed: 5\nroad: { pieces: [ { straight: 100 } ] }\nego: { run_length: 50 }\nobjects:\n  - tree: { trunk_height: 1.2, trunk_height_jitter: 0, radius_jitter: 0, foliage_density: 50 }\n    at: { s: 25, d: 8 }\n  - pole: {}\n    at: { s: 45, d: 8 }\n",
    );
    let world = World::new(&s, 0);
    let scan = world.initial_scan();
    let (ex, ey) = (world.ego.state.pose.x, world.ego.state.pose.y);
    let level_hits = |s_obj: f64, class: Class| {
        let (x, y) = s.road.to_xy(s_obj, 8.0);
        let column = s.lidar.column_of((y - ey).atan2(x - ex));
        // The beams at -1 and +1 deg, a few columns either side of the object.
        (column - 3..=column + 3)
            .flat_map(|c| [7, 8].map(|r| scan.index(r, c)))
            .filter(|&i| scan.class[i] == class)
            .count()
    };
    assert!(level_hits(25.0, Class::Canopy) > 5, "the low crown should stop the level beams");
    assert_eq!(level_hits(25.0, Class::Trunk), 0, "the trunk is hidden in the crown at beam height");
    assert!(level_hits(45.0, Class::Pole) >= 2, "a pole is seen by the level beams");
}

#[test]
fn a_hedge_returns_from_inside_its_foliage_and_lets_some_beams_through() {
    // Rays, not beams: the foliage model alone, without mixed pixels.
    let s = scene(
        "seed: 5\nroad: { pieces: [ { straight: 100 } ] }\nego: { run_length: 50 }\nsensor: { beam_divergence: 0 }\nobjects:\n  - hedge: { length: 30, height: 1.2, depth: 0.8 }\n    at: { s: 0, d: -5 }\n  - wall: { length: 30, height: 3 }\n    at: { s: 0, d: -9 }\n",
    );
    let world = World::new(&s, 0);
    let scan = world.initial_scan();
    let (mut inside, mut through) = (0, 0);
    for i in 0..scan.range.len() {
        let w = scan.world_point(i);
        let (_, d) = s.road.to_frenet(w[0], w[1]);
        match scan.class[i] {
            // Returns within the hedge's depth (5 to 5.8 m from the centreline), below its top.
            Class::Hedge => {
                assert!((-5.85..=-4.95).contains(&d) && w[2] <= 1.25, "hedge return at d {d}, z {}", w[2]);
                inside += 1;
            }
            // The wall behind it, seen through the foliage below the hedge's top.
            Class::Wall if w[2] < 1.1 => through += 1,
            _ => {}
        }
    }
    assert!(inside > 200 && through > 10, "{inside} hedge returns, {through} through it");
}

/// Returns of the beam at -1 deg straight ahead (columns 800..1000) off a
/// row of poles at x = 10 m in front of a wall, sorted by where they lie:
/// (on a pole, on the wall, in between).
fn poles_before_a_wall(wall_face: f32, beam_divergence: f64) -> (usize, usize, usize) {
    let lidar = Lidar::new(LidarConfig { beam_divergence, ..noiseless() });
    let ys = [-3.0f32, -1.7, -0.4, 0.9, 2.2];
    let mut statics: Vec<Primitive> = ys
        .iter()
        .map(|&y| Primitive {
            shape: Shape::Cylinder { base: glam::Vec3::new(10.0, y, 0.0), radius: 0.15, height: 6.0, lean: [0.0; 2] },
            class: Class::Pole,
        })
        .collect();
    statics.push(Primitive {
        shape: Shape::Cuboid {
            center: glam::Vec3::new(wall_face + 1.0, 0.0, 5.0),
            half: glam::Vec3::new(1.0, 8.0, 5.0),
            yaw: 0.0,
        },
        class: Class::Wall,
    });
    let still = [Pose3::default(), Pose3::default()];
    let scan = sweep(&lidar, &statics, &straight_road(), &still, 1);
    let (mut pole, mut wall, mut between) = (0, 0, 0);
    for i in (800..1000).map(|c| scan.index(8, c)).filter(|&i| scan.has_return(i)) {
        let [x, y, _] = scan.points[i];
        let to_axis = ys.iter().map(|&py| (x - 10.0).hypot(y - py)).fold(f32::INFINITY, f32::min);
        if (to_axis - 0.15).abs() < 0.01 {
            pole += 1;
        } else if (x - wall_face).abs() < 0.01 {
            wall += 1;
        } else {
            between += 1;
        }
    }
    (pole, wall, between)
}

#[test]
fn a_beam_across_a_silhouette_returns_a_mixed_pixel_when_the_echoes_merge() {
    // 0.45 m behind the poles: the two echoes merge into one between them.
    let (pole, wall, between) = poles_before_a_wall(10.6, 3e-3);
    assert!(pole > 20 && wall > 20, "{pole} pole, {wall} wall returns");
    assert!(between >= 3, "only {between} mixed pixels at 10 silhouettes");
    // 3 m behind, the echoes stay apart and the stronger is reported: no point in between.
    let (pole, wall, between) = poles_before_a_wall(13.0, 3e-3);
    assert!(pole > 20 && wall > 20 && between == 0, "{pole} pole, {wall} wall, {between} between");
    // Rays have no footprint to share.
    assert_eq!(poles_before_a_wall(10.6, 0.0).2, 0);
}

#[test]
fn ground_returns_thin_out_with_range() {
    // The default sensor on a bare road (asphalt, then concrete sidewalks):
    // the lower a ring, the nearer and the steeper it meets the ground, so
    // the more of its rays return.
    let s = scene("seed: 9\nroad: { pieces: [ { straight: 200 } ] }\nego: { start_s: 60, run_length: 50 }\n");
    let world = World::new(&s, 0);
    let scan = world.initial_scan();
    let fraction = |ring: usize| (0..1800).filter(|&c| scan.has_return(scan.index(ring, c))).count() as f64 / 1800.0;
    // Rings 8 (-1 deg, the ground 100 m out) to 15 (-15 deg, 6.5 m).
    let rate: Vec<f64> = (8..16).map(fraction).collect();
    assert!(rate.windows(2).all(|w| w[0] <= w[1] + 0.02), "{rate:?}");
    assert!(rate[0] < 0.05 && rate[7] > 0.9, "{rate:?}");
}

/// Every ray of a moving, turning, rolling sensor among hundreds of boxes
/// (long ones seen along their length among them) and poles returns
/// exactly the nearest surface of all of them and the ground: the sweep's
/// culling (columns' bins, rings' slopes, nearest first with an early
/// stop) leaves out nothing that a ray meets.
#[test]
fn every_ray_meets_the_nearest_surface_of_all_primitives() {
    let cfg = noiseless();
    let lidar = Lidar::new(cfg);
    let mut rng = util::KeyedRng::new(&[44, 7]);
    let statics: Vec<Primitive> = (0..400)
        .map(|i| {
            let (x, y) = (rng.range(-60.0, 60.0) as f32, rng.range(-30.0, 30.0) as f32);
            let shape = if i % 3 == 0 {
                Shape::Cylinder {
                    base: glam::Vec3::new(x, y, 0.0),
                    radius: rng.range(0.05, 0.6) as f32,
                    height: rng.range(0.5, 9.0) as f32,
                    lean: [rng.range(-0.08, 0.08) as f32, rng.range(-0.08, 0.08) as f32],
                }
            } else {
                let half = glam::Vec3::new(
                    rng.range(0.05, 12.0) as f32,
                    rng.range(0.05, 1.5) as f32,
                    rng.range(0.2, 6.0) as f32,
                );
                let z = half.z + rng.range(0.0, 3.0) as f32;
                Shape::Cuboid { center: glam::Vec3::new(x, y, z), half, yaw: rng.range(-3.2, 3.2) as f32 }
            };
            Primitive { shape, class: if i % 3 == 0 { Class::Pole } else { Class::Building } }
        })
        .filter(|p| p.shape.cast(glam::Vec3::new(0.0, 0.0, 1.0), glam::Vec3::Z, 10.0).is_none())
        .collect();
    // 1.5 m in the sweep while turning 0.1 rad, rolling and pitching.
    let path = [
        Pose3 { roll: 0.02, pitch: -0.03, ..Pose3::default() },
        Pose3 { x: 0.8, y: 0.1, roll: -0.01, pitch: 0.0, yaw: 0.05, ..Pose3::default() },
        Pose3 { x: 1.5, y: 0.3, roll: 0.03, pitch: 0.02, yaw: 0.1, ..Pose3::default() },
    ];
    let scan = sweep(&lidar, &statics, &straight_road(), &path, 1);
    let ground = Ground::flat();
    let t_max = cfg.max_range as f32 * 1.2;
    let (mut returns, mut solids) = (0, 0);
    for col in 0..cfg.columns {
        let pose = scan.column_pose[col];
        let rot = pose.rotation().map(|row| glam::Vec3::new(row[0] as f32, row[1] as f32, row[2] as f32));
        let o = glam::Vec3::new(pose.x as f32, pose.y as f32, pose.z as f32);
        let a = cfg.azimuth(col) as f32;
        for ring in 0..cfg.rings {
            let e = cfg.elevation(ring) as f32;
            let d = glam::Vec3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin());
            let dir = glam::Vec3::new(rot[0].dot(d), rot[1].dot(d), rot[2].dot(d));
            // All of them, in order: the first of equally near surfaces is seen.
            let mut nearest = (t_max, Class::None);
            for p in &statics {
                if let Some(sim::shapes::RayHit::Solid(t)) = p.shape.cast(o, dir, nearest.0) {
                    nearest = (t, p.class);
                }
            }
            if let Some(t) = ground.cast(o, dir, nearest.0) {
                nearest = (t, Class::Ground);
            }
            let i = scan.index(ring, col);
            if (cfg.min_range..=cfg.max_range).contains(&(nearest.0 as f64)) && nearest.1 != Class::None {
                assert_eq!((scan.range[i], scan.class[i]), nearest, "ring {ring} col {col}");
                returns += 1;
                solids += (nearest.1 != Class::Ground) as usize;
            } else {
                assert_eq!(scan.range[i], 0.0, "ring {ring} col {col}: {nearest:?}");
            }
        }
    }
    assert!(solids > 5_000 && returns > 15_000, "{solids} solid returns of {returns}");
}
