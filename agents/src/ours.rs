//! `ours` (DRNDEF): scan -> range image -> drift ranker and its explanation
//! map -> masked, stronger half, top-K pixels (`features.rs`) -> 3D points
//! -> their mean lateral offset in the Frenet frame, smoothed over time:
//! y_feat, for the CEM-MPC planner.

use std::time::Instant;

use sim::{Class, Scan};

use crate::moving_traffic::MovingTraffic;
use crate::planned::FeatureSource;
use crate::{GrayImage, Observation, Telemetry};
use ranker::inference::features::vehicle_pixels;
use ranker::inference::ground::heights_above_ground;
use ranker::inference::network::{COLUMNS, ROWS, R_MAX};
use ranker::{select, DriftRanker, Explained, PixelFacts, RangeImage, Selection, SelectionConfig};

/// What `ours` makes of one scan.
pub struct Perception {
    /// The scan's range image.
    pub image: RangeImage,
    /// The network input (eq. 3).
    pub input: Vec<f32>,
    /// The ranker's rank and GradCAM map.
    pub explained: Explained,
    /// The pixels chosen as features, and their side.
    pub chosen: Selection,
    /// Wall time (ms) of the range image, the ranker with GradCAM, and the selection.
    pub stage_ms: [f64; 3],
}

/// Where `ours` learns which pixels are moving traffic, to mask them.
#[derive(Clone, Debug)]
pub enum TrafficMask {
    /// The simulator's semantic class `Vehicle`, as the paper's code: what
    /// `ours` uses in the benchmark.
    Class,
    /// The lidar alone: objects that moved over the last half second
    /// (`moving_traffic.rs`); the agent `ours-lidar`.
    Lidar(MovingTraffic),
}

impl TrafficMask {
    /// The pixels of `image` (of `scan`) on traffic.
    fn mask(&mut self, scan: &Scan, image: &RangeImage, classes: &[Class], heights: &[f32]) -> Vec<bool> {
        match self {
            TrafficMask::Class => vehicle_pixels(classes),
            TrafficMask::Lidar(detector) => detector.mask(scan, image, heights),
        }
    }
}

/// Scan -> range image -> ranker and its map -> chosen pixels, with
/// `traffic` masked, on the side `previous_left` (last frame's, if any)
/// unless the other is clearly better.
pub fn perceive(
    ranker: &DriftRanker,
    selection: &SelectionConfig,
    traffic: &mut TrafficMask,
    scan: &Scan,
    previous_left: Option<bool>,
) -> Perception {
    let t0 = Instant::now();
    let (image, classes) = range_image_of(scan);
    let input = image.normalized(R_MAX);
    let t1 = Instant::now();
    let explained = ranker.explain(&input);
    let t2 = Instant::now();
    let heights = heights_above_ground(&image);
    let traffic = traffic.mask(scan, &image, &classes, &heights);
    let facts = PixelFacts { columns: COLUMNS, classes: &classes, heights: &heights, traffic: &traffic };
    let chosen = select(&explained.map, facts, selection, previous_left);
    let stage_ms = [t1 - t0, t2 - t1, t2.elapsed()].map(|d| d.as_secs_f64() * 1e3);
    Perception { image, input, explained, chosen, stage_ms }
}

/// Time constant (s) of y_feat's smoothing: the top-K pixels change from
/// frame to frame, and a 1 s exponential average (10 frames) steadies the
/// target while following it well within the 20 m the label looks ahead
/// (about 7 s at the default desired speed of 3 m/s). A design choice, not
/// fitted.
pub const Y_FEAT_TIME_CONSTANT_S: f64 = 1.0;

/// `ours`'s perception: the ranker's features of the better side.
pub struct GradCamFeatures {
    ranker: DriftRanker,
    selection: SelectionConfig,
    traffic: TrafficMask,
    /// Time constant of y_feat's smoothing (s); 0 takes each frame's as it is.
    time_constant_s: f64,
    /// y_feat and the side chosen last; y_feat is kept when no pixel qualifies.
    last: Option<(f64, bool)>,
}

