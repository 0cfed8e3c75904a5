//! The report's figures as PNG, from finished episodes only (so `drbench
//! report` redraws exactly what `run` drew): per scene the top-down paths,
//! truth against odometry, and the drift along the road (the paper's
//! Fig. 5); APE against DRL per scene and agent (Fig. 7); APE against pole
//! density on the ablation scenes (Fig. 8); with an oracle, each agent's
//! gain against the headroom (`headroom`).

use std::path::{Path, PathBuf};
use std::sync::Once;

use anyhow::{anyhow, Context, Result};
use plotters::prelude::*;
use plotters::style::FontStyle;
use sim::Class;

use crate::io::output;
use crate::measure::groups::GroupRow;
use crate::measure::summary::Summary;

mod headroom;

const FONT: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn agent_color(agent: &str) -> RGBColor {
    match agent.parse::<agents::AgentKind>() {
        Ok(agents::AgentKind::Vc) => RGBColor(31, 119, 180),
        Ok(agents::AgentKind::Ladfn) => RGBColor(255, 127, 14),
        Ok(agents::AgentKind::Ours) => RGBColor(44, 160, 44),
        Ok(agents::AgentKind::OursLidar) => RGBColor(148, 103, 189),
        Ok(agents::AgentKind::ViewRanker) => RGBColor(214, 39, 40),
        Ok(agents::AgentKind::OffsetRanker) => RGBColor(23, 190, 207),
        // Other agents (external ones): the rest of the tab10 palette, by name.
        Err(_) => {
            const OTHERS: [RGBColor; 6] = [
                RGBColor(214, 39, 40),
                RGBColor(148, 103, 189),
                RGBColor(140, 86, 75),
                RGBColor(227, 119, 194),
                RGBColor(188, 189, 34),
                RGBColor(23, 190, 207),
            ];
            OTHERS[(util::fnv1a(agent.as_bytes()) % OTHERS.len() as u64) as usize]
        }
    }
}

/// (t, x, y, z) of each pose of a TUM file.
pub fn read_tum(path: &Path) -> Result<Vec<[f64; 4]>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .enumerate()
        .map(|(i, l)| {
            let v: Vec<f64> = l.split_whitespace().take(4).filter_map(|x| x.parse().ok()).collect();
            if v.len() == 4 {
                Ok([v[0], v[1], v[2], v[3]])
            } else {
                Err(anyhow!("{}: line {} is not a TUM pose", path.display(), i + 1))
            }
        })
        .collect()
}

/// The directory of an episode among several run directories.
fn find_episode(dirs: &[PathBuf], scene: &str, agent: &str, seed: u64) -> Option<PathBuf> {
    let key = crate::io::output::EpisodeKey { scene: scene.into(), agent: agent.into(), seed };
    dirs.iter().map(|d| output::episode_dir(d, &key)).find(|d| d.join(output::METRICS).is_file())
}

