//! The rerun log of an episode (`episode.rrd`, rerun 0.36): the scene's
//! geometry, the lidar points coloured by class, the ego's path and the
//! agent's telemetry, on one `sim_time` timeline.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use nalgebra::Point3;
use rerun::{RecordingStream, RecordingStreamBuilder};
use sim::{Class, Shape, World};

use crate::episode::{EpisodeObserver, Frame};
use crate::measure::drift::StampedPose;

/// rerun colour of each semantic class.
fn class_color(c: Class) -> [u8; 3] {
    match c {
        Class::None => [0, 0, 0],
        Class::Ground => [120, 120, 120],
        Class::Sidewalk => [180, 170, 150],
        Class::Pole => [250, 200, 40],
        Class::Trunk => [140, 90, 40],
        Class::Canopy => [60, 180, 60],
        Class::Wall => [90, 120, 220],
        Class::Building => [160, 100, 200],
        Class::Platform => [240, 120, 40],
        Class::Sign => [240, 60, 60],
        Class::Vehicle => [40, 220, 220],
        Class::Hedge => [30, 120, 60],
        Class::ParkedCar => [20, 150, 170],
        Class::Fence => [170, 120, 90],
        Class::Furniture => [220, 100, 170],
    }
}

/// Writes an episode's rerun log; an `EpisodeObserver`.
pub struct Recorder {
    rec: RecordingStream,
    tmp: PathBuf,
    path: PathBuf,
    /// Log the lidar points every this many frames (they dominate the file).
    scan_every: u64,
    truth_path: Vec<[f32; 3]>,
    odometry_path: Vec<[f32; 3]>,
}

fn xyz(p: &StampedPose) -> [f32; 3] {
    let t = p.pose.translation.vector;
    [t.x as f32, t.y as f32, t.z as f32]
}

impl Recorder {
    /// Starts a log that lands at `path` when `finish` is called.
    pub fn create(path: &Path, scan_every: u64) -> Result<Recorder> {
        let tmp = util::temp_path(path);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let rec = RecordingStreamBuilder::new("drbench")
            .save(&tmp)
            .with_context(|| format!("cannot start the rerun log {}", tmp.display()))?;
        Ok(Recorder {
            rec,
            tmp,
            path: path.into(),
            scan_every: scan_every.max(1),
            truth_path: Vec::new(),
            odometry_path: Vec::new(),
        })
    }

    /// Flushes and moves the log into place.
    pub fn finish(self) -> Result<()> {
        self.rec.flush_blocking().context("cannot flush the rerun log")?;
        drop(self.rec);
        std::fs::rename(&self.tmp, &self.path)
            .with_context(|| format!("cannot move the rerun log to {}", self.path.display()))
    }

