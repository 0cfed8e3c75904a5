//! A dataset made in shards, for labels of more seeds than one machine
//! drives in a night: `drbench dataset --shard K/N` makes every N-th drive
//! of the one run, and the N shards merge into the one run's dataset (its
//! images, classes and samples the same bytes; the manifest's command says
//! how it was made).
//!
//! A run's drives are numbered seed by seed, then scene by scene, then
//! offset by offset (`drive_number`), so every shard gets its share of every
//! scene and seed; shard K takes the drives whose number is K - 1 modulo N.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::{Dataset, DatasetError, Manifest, Sample, MANIFEST};

/// Which part of a run a shard is, and what the whole run is: what the
/// merge needs to tell that the shards are of one run and that none is
/// missing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 1 to `count`.
    pub index: usize,
    /// Shards of the run.
    pub count: usize,
    /// The run's scenes in its order, each with the FNV-1a hash of its file.
    pub scenes: Vec<(String, String)>,
    /// The run's seeds, in order.
    pub seeds: Vec<u64>,
    /// The build that drove it: the shards of one run are of one build.
    pub drbench_version: String,
}

/// The number of a drive in its run: seed by seed, then scene by scene,
/// then offset by offset (each a position in the run's lists).
pub fn drive_number(seed: usize, scene: usize, offset: usize, scenes: usize, offsets: usize) -> usize {
    (seed * scenes + scene) * offsets + offset
}

/// Where a drive's images stand in the run's dataset: scene by scene, then
/// offset by offset, then seed by seed (each a position in the run's lists).
pub fn place(seed: usize, scene: usize, offset: usize, offsets: usize, seeds: usize) -> usize {
    (scene * offsets + offset) * seeds + seed
}

impl Shard {
    /// Whether drive `number` of the run is this shard's.
    pub fn takes(&self, number: usize) -> bool {
        number % self.count == self.index - 1
    }

    /// The positions (seed, scene, offset) in the run's lists of `sample`'s
    /// drive, if the sample is of the run.
    fn drive_of(&self, sample: &Sample, offsets_m: &[f64]) -> Option<(usize, usize, usize)> {
        let scene = self.scenes.iter().position(|s| s.0 == sample.scene)?;
        let offset = offsets_m.iter().position(|&o| o == sample.offset_m)?;
        let seed = self.seeds.iter().position(|&s| s == sample.seed)?;
        Some((seed, scene, offset))
    }

    /// Whether `sample`'s drive is of the run and this shard's.
    fn holds(&self, sample: &Sample, offsets_m: &[f64]) -> bool {
        let number = |(seed, scene, offset)| drive_number(seed, scene, offset, self.scenes.len(), offsets_m.len());
        self.drive_of(sample, offsets_m).is_some_and(|d| self.takes(number(d)))
    }
}

/// The run the shards `parts` are of, as one run would have written it:
/// every shard of the run exactly once, of the same scene files, seeds and
/// settings; the samples in the run's order (scene, offset, seed, station).
pub(super) fn merge_shards(parts: Vec<(PathBuf, Dataset)>, command: &str) -> Result<Dataset, DatasetError> {
    let invalid = |dir: &PathBuf, reason: String| DatasetError::Invalid { path: dir.join(MANIFEST), reason };
    let (first_dir, first) = (&parts[0].0, &parts[0].1);
    let run = first.manifest.shard.clone().ok_or_else(|| invalid(first_dir, "is not a shard".into()))?;
    let mut seen: Vec<Option<&PathBuf>> = vec![None; run.count];
    for (dir, part) in &parts {
        let Some(shard) = &part.manifest.shard else {
            return Err(invalid(dir, format!("is not a shard, {} is: merge shards with shards", first_dir.display())));
        };
        let (ours, theirs) = (Shard { index: 1, ..shard.clone() }, Shard { index: 1, ..run.clone() });
        if ours != theirs {
            return Err(invalid(
                dir,
                format!(
                    "is a shard of another run than {}'s (shard count, scene files, seeds or drbench build differ)",
                    first_dir.display()
                ),
            ));
        }
        if let Some(other) = seen[shard.index - 1].replace(dir) {
            return Err(invalid(dir, format!("is shard {}/{}, as {} is", shard.index, shard.count, other.display())));
        }
        let offsets = &part.manifest.offsets_m;
        if let Some(s) = part.manifest.samples.iter().find(|s| !shard.holds(s, offsets)) {
            return Err(invalid(
                dir,
                format!(
                    "holds a drive that is not shard {}'s (scene {}, offset {}, seed {})",
                    shard.index, s.scene, s.offset_m, s.seed
                ),
            ));
        }
    }
    let missing: Vec<String> =
        seen.iter().enumerate().filter(|s| s.1.is_none()).map(|(k, _)| format!("{}/{}", k + 1, run.count)).collect();
    if !missing.is_empty() {
        return Err(invalid(first_dir, format!("the run's shards {} are missing", missing.join(", "))));
    }
    // Every image with its drive and station, into the run's order.
    let offsets = first.manifest.offsets_m.clone();
    let mut order: Vec<(usize, u32, usize, usize)> = Vec::new();
    for (p, (_, part)) in parts.iter().enumerate() {
        for (i, s) in part.manifest.samples.iter().enumerate() {
            let (seed, scene, offset) = run.drive_of(s, &offsets).expect("checked above");
            order.push((place(seed, scene, offset, offsets.len(), run.seeds.len()), s.station, p, i));
        }
    }
    order.sort_unstable();
    let dropped = parts.iter().map(|(_, d)| d.manifest.near_traffic_dropped).sum::<Option<usize>>();
    let commands: Vec<String> =
        parts.iter().map(|(dir, d)| format!("{}: {}", dir.display(), d.manifest.command)).collect();
    let mut merged = Dataset::new(Manifest {
        shard: None,
        near_traffic_dropped: dropped,
        command: format!("{command} (merging the shards {})", commands.join("; ")),
        ..first.manifest.clone()
    });
    merged.manifest.samples.clear();
    const PIXELS: usize = super::PIXELS;
    for &(_, _, p, i) in &order {
        let part = &parts[p].1;
        merged.manifest.samples.push(part.manifest.samples[i].clone());
        merged.images.extend_from_slice(&part.images[i * PIXELS..(i + 1) * PIXELS]);
        merged.classes.extend_from_slice(&part.classes[i * PIXELS..(i + 1) * PIXELS]);
    }
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_drive_is_one_shards() {
        let shards: Vec<Shard> = (1..=3)
            .map(|index| Shard {
                index,
                count: 3,
                scenes: Vec::new(),
                seeds: Vec::new(),
                drbench_version: String::new(),
            })
            .collect();
        for d in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.takes(d)).count(), 1);
        }
    }
}