impl GradCamFeatures {
    /// The perception around `ranker`, with drbench's selection and
    /// smoothing, masking `traffic`.
    pub fn new(ranker: DriftRanker, traffic: TrafficMask) -> Self {
        Self::with(ranker, SelectionConfig::default(), traffic, Y_FEAT_TIME_CONSTANT_S)
    }

    /// The perception with `selection`, `traffic` and a smoothing time constant (s).
    pub fn with(ranker: DriftRanker, selection: SelectionConfig, traffic: TrafficMask, time_constant_s: f64) -> Self {
        Self { ranker, selection, traffic, time_constant_s, last: None }
    }
}

/// The scan's range image and the class each pixel sees (the nearest
/// return's, as the range). A sweep in the image's own layout (the
/// VLP-16's: ring r and column c are pixel (r, c), docs/DESIGN.md) is
/// placed pixel by pixel; any other is projected point by point.
pub fn range_image_of(scan: &Scan) -> (RangeImage, Vec<Class>) {
    let image = RangeImage::vlp16();
    let returns = (0..scan.range.len()).filter(|&i| scan.has_return(i));
    let point = |i: usize| (scan.points[i].map(f64::from), scan.class[i]);
    if (scan.rings, scan.columns, scan.fov_deg) == (image.rows, image.columns, [image.fov_up_deg, image.fov_down_deg]) {
        return image.place_labelled(returns.map(|i| {
            let (p, class) = point(i);
            (i, p, class)
        }));
    }
    image.project_labelled(returns.map(point))
}

impl FeatureSource for GradCamFeatures {
    fn name(&self) -> &'static str {
        match self.traffic {
            TrafficMask::Class => crate::AgentKind::Ours.name(),
            TrafficMask::Lidar(_) => crate::AgentKind::OursLidar.name(),
        }
    }

    fn reset(&mut self) {
        self.last = None;
        if let TrafficMask::Lidar(detector) = &mut self.traffic {
            detector.reset();
        }
    }

    fn y_feat(&mut self, obs: &Observation) -> (f64, Telemetry) {
        let t = Instant::now();
        let scan = obs.scan;
        let previous_left = self.last.map(|(_, left)| left);
        let Perception { image, input, explained, chosen, .. } =
            perceive(&self.ranker, &self.selection, &mut self.traffic, scan, previous_left);
        let points: Vec<[f64; 3]> = chosen
            .pixels
            .iter()
            .map(|&i| {
                let (row, col) = (i / COLUMNS, i % COLUMNS);
                let p = image.point_of(row, col, image.range[i] as f64);
                // The image's columns are the scan's: each pixel through the
                // pose its column fired from.
                scan.column_pose[col].to_world(p)
            })
            .collect();
        let y_feat = match (self.last, points.is_empty()) {
            (None, true) => obs.lane_d,
            (Some((last, _)), true) => last,
            (last, false) => {
                let now = points.iter().map(|p| obs.road.to_frenet(p[0], p[1]).1).sum::<f64>() / points.len() as f64;
                match last {
                    Some((last, _)) if self.time_constant_s > 0.0 => {
                        last + (1.0 - (-obs.dt / self.time_constant_s).exp()) * (now - last)
                    }
                    _ => now,
                }
            }
        };
        self.last = Some((y_feat, chosen.left));
        let perception_ms = t.elapsed().as_secs_f64() * 1e3;
        let telemetry = Telemetry {
            scalars: vec![
                ("rank_z".into(), explained.rank as f64),
                ("cam_left_share".into(), chosen.left_sum / (chosen.left_sum + chosen.right_sum).max(1e-12)),
                ("features_left".into(), if chosen.left { 1.0 } else { 0.0 }),
                // 0 when the chosen side has no pixel that qualifies: y_feat then holds.
                ("features".into(), points.len() as f64),
            ],
            timings: vec![("perception_ms", perception_ms)],
            points: vec![("ours/features", points)],
            images: vec![
                ("ours/range_image", GrayImage { rows: ROWS, columns: COLUMNS, data: input }),
                ("ours/gradcam", GrayImage { rows: ROWS, columns: COLUMNS, data: explained.map }),
            ],
            ..Telemetry::default()
        };
        (y_feat, telemetry)
    }
}
