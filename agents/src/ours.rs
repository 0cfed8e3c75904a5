//! `ours` (DRNDEF): scan -> range image -> drift ranker -> GradCAM ->
//! masked, stronger half, top-K pixels -> 3D points -> y_feat, their mean
//! lateral offset in the Frenet frame, for the CEM-MPC planner.

use std::time::Instant;

use sim::{Class, Scan};

use crate::drndef::network::{COLUMNS, ROWS, R_MAX};
use crate::drndef::{select, DriftRanker, Explained, RangeImage, Selection, SelectionConfig};
use crate::planned::FeatureSource;
use crate::{GrayImage, Observation, Telemetry};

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

/// Scan -> range image -> ranker and GradCAM -> chosen pixels.
pub fn perceive(ranker: &DriftRanker, selection: &SelectionConfig, scan: &Scan) -> Perception {
    let t0 = Instant::now();
    let (image, classes) = range_image_of(scan);
    let input = image.normalized(R_MAX);
    let t1 = Instant::now();
    let explained = ranker.explain(&input);
    let t2 = Instant::now();
    let chosen = select(&explained.map, &classes, ROWS, COLUMNS, selection);
    let stage_ms = [t1 - t0, t2 - t1, t2.elapsed()].map(|d| d.as_secs_f64() * 1e3);
    Perception { image, input, explained, chosen, stage_ms }
}

/// `ours`'s perception: the ranker's GradCAM features of the better side.
pub struct GradCamFeatures {
    ranker: DriftRanker,
    selection: SelectionConfig,
    /// y_feat chosen last, kept when no pixel qualifies.
    last: Option<f64>,
}

impl GradCamFeatures {
    /// The perception around `ranker`.
    pub fn new(ranker: DriftRanker) -> Self {
        Self { ranker, selection: SelectionConfig::default(), last: None }
    }
}

/// The scan's range image and the class each pixel sees (the nearest
/// return's, as the range).
pub fn range_image_of(scan: &Scan) -> (RangeImage, Vec<Class>) {
    let returns = (0..scan.range.len()).filter(|&i| scan.has_return(i));
    RangeImage::vlp16().project_labelled(returns.map(|i| (scan.points[i].map(f64::from), scan.class[i])))
}

impl FeatureSource for GradCamFeatures {
    fn name(&self) -> &'static str {
        crate::AgentKind::Ours.name()
    }

    fn reset(&mut self) {
        self.last = None;
    }

    fn y_feat(&mut self, obs: &Observation) -> (f64, Telemetry) {
        let t = Instant::now();
        let scan = obs.scan;
        let Perception { image, input, explained, chosen, .. } = perceive(&self.ranker, &self.selection, scan);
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
        let y_feat = if points.is_empty() {
            self.last.unwrap_or(obs.lane_d)
        } else {
            points.iter().map(|p| obs.road.to_frenet(p[0], p[1]).1).sum::<f64>() / points.len() as f64
        };
        self.last = Some(y_feat);
        let perception_ms = t.elapsed().as_secs_f64() * 1e3;
        let telemetry = Telemetry {
            scalars: vec![
                ("rank_z".into(), explained.rank as f64),
                ("cam_left_share".into(), chosen.left_sum / (chosen.left_sum + chosen.right_sum).max(1e-12)),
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