fn draw_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Writes every figure into `out/plots/`; returns the files written.
pub fn write_all(summary: &Summary, dirs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>> {
    register_font();
    let dir = out.join("plots");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut written = Vec::new();
    let mut scenes: Vec<&str> = summary.groups.iter().map(|g| g.scene.as_str()).collect();
    scenes.dedup();
    for scene in &scenes {
        let path = dir.join(format!("paths_{scene}.png"));
        paths(summary, dirs, scene, &path)?;
        written.push(path);
    }
    if !scenes.is_empty() {
        let path = dir.join("ape_vs_drl.png");
        ape_vs_drl(summary, &scenes, &path)?;
        written.push(path);
    }
    if headroom::has_headroom(summary) {
        let path = dir.join("headroom.png");
        headroom::draw(summary, &path)?;
        written.push(path);
    }
    if let Some(path) = Some(dir.join("ape_vs_pole_density.png")).filter(|_| !density_points(summary).is_empty()) {
        ape_vs_density(summary, &path)?;
        written.push(path);
    }
    Ok(written)
}

/// Fig. 5: seed 0 of each agent; top, the paths (truth solid, odometry
/// dashed; lateral axis stretched); bottom, the odometry's error along the way.
fn paths(summary: &Summary, dirs: &[PathBuf], scene: &str, path: &Path) -> Result<()> {
    let agents: Vec<&GroupRow> = summary.groups.iter().filter(|g| g.scene == scene).collect();
    let mut tracks = Vec::new();
    for g in &agents {
        let Some(ep) = find_episode(dirs, scene, &g.agent, 0) else { continue };
        let truth = read_tum(&ep.join(output::GROUNDTRUTH))?;
        let odo = read_tum(&ep.join(output::ODOMETRY))?;
        tracks.push((g.agent.clone(), truth, odo));
    }
    let root = BitMapBackend::new(path, (1200, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let (top, bottom) = root.split_vertically(480);
    let all = tracks.iter().flat_map(|(_, t, o)| t.iter().chain(o.iter()));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for p in all {
        (x0, x1, y0, y1) = (x0.min(p[1]), x1.max(p[1]), y0.min(p[2]), y1.max(p[2]));
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    let mut chart = ChartBuilder::on(&top)
        .caption(format!("{scene}: paths, truth (solid) and odometry (dashed), seed 0"), ("sans-serif", 22))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(x0 - 2.0..x1 + 2.0, y0 - 1.0..y1 + 1.0)
        .map_err(draw_err)?;
    chart.configure_mesh().x_desc("x (m)").y_desc("y (m)").draw().map_err(draw_err)?;
    for (agent, truth, odo) in &tracks {
        let c = agent_color(agent);
        chart
            .draw_series(LineSeries::new(truth.iter().map(|p| (p[1], p[2])), c.stroke_width(2)))
            .map_err(draw_err)?
            .label(agent.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart
            .draw_series(DashedLineSeries::new(odo.iter().map(|p| (p[1], p[2])), 6, 4, c.stroke_width(1)))
            .map_err(draw_err)?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(draw_err)?;

    let errors: Vec<(String, Vec<(f64, f64)>)> = tracks
        .iter()
        .map(|(a, t, o)| {
            let mut along = 0.0;
            let pts = t
                .iter()
                .zip(o)
                .enumerate()
                .map(|(i, (p, q))| {
                    if i > 0 {
                        along += (p[1] - t[i - 1][1]).hypot(p[2] - t[i - 1][2]);
                    }
                    (along, (p[1] - q[1]).hypot(p[2] - q[2]))
                })
                .collect();
            (a.clone(), pts)
        })
        .collect();
    let xmax = errors.iter().flat_map(|(_, e)| e.iter().map(|p| p.0)).fold(1.0, f64::max);
    let ymax = errors.iter().flat_map(|(_, e)| e.iter().map(|p| p.1)).fold(0.1, f64::max);
    let mut chart = ChartBuilder::on(&bottom)
        .caption("APE: the odometry's error in the ground plane along the path", ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..xmax, 0.0..ymax * 1.1)
        .map_err(draw_err)?;
    chart.configure_mesh().x_desc("distance driven (m)").y_desc("error (m)").draw().map_err(draw_err)?;
    for (agent, e) in &errors {
        let c = agent_color(agent);
        chart
            .draw_series(LineSeries::new(e.iter().copied(), c.stroke_width(2)))
            .map_err(draw_err)?
            .label(agent.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(draw_err)?;
    root.present().map_err(draw_err)
}

/// Fig. 7: one panel per scene, APE mean (bar: spread over seeds) against DRL.
fn ape_vs_drl(summary: &Summary, scenes: &[&str], path: &Path) -> Result<()> {
    let columns = 5.min(scenes.len());
    let rows = scenes.len().div_ceil(columns);
    let root = BitMapBackend::new(path, (300 * columns as u32, 280 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    for (panel, scene) in root.split_evenly((rows, columns)).iter().zip(scenes) {
        let groups: Vec<&GroupRow> = summary.groups.iter().filter(|g| g.scene == *scene).collect();
        let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for g in &groups {
            x0 = x0.min(g.drl_m.mean - g.drl_m.std);
            x1 = x1.max(g.drl_m.mean + g.drl_m.std);
            y1 = y1.max(g.ape_xy_mean_m.mean + g.ape_xy_mean_m.std);
        }
        let pad = ((x1 - x0) * 0.15).max(0.5);
        let mut chart = ChartBuilder::on(panel)
            .caption(scene, ("sans-serif", 13))
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(40)
            .build_cartesian_2d(x0 - pad..x1 + pad, 0.0..(y1 * 1.15).max(0.1))
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("DRL (m)")
            .y_desc("APE xy (m)")
            .x_labels(4)
            .y_labels(5)
            .label_style(("sans-serif", 10))
            .draw()
            .map_err(draw_err)?;
        for g in &groups {
            let c = agent_color(&g.agent);
            let (x, y, s) = (g.drl_m.mean, g.ape_xy_mean_m.mean, g.ape_xy_mean_m.std);
            chart.draw_series([PathElement::new(vec![(x, y - s), (x, y + s)], c.stroke_width(2))]).map_err(draw_err)?;
            chart
                .draw_series([Circle::new((x, y), 5, c.filled())])
                .map_err(draw_err)?
                .label(g.agent.as_str())
                .legend(move |(x, y)| Circle::new((x, y), 4, c.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .label_font(("sans-serif", 10))
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(draw_err)?;
    }
    root.present().map_err(draw_err)
}

/// (agent, pole density per m, APE mean, spread) of the scenes of the
/// pole-spacing ablation, whose episodes record their spacing.
fn density_points(summary: &Summary) -> Vec<(String, f64, f64, f64)> {
    summary
        .groups
        .iter()
        .filter_map(|g| {
            let of_group = summary.episodes.iter().filter(|m| m.scene == g.scene && m.agent == g.agent);
            let spacing = of_group.filter_map(|m| m.pole_spacing_m).next()?;
            Some((g.agent.clone(), 1.0 / spacing, g.ape_xy_mean_m.mean, g.ape_xy_mean_m.std))
        })
        .collect()
}

/// Fig. 8: APE against the density of poles, one line per agent.
fn ape_vs_density(summary: &Summary, path: &Path) -> Result<()> {
    let pts = density_points(summary);
    let root = BitMapBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let ymax = pts.iter().map(|p| p.2 + p.3).fold(0.1, f64::max);
    let mut chart = ChartBuilder::on(&root)
        .caption("APE against pole density (ablation)", ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0.06..0.27, 0.0..ymax * 1.15)
        .map_err(draw_err)?;
    chart.configure_mesh().x_desc("poles per metre").y_desc("APE xy mean (m)").draw().map_err(draw_err)?;
    let mut agents: Vec<&str> = pts.iter().map(|p| p.0.as_str()).collect();
    agents.sort();
    agents.dedup();
    for agent in agents {
        let c = agent_color(agent);
        let mut line: Vec<(f64, f64)> = pts.iter().filter(|p| p.0 == agent).map(|p| (p.1, p.2)).collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))
            .map_err(draw_err)?
            .label(agent)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(line.iter().map(|&p| Circle::new(p, 4, c.filled()))).map_err(draw_err)?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(draw_err)?;
    root.present().map_err(draw_err)
}

/// Colour of a semantic class in the pictures.
fn class_color(class: Class) -> RGBColor {
    match class {
        Class::Ground => RGBColor(90, 90, 90),
        Class::Sidewalk => RGBColor(150, 150, 150),
        Class::Pole => RGBColor(230, 40, 40),
        Class::Trunk => RGBColor(140, 80, 30),
        Class::Canopy => RGBColor(60, 180, 60),
        Class::Wall => RGBColor(200, 200, 60),
        Class::Building => RGBColor(70, 110, 200),
        Class::Platform => RGBColor(230, 130, 230),
        Class::Sign => RGBColor(250, 160, 0),
        Class::Vehicle => RGBColor(0, 220, 220),
        Class::Hedge => RGBColor(30, 120, 60),
        Class::ParkedCar => RGBColor(0, 140, 160),
        Class::Fence => RGBColor(170, 120, 90),
        Class::Furniture => RGBColor(200, 90, 150),
        Class::None => RGBColor(0, 0, 0),
    }
}

/// A heat map colour for v in 0..1 (black, red, yellow, white).
fn heat(v: f32) -> RGBColor {
    let v = v.clamp(0.0, 1.0) * 3.0;
    let c = |x: f32| (x.clamp(0.0, 1.0) * 255.0) as u8;
    RGBColor(c(v), c(v - 1.0), c(v - 2.0))
}

/// One image explained: the range image, the explanation map (its name and
/// values: GradCAM's, or the sector head's pixel contributions) with the
/// chosen feature pixels ringed, and the class each pixel sees, stacked.
pub fn gradcam_picture(
    path: &Path,
    title: &str,
    input: &[f32],
    (map_name, map): (&str, &[f32]),
    classes: &[Class],
    chosen: &[usize],
    (rows, columns): (usize, usize),
) -> Result<()> {
    register_font();
    const SCALE: usize = 5;
    let band = rows * SCALE;
    let root = BitMapBackend::new(path, (columns as u32, (3 * (band + 24) + 30) as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    root.draw(&Text::new(title.to_string(), (6, 4), ("sans-serif", 18))).map_err(draw_err)?;
    let map_label = format!("{map_name}, chosen pixels ringed");
    let labels = ["range image (1 - r / 45 m); left half is the ego's left, column 900 straight ahead", &map_label, "class seen by each pixel: pole red, trunk brown, canopy green, wall yellow, building blue, platform pink, vehicle cyan"];
    for (k, label) in labels.iter().enumerate() {
        let top = 30 + k * (band + 24);
        root.draw(&Text::new(label.to_string(), (6, top as i32), ("sans-serif", 14))).map_err(draw_err)?;
        for r in 0..rows {
            for c in 0..columns {
                let i = r * columns + c;
                let color = match k {
                    0 => {
                        let g = (input[i] * 255.0) as u8;
                        RGBColor(g, g, g)
                    }
                    1 => heat(map[i]),
                    _ => class_color(classes[i]),
                };
                for y in 0..SCALE {
                    root.draw_pixel((c as i32, (top + 18 + r * SCALE + y) as i32), &color).map_err(draw_err)?;
                }
            }
        }
        if k == 1 {
            for &i in chosen {
                let (r, c) = (i / columns, i % columns);
                let centre = (c as i32, (top + 18 + r * SCALE + SCALE / 2) as i32);
                root.draw(&Circle::new(centre, 4, RGBColor(0, 200, 255).stroke_width(1))).map_err(draw_err)?;
            }
        }
    }
    root.present().map_err(draw_err)
}