    /// Static geometry: every primitive, by class, and the road's centreline.
    pub fn log_scene(&mut self, world: &World) -> Result<()> {
        let rec = &self.rec;
        let context: Vec<(u16, &str, rerun::Rgba32)> = Class::ALL
            .iter()
            .map(|&c| {
                let [r, g, b] = class_color(c);
                (c as u16, c.name(), rerun::Rgba32::from_rgb(r, g, b))
            })
            .collect();
        put_static(rec, "world", &rerun::AnnotationContext::new(context))?;
        put_static(rec, "world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        let (mut boxes, mut cylinders, mut canopies) = (Vec::new(), Vec::new(), Vec::new());
        for p in &world.statics {
            match p.shape {
                Shape::Cuboid { center, half, yaw } | Shape::Foliage { center, half, yaw, .. } => {
                    boxes.push((center, half, yaw, p.class))
                }
                Shape::Cylinder { base, radius, height, lean } => {
                    let (mid, tilt) = sim::shapes::cylinder_axis(base, height, lean);
                    cylinders.push((mid, tilt, radius, height, p.class))
                }
                Shape::Canopy { center, radius, .. } => canopies.push((center, radius)),
            }
        }
        put_static(rec, "world/scene/boxes", &boxes_3d(&boxes))?;
        put_static(
            rec,
            "world/scene/cylinders",
            &rerun::Cylinders3D::from_lengths_and_radii(cylinders.iter().map(|c| c.3), cylinders.iter().map(|c| c.2))
                .with_centers(cylinders.iter().map(|c| c.0.to_array()))
                .with_quaternions(cylinders.iter().map(|c| rerun::Quaternion::from_xyzw(c.1.to_array())))
                .with_class_ids(cylinders.iter().map(|c| c.4 as u16)),
        )?;
        put_static(
            rec,
            "world/scene/canopies",
            &rerun::Ellipsoids3D::from_centers_and_radii(
                canopies.iter().map(|c| c.0.to_array()),
                canopies.iter().map(|c| c.1),
            )
            .with_class_ids(canopies.iter().map(|_| Class::Canopy as u16)),
        )?;
        let road = &world.scene.road;
        let centre: Vec<[f32; 3]> =
            road.sample(0.0, road.length(), 1.0).iter().map(|(_, c)| [c.x as f32, c.y as f32, 0.02]).collect();
        put_static(rec, "world/road/centreline", &rerun::LineStrips3D::new([centre]))
    }

    /// One frame: the ego, the odometry, the traffic, the scan (every
    /// `scan_every` frames), the agent's telemetry.
    pub fn log_frame(&mut self, frame: &Frame) -> Result<()> {
        self.rec.set_duration_secs("sim_time", frame.world.time);
        self.log_ego(frame)?;
        self.log_odometry(frame)?;
        self.log_traffic_and_scan(frame)?;
        self.log_agent(frame)
    }

    /// The ego's body on its suspension and, once a second, the paths so far.
    fn log_ego(&mut self, frame: &Frame) -> Result<()> {
        let world = frame.world;
        let rec = &self.rec;
        let p = world.ego.params;
        self.truth_path.push(xyz(frame.truth));
        self.odometry_path.push(xyz(frame.odometry));
        // The body on its suspension: its centre, turned by roll, pitch and yaw.
        let body = world.ego_body();
        let centre = body.to_world([p.rear_axle_to_center, 0.0, p.height / 2.0]);
        let q = glam::Quat::from_euler(glam::EulerRot::ZYX, body.yaw as f32, body.pitch as f32, body.roll as f32);
        put(
            rec,
            "world/ego/body",
            &rerun::Boxes3D::from_centers_and_half_sizes(
                [centre.map(|v| v as f32)],
                [[(p.length / 2.0) as f32, (p.width / 2.0) as f32, (p.height / 2.0) as f32]],
            )
            .with_quaternions([rerun::Quaternion::from_xyzw([q.x, q.y, q.z, q.w])])
            .with_colors([rerun::Color::from_rgb(255, 255, 255)]),
        )?;
        // The paths so far, once a second (logging them every frame is quadratic).
        if world.frame.is_multiple_of(10) {
            for (name, path, rgb) in
                [("groundtruth", &self.truth_path, [255, 255, 255]), ("odometry", &self.odometry_path, [255, 60, 200])]
            {
                put(
                    rec,
                    format!("world/ego/{name}_path"),
                    &rerun::LineStrips3D::new([path.clone()])
                        .with_colors([rerun::Color::from_rgb(rgb[0], rgb[1], rgb[2])]),
                )?;
            }
        }
        Ok(())
    }

    /// The odometry's drift, its diagnostics, and this sweep's features.
    fn log_odometry(&self, frame: &Frame) -> Result<()> {
        let rec = &self.rec;
        let drift = (frame.truth.pose.translation.vector - frame.odometry.pose.translation.vector).norm();
        put(rec, "odometry/drift_m", &rerun::Scalars::single(drift))?;
        let d = &frame.estimate.diagnostics;
        put(rec, "odometry/min_eigenvalue", &rerun::Scalars::single(d.min_eigenvalue))?;
        put(rec, "odometry/ms", &rerun::Scalars::single(d.total_ms))?;
        // This sweep's features, deskewed to its end, placed by the true pose.
        let f = &frame.estimate.features;
        for (name, set, rgb) in [("edges", &f.less_sharp, [255, 40, 40]), ("planes", &f.flat, [40, 120, 255])] {
            let pts: Vec<[f32; 3]> = set
                .iter()
                .map(|p| {
                    let w = frame.truth.pose * Point3::from(p.p);
                    [w.x as f32, w.y as f32, w.z as f32]
                })
                .collect();
            put(rec, format!("world/features/{name}"), &coloured_points(pts, rgb, 0.08))?;
        }
        Ok(())
    }

    /// The traffic as the lidar sees it, and the scan every `scan_every` frames.
    fn log_traffic_and_scan(&self, frame: &Frame) -> Result<()> {
        let Frame { world, scan, .. } = *frame;
        let rec = &self.rec;
        // The traffic as the lidar sees it (on the road's profile).
        let traffic: Vec<_> = world
            .traffic
            .iter()
            .filter_map(|v| match v.shape(&world.scene.road, world.time) {
                Shape::Cuboid { center, half, yaw } => Some((center, half, yaw, Class::Vehicle)),
                _ => None,
            })
            .collect();
        if !traffic.is_empty() {
            put(rec, "world/traffic", &boxes_3d(&traffic))?;
        }
        if world.frame.is_multiple_of(self.scan_every) {
            let idx: Vec<usize> = (0..scan.range.len()).filter(|&i| scan.has_return(i)).collect();
            put(
                rec,
                "world/lidar",
                &rerun::Points3D::new(idx.iter().map(|&i| scan.world_point(i).map(|v| v as f32)))
                    .with_class_ids(idx.iter().map(|&i| scan.class[i] as u16))
                    .with_radii([0.04]),
            )?;
        }
        Ok(())
    }

    /// The ego's state and the agent's telemetry: scalars, points, paths, images.
    fn log_agent(&self, frame: &Frame) -> Result<()> {
        let Frame { world, telemetry, .. } = *frame;
        let rec = &self.rec;
        let st = world.ego.state;
        let (_, d) = world.ego_frenet();
        put(rec, "ego/speed_mps", &rerun::Scalars::single(st.speed))?;
        put(rec, "ego/d_m", &rerun::Scalars::single(d))?;
        put(rec, "ego/steer_rad", &rerun::Scalars::single(st.steer))?;
        let scalars = telemetry.scalars.iter().map(|(name, v)| (name.as_ref(), *v));
        for (name, v) in scalars.chain(telemetry.timings.iter().copied()) {
            put(rec, format!("agent/{name}"), &rerun::Scalars::single(v))?;
        }
        for (name, pts) in &telemetry.points {
            let pts: Vec<[f32; 3]> = pts.iter().map(|p| p.map(|v| v as f32)).collect();
            put(rec, format!("world/agent/{name}"), &coloured_points(pts, [255, 160, 0], 0.12))?;
        }
        for (name, path) in &telemetry.paths {
            let strip: Vec<[f32; 3]> = path.iter().map(|p| p.map(|v| v as f32)).collect();
            put(rec, format!("world/agent/{name}"), &rerun::LineStrips3D::new([strip]))?;
        }
        for (name, image) in &telemetry.images {
            let bytes: Vec<u8> = image.data.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
            put(
                rec,
                format!("agent/{name}"),
                &rerun::Image::from_l8(bytes, [image.columns as u32, image.rows as u32]),
            )?;
        }
        Ok(())
    }
}

/// Points of one colour and radius (m) for rerun.
fn coloured_points(pts: Vec<[f32; 3]>, rgb: [u8; 3], radius: f32) -> rerun::Points3D {
    rerun::Points3D::new(pts).with_colors([rerun::Color::from_rgb(rgb[0], rgb[1], rgb[2])]).with_radii([radius])
}

/// Upright boxes (centre, half extents, yaw about z, class) for rerun.
fn boxes_3d(boxes: &[(glam::Vec3, glam::Vec3, f32, Class)]) -> rerun::Boxes3D {
    rerun::Boxes3D::from_centers_and_half_sizes(
        boxes.iter().map(|b| b.0.to_array()),
        boxes.iter().map(|b| b.1.to_array()),
    )
    .with_quaternions(boxes.iter().map(|b| {
        let q = glam::Quat::from_rotation_z(b.2);
        rerun::Quaternion::from_xyzw([q.x, q.y, q.z, q.w])
    }))
    .with_class_ids(boxes.iter().map(|b| b.3 as u16))
}

/// Logs one entity; an error names it.
fn put<AS: ?Sized + rerun::AsComponents>(rec: &RecordingStream, entity: impl AsRef<str>, data: &AS) -> Result<()> {
    let entity = entity.as_ref();
    rec.log(entity, data).with_context(|| format!("cannot log {entity}"))
}

/// Logs one entity for the whole recording; an error names it.
fn put_static<AS: ?Sized + rerun::AsComponents>(
    rec: &RecordingStream,
    entity: impl AsRef<str>,
    data: &AS,
) -> Result<()> {
    let entity = entity.as_ref();
    rec.log_static(entity, data).with_context(|| format!("cannot log {entity}"))
}

/// A failed log stops the episode with the file and the entity (the
/// episode then fails, and the run says so).
impl EpisodeObserver for Recorder {
    fn on_start(&mut self, world: &World) -> Result<()> {
        self.log_scene(world).with_context(|| format!("rerun log {}", self.path.display()))
    }
    fn on_frame(&mut self, frame: &Frame) -> Result<()> {
        self.log_frame(frame).with_context(|| format!("rerun log {}", self.path.display()))
    }
}
