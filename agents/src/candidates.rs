//! What `view-ranker` and `offset-ranker` share: choosing among candidate
//! offsets by their predicted scores, with hysteresis, and showing the
//! scores.

use std::time::Instant;

use crate::Telemetry;

/// The candidate to drive to: the best of `scores` (the first of equals),
/// unless the one `held` is within `margin` of it (hysteresis: no weaving
/// on the scores' noise).
pub fn held_or_best(held: Option<usize>, scores: &[f32], margin: f32) -> Option<usize> {
    let best = (0..scores.len()).max_by(|&a, &b| scores[a].total_cmp(&scores[b]).then(b.cmp(&a)));
    match (held, best) {
        (Some(held), Some(best)) if scores[best] <= scores[held] + margin => Some(held),
        (_, best) => best,
    }
}

/// A choice's telemetry: each candidate's score as
/// `{prefix}_score_{offset:+.2}` (NaN before its first), the target as
/// `{prefix}_target_m`, and the perception's time since `started`.
pub fn choice_telemetry(
    prefix: &str,
    candidates_m: &[f64],
    scores: &[Option<f32>],
    y_feat: f64,
    started: Instant,
) -> Telemetry {
    let mut scalars: Vec<(std::borrow::Cow<'static, str>, f64)> = candidates_m
        .iter()
        .zip(scores)
        .map(|(c, z)| (format!("{prefix}_score_{c:+.2}").into(), z.map_or(f64::NAN, f64::from)))
        .collect();
    scalars.push((format!("{prefix}_target_m").into(), y_feat));
    let perception_ms = started.elapsed().as_secs_f64() * 1e3;
    Telemetry { scalars, timings: vec![("perception_ms", perception_ms)], ..Telemetry::default() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_held_candidate_stays_within_the_margin() {
        let scores = [0.0, 1.0, 0.6, 1.0];
        // The first of equals, with nothing held.
        assert_eq!(held_or_best(None, &scores, 0.5), Some(1));
        assert_eq!(held_or_best(Some(2), &scores, 0.5), Some(2));
        assert_eq!(held_or_best(Some(2), &scores, 0.3), Some(1));
        assert_eq!(held_or_best(Some(0), &[], 0.3), None);
    }
}
