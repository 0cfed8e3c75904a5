//! How the lidar-only traffic mask (`agents::moving_traffic`) agrees with
//! the simulator's classes: per class, the share of its pixels masked, over
//! a drive in the scene's lane at its desired speed (400 sweeps at most).
//!
//! cargo run --release -p agents --example traffic_mask -- scenes/traffic_*.yaml

use agents::moving_traffic::agreement_with_classes;
use sim::{Class, Scene};

fn main() {
    let paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        eprintln!("usage: traffic_mask SCENE.yaml...");
        std::process::exit(2);
    }
    println!("| scene | vehicle pixels masked | other pixels masked | masked pixels on vehicles | other classes masked (share of their pixels) |");
    println!("|---|---:|---:|---:|---|");
    for path in paths {
        let scene = Scene::load(std::path::Path::new(&path)).unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(1)
        });
        let tally = agreement_with_classes(&scene, 0, 400);
        let vehicle = tally[Class::Vehicle as usize];
        let others = Class::ALL.iter().filter(|c| **c != Class::Vehicle).map(|c| tally[*c as usize]);
        let (seen, masked) = others.fold((0, 0), |(s, m), (a, b)| (s + a, m + b));
        let share = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
        let per_class: Vec<String> = Class::ALL
            .iter()
            .filter(|c| **c != Class::Vehicle && tally[**c as usize].1 > 0)
            .map(|c| format!("{} {:.3}", c.name(), share(tally[*c as usize].1, tally[*c as usize].0)))
            .collect();
        println!(
            "| {} | {:.3} | {:.4} | {:.3} | {} |",
            scene.name,
            share(vehicle.1, vehicle.0),
            share(masked, seen),
            share(vehicle.1, vehicle.1 + masked),
            per_class.join(", ")
        );
    }
}
