//! The headroom figure: per scene with an oracle, each agent's APE gain over
//! the first baseline (m), the oracle's bar the headroom, so that an agent's
//! share of it reads as the ratio of two bars.

use std::path::Path;

use plotters::prelude::*;

use super::{agent_color, draw_err};
use crate::measure::summary::Summary;

/// Whether `summary` has an oracle to draw a headroom of.
pub fn has_headroom(summary: &Summary) -> bool {
    summary.comparisons.iter().any(|c| c.headroom.is_some())
}

/// One panel per scene with an oracle: a bar per agent of (baseline's mean
/// APE - the agent's), the baseline left out; a scene whose oracle is not
/// distinguishably lower says so in its caption.
pub fn draw(summary: &Summary, path: &Path) -> anyhow::Result<()> {
    let base = summary.options.baselines.first().cloned().unwrap_or_default();
    let scenes: Vec<_> = summary.comparisons.iter().filter(|c| c.headroom.is_some()).collect();
    let columns = 5.min(scenes.len()).max(1);
    let rows = scenes.len().div_ceil(columns);
    let root = BitMapBackend::new(path, (300 * columns as u32, 260 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    for (panel, c) in root.split_evenly((rows, columns)).iter().zip(&scenes) {
        let Some(base_ape) = c.agents.iter().find(|a| a.0 == base).map(|a| a.1.mean) else { continue };
        let bars: Vec<(&str, f64)> =
            c.agents.iter().filter(|a| a.0 != base).map(|a| (a.0.as_str(), base_ape - a.1.mean)).collect();
        let (lo, hi) = bars.iter().fold((0.0f64, 0.0f64), |(l, h), b| (l.min(b.1), h.max(b.1)));
        let pad = ((hi - lo) * 0.15).max(0.01);
        let no = if c.headroom.as_ref().is_some_and(|h| h.exists) { "" } else { " (no headroom)" };
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{}{no}", c.scene), ("sans-serif", 12))
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(46)
            .build_cartesian_2d(0.0..bars.len() as f64, lo - pad..hi + pad)
            .map_err(draw_err)?;
        let names: Vec<String> = bars.iter().map(|b| b.0.to_string()).collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(bars.len())
            .x_label_formatter(&|x| names.get(x.floor() as usize).cloned().unwrap_or_default())
            .y_desc(format!("APE gain over {base} (m)"))
            .y_labels(5)
            .label_style(("sans-serif", 10))
            .draw()
            .map_err(draw_err)?;
        for (i, (agent, gain)) in bars.iter().enumerate() {
            let x = i as f64;
            let color = agent_color(agent);
            chart
                .draw_series([Rectangle::new([(x + 0.15, 0.0), (x + 0.85, *gain)], color.filled())])
                .map_err(draw_err)?;
        }
        chart.draw_series([PathElement::new(vec![(0.0, 0.0), (bars.len() as f64, 0.0)], BLACK)]).map_err(draw_err)?;
    }
    root.present().map_err(draw_err)
}
