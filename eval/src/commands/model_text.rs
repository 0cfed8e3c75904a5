//! A ranker's report (`ranker::RankerReport`) as `drbench train` and
//! `drbench explain` print it.

use std::fmt::Write;

use ranker::evaluation::by_place::{Interval, Rival, Shares, Versus};
use ranker::evaluation::ceiling::Accuracy;

use crate::commands::model::RankerReport;

/// A share, or a difference of shares (`signed`, marked `n.d.` when its
/// interval holds 0), with its interval.
fn interval(i: &Option<Interval>, signed: bool) -> String {
    match i {
        None => "-".into(),
        Some(i) if signed => {
            let nd = if i.excludes_zero() { "" } else { " n.d." };
            format!("{:+.3} [{:+.3}, {:+.3}]{nd}", i.value, i.ci95.0, i.ci95.1)
        }
        Some(i) => format!("{:.3} [{:.3}, {:.3}]", i.value, i.ci95.0, i.ci95.1),
    }
}

fn shares(s: &Shares, signed: bool) -> String {
    format!("pairs {}, triplets {}", interval(&s.pairs, signed), interval(&s.triplets, signed))
}

fn ceiling(c: &Option<Accuracy>) -> String {
    let show = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.3}"));
    c.as_ref().map_or("-".into(), |c| format!("pairs {}, triplets {}", show(c.pairs), show(c.triplets)))
}

/// The rule with the highest share of pairs, chosen after the fact.
fn best_rule(v: &Versus) -> Option<&Rival> {
    v.rivals.iter().filter(|r| r.rule && r.shares.pairs.is_some()).max_by(|a, b| {
        a.shares.pairs.map(|i| i.value).unwrap_or(0.0).total_cmp(&b.shares.pairs.map(|i| i.value).unwrap_or(0.0))
    })
}

/// The report as lines of text. The first block is the figures training
/// selects by (triplets whose neighbours' labels are the minimum gap apart);
/// the second scores the model, the ceiling and the rules on the same items
/// (every pair and triplet of each station), with 95% intervals.
pub fn report(what: &str, r: &RankerReport) -> String {
    let mut t = String::new();
    let o = &r.overall;
    let _ = writeln!(
        t,
        "{what}: triplet accuracy {:.3} on {} triplets (labels the minimum gap apart), pair accuracy {:.3} on {} pairs",
        o.accuracy, o.triplets, o.pair_accuracy, o.pairs
    );
    for s in &r.scenes {
        let _ = writeln!(
            t,
            "  {:<36} triplets {:.3} ({}), pairs {:.3} ({})",
            s.scene, s.accuracy, s.triplets, s.pair_accuracy, s.pairs
        );
    }
    let shares_of_classes: Vec<String> = r
        .classes
        .iter()
        .map(|c| format!("{} {:.0}% (of returns {:.0}%)", c.class, 100.0 * c.features, 100.0 * c.returns))
        .collect();
    let _ = writeln!(t, "  features by class: {}", shares_of_classes.join(", "));
    let lifts: Vec<String> = r
        .classes
        .iter()
        .filter_map(|c| Some(format!("{} {:.2} [{:.2}, {:.2}]", c.class, c.lift?, c.lift_ci95?.0, c.lift_ci95?.1)))
        .collect();
    if !lifts.is_empty() {
        let _ =
            writeln!(t, "  off the ground, chosen share / returned share (95% over stations): {}", lifts.join(", "));
    }
    let d = &r.deletion;
    let _ = writeln!(
        t,
        "  deletion test on {} images, mean change of z: chosen pixels {:+.4}, as many random {:+.4} (chosen lower in {:.0}%), chosen half {:+.4}, other half {:+.4}",
        d.images, d.chosen, d.random, 100.0 * d.chosen_below_random, d.chosen_half, d.other_half
    );
    let Some(v) = &r.versus else { return t };
    let _ = writeln!(
        t,
        "on every pair and triplet of each station (95% intervals over stretches of {} stations, within each scene):",
        v.block_stations
    );
    let _ = writeln!(t, "  model   {}; ceiling {}", shares(&v.model, false), ceiling(&r.ceiling));
    for rival in &v.rivals {
        let _ = writeln!(
            t,
            "  {:<7} {}; model - {0}: {}",
            rival.name,
            shares(&rival.shares, false),
            shares(&rival.model_minus_it, true)
        );
    }
    for s in &r.scenes {
        let Some(v) = &s.versus else { continue };
        let against = |r: &Rival| format!("model - {}: {}", r.name, shares(&r.model_minus_it, true));
        let best = best_rule(v).map_or(String::new(), |b| format!("; best rule {}: {}", b.name, against(b)));
        let models: String = v.rivals.iter().filter(|r| !r.rule).map(|r| format!("; {}", against(r))).collect();
        let _ = writeln!(
            t,
            "  {:<36} model {}; ceiling {}{best}{models}",
            s.scene,
            shares(&v.model, false),
            ceiling(&s.ceiling)
        );
    }
    t
}

/// An offset ranker's accuracy and choices on a dataset, as `drbench train
/// --head offsets` prints them.
pub fn choices(what: &str, e: &ranker::training::Evaluation, c: &ranker::evaluation::choice::ChoiceReport) -> String {
    let share: Vec<String> = ranker::OFFSET_CANDIDATES_M
        .iter()
        .zip(&c.chosen_share)
        .map(|(o, s)| format!("{o:+.1} m {:.0}%", 100.0 * s))
        .collect();
    format!(
        "{what}: pair accuracy {:.3} ({} pairs), triplet accuracy {:.3} ({} triplets)\n\
         {what}: drift over the stretch ahead, mean of {} images: chosen {:.4}, centre {:.4}, best single offset ({:+.1} m) {:.4}, each station's best {:.4}; {:.0}% of the headroom over the centre\n\
         {what}: chosen {}\n",
        e.pair_accuracy,
        e.pairs,
        e.accuracy,
        e.triplets,
        c.images,
        c.chosen,
        c.centre,
        c.best_fixed_offset_m,
        c.best_fixed,
        c.oracle,
        100.0 * c.headroom_share,
        share.join(", ")
    )
}
