//! The rapier world built from a scene: fixed colliders for the ground and
//! every primitive (semantic class kept per collider), kinematic bodies for
//! traffic and the ego, and the ego's collisions and clearance to traffic.
//! Stepping the world moves the ego and the traffic and casts the sweep that
//! the lidar took meanwhile.

use std::f32::consts::FRAC_PI_2;
use std::sync::Arc;

use glam::{Quat, Vec3};
use rapier3d::parry::query::distance;
use rapier3d::prelude::*;

use crate::ground::Ground;
use crate::layout::static_primitives;
use crate::lidar::{Lidar, SweepInput};
use crate::ride::{road_plane, Ride, RideParams};
use crate::scan::Scan;
use crate::scene::Scene;
use crate::shapes::{cylinder_axis, Class, Primitive, Shape};
use crate::traffic::{traffic, TrafficState, TrafficVehicle};
use crate::vehicle::{Control, Pose2, Pose3, Vehicle, VehicleParams, VehicleState};

/// Sub-steps of the vehicle model per 0.1 s frame.
pub const SUBSTEPS: usize = 10;

struct Physics {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    islands: IslandManager,
    pipeline: CollisionPipeline,
    ego: RigidBodyHandle,
    ego_collider: ColliderHandle,
    traffic: Vec<RigidBodyHandle>,
}

fn class_of(c: &Collider) -> Class {
    Class::ALL.get(c.user_data as usize).copied().unwrap_or(Class::None)
}

fn pose_of(p: Pose2, z: f64) -> Pose {
    Pose::from_parts(Vec3::new(p.x as f32, p.y as f32, z as f32), Quat::from_rotation_z(p.yaw as f32))
}

fn collider_of(shape: &Shape) -> ColliderBuilder {
    match *shape {
        Shape::Cuboid { center, half, yaw } => ColliderBuilder::cuboid(half.x, half.y, half.z)
            .position(Pose::from_parts(center, Quat::from_rotation_z(yaw))),
        // rapier's cylinders stand along y: turn them upright.
        Shape::Cylinder { base, radius, height, lean } => {
            let (mid, tilt) = cylinder_axis(base, height, lean);
            ColliderBuilder::cylinder(height / 2.0, radius)
                .position(Pose::from_parts(mid, tilt * Quat::from_rotation_x(FRAC_PI_2)))
        }
        Shape::Canopy { center, radius, .. } => ColliderBuilder::ball(radius).translation(center).sensor(true),
        // A hedge stops a car: solid for contacts, porous only to the lidar.
        Shape::Foliage { center, half, yaw, .. } => ColliderBuilder::cuboid(half.x, half.y, half.z)
            .position(Pose::from_parts(center, Quat::from_rotation_z(yaw))),
    }
}

/// What happened to the ego in one step.
#[derive(Clone, Debug, Default)]
pub struct StepEvents {
    /// Classes of everything the ego's body overlaps at the step's end.
    pub contacts: Vec<Class>,
    /// Smallest distance from the ego's body to any traffic vehicle (m).
    pub traffic_clearance: Option<f64>,
}

/// The simulated world of one episode: static geometry, traffic, the ego, the lidar and rapier.
pub struct World {
    /// The scene it was built from.
    pub scene: Scene,
    /// The episode's seed: sensor noise and traffic jitter.
    pub episode_seed: u64,
    /// Static geometry, as the lidar sees it.
    pub statics: Vec<Primitive>,
    /// The traffic vehicles.
    pub traffic: Vec<TrafficVehicle>,
    /// The ego car.
    pub ego: Vehicle,
    /// The ground: the road's crown and roughness (the scene's, shared).
    pub ground: Arc<Ground>,
    /// The ego's suspension.
    pub ride_params: RideParams,
    /// The ego's heave, roll and pitch.
    pub ride: Ride,
    /// The lidar on the ego's roof.
    pub lidar: Lidar,
    /// Simulation time (s).
    pub time: f64,
    /// Frames stepped.
    pub frame: u64,
    physics: Physics,
}

impl World {
    /// Builds the world of `scene` for episode seed `episode_seed`, the ego at its start.
    pub fn new(scene: &Scene, episode_seed: u64) -> World {
        let statics = static_primitives(scene);
        let traffic = traffic(scene, episode_seed);
        let e = &scene.spec.ego;
        let d0 = e.d.unwrap_or_else(|| scene.road.lane_center(e.lane));
        let (x, y) = scene.road.to_xy(e.start_s, d0);
        let ego =
            Vehicle::new(VehicleParams::default(), Pose2 { x, y, yaw: scene.road.center(e.start_s).heading }, 0.0);
        let ground = scene.ground();
        let ride_params = RideParams::default();
        let ride = resting(scene, road_plane(&ground, ego.state.pose, &ego.params, &ride_params));

        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let fixed = bodies.insert(RigidBodyBuilder::fixed());
        colliders.insert_with_parent(
            ColliderBuilder::cuboid(5000.0, 5000.0, 0.5)
                .translation(Vec3::new(0.0, 0.0, -0.5))
                .user_data(Class::Ground as u128),
            fixed,
            &mut bodies,
        );
        for p in &statics {
            colliders.insert_with_parent(collider_of(&p.shape).user_data(p.class as u128), fixed, &mut bodies);
        }
        let mut traffic_bodies = Vec::new();
        for v in &traffic {
            let body = bodies.insert(RigidBodyBuilder::kinematic_position_based());
            colliders.insert_with_parent(
                ColliderBuilder::cuboid((v.length / 2.0) as f32, (v.width / 2.0) as f32, (v.height / 2.0) as f32)
                    .user_data(Class::Vehicle as u128),
                body,
                &mut bodies,
            );
            traffic_bodies.push(body);
        }
        let p = ego.params;
        let ego_body = bodies.insert(RigidBodyBuilder::kinematic_position_based());
        // The body clears the ground by 5 cm so that resting on it is no contact.
        let ego_collider = colliders.insert_with_parent(
            ColliderBuilder::cuboid((p.length / 2.0) as f32, (p.width / 2.0) as f32, ((p.height - 0.05) / 2.0) as f32),
            ego_body,
            &mut bodies,
        );
        let physics = Physics {
            bodies,
            colliders,
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            islands: IslandManager::new(),
            pipeline: CollisionPipeline::new(),
            ego: ego_body,
            ego_collider,
            traffic: traffic_bodies,
        };
        let mut world = World {
            scene: scene.clone(),
            episode_seed,
            statics,
            traffic,
            ego,
            ground,
            ride_params,
            ride,
            lidar: Lidar::new(scene.lidar),
            time: 0.0,
            frame: 0,
            physics,
        };
        world.sync_physics();
        world
    }

    /// The frame period: one sweep (s).
    pub fn period(&self) -> f64 {
        self.lidar.config.period
    }

    /// The ego's ground-truth state.
    pub fn ego_state(&self) -> VehicleState {
        self.ego.state
    }

    /// The ego's rear axle in the Frenet frame (s, d).
    pub fn ego_frenet(&self) -> (f64, f64) {
        let p = self.ego.state.pose;
        self.scene.road.to_frenet(p.x, p.y)
    }

    /// Every traffic vehicle's state now.
    pub fn traffic_states(&self) -> Vec<TrafficState> {
        self.traffic.iter().map(|v| v.state(&self.scene.road, self.time)).collect()
    }

    /// The ego's body frame: the rear axle on the ground, with the ride's
    /// heave, roll and pitch.
    pub fn ego_body(&self) -> Pose3 {
        self.ride.body(self.ego.state.pose)
    }

    /// The lidar's true pose now.
    pub fn sensor_pose(&self) -> Pose3 {
        self.ego_body().offset([0.0, 0.0, self.lidar.config.mount_height])
    }

    /// Casts the sweep taken while the ego's body followed `path` from `t0`.
    pub fn sweep(&self, path: &[Pose3], t0: f64, frame: u64) -> Scan {
        self.lidar.sweep(&SweepInput {
            statics: &self.statics,
            traffic: &self.traffic,
            road: &self.scene.road,
            ground: &self.ground,
            ego_path: path,
            t0,
            frame,
            seeds: [self.scene.spec.seed, self.episode_seed],
        })
    }

    /// The sweep taken before the first step, standing at the start.
    pub fn initial_scan(&self) -> Scan {
        let p = self.ego_body();
        self.sweep(&[p, p], -self.period(), 0)
    }

    /// Advances one frame under `control`: ego and traffic move, the lidar
    /// sweeps meanwhile, and the ego's contacts are checked at the end.
    pub fn step(&mut self, control: Control) -> (Scan, StepEvents) {
        let dt = self.period();
        let h = dt / SUBSTEPS as f64;
        let mut path = Vec::with_capacity(SUBSTEPS + 1);
        path.push(self.ego_body());
        for _ in 0..SUBSTEPS {
            // The car in the plane, then its body on the suspension over the
            // ground now under its wheels.
            self.ego.step(control, h, 1);
            let st = self.ego.state;
            let plane = road_plane(&self.ground, st.pose, &self.ego.params, &self.ride_params);
            if self.scene.model().ride {
                self.ride.step(plane, st.accel, self.ego.lateral_accel(), h, &self.ride_params);
            } else {
                self.ride = resting(&self.scene, plane);
            }
            path.push(self.ego_body());
        }
        let scan = self.sweep(&path, self.time, self.frame + 1);
        self.time += dt;
        self.frame += 1;
        self.sync_physics();
        (scan, self.events())
    }

    /// Moves the kinematic bodies to the current time and refreshes rapier's
    /// broad phase.
    fn sync_physics(&mut self) {
        let ph = &mut self.physics;
        let road = &self.scene.road;
        for (v, &h) in self.traffic.iter().zip(&ph.traffic) {
            if let Shape::Cuboid { center, yaw, .. } = v.shape(road, self.time) {
                ph.bodies[h].set_position(Pose::from_parts(center, Quat::from_rotation_z(yaw)), true);
            }
        }
        // The body's box on the road's profile where its centre is (its own
        // pitch and heave do not matter for contacts).
        let c = self.ego.center();
        let z = road.height(road.to_frenet(c.x, c.y).0) + 0.05 + (self.ego.params.height - 0.05) / 2.0;
        ph.bodies[ph.ego].set_position(pose_of(c, z), true);
        ph.pipeline.step(
            0.0,
            &mut ph.islands,
            &mut ph.broad_phase,
            &mut ph.narrow_phase,
            &mut ph.bodies,
            &mut ph.colliders,
            &(),
            &(),
        );
    }

    /// What the ego's body overlaps now, and how near the traffic is.
    pub fn events(&self) -> StepEvents {
        let ph = &self.physics;
        let ego = &ph.colliders[ph.ego_collider];
        // Curbs are crossed, not hit; canopies hang above the car.
        let solid =
            |_: ColliderHandle, c: &Collider| !matches!(class_of(c), Class::Ground | Class::Sidewalk | Class::Canopy);
        let filter = QueryFilter::default().exclude_collider(ph.ego_collider).predicate(&solid);
        let qp =
            ph.broad_phase.as_query_pipeline(ph.narrow_phase.query_dispatcher(), &ph.bodies, &ph.colliders, filter);
        let contacts = qp.intersect_shape(*ego.position(), ego.shape()).map(|(_, c)| class_of(c)).collect();
        let traffic_clearance = ph
            .traffic
            .iter()
            .filter_map(|&h| {
                let co = &ph.colliders[ph.bodies[h].colliders()[0]];
                distance(ego.position(), ego.shape(), co.position(), co.shape()).ok().map(|d| d.distance as f64)
            })
            .reduce(f64::min);
        StepEvents { contacts, traffic_clearance }
    }

    /// The same sweep's rays cast through rapier's own query pipeline
    /// (`cast_ray_and_get_normal`, solid canopies, no noise): the reference
    /// the lidar benchmark compares against. Returns the ranges, 0 for none.
    pub fn rapier_sweep(&self) -> Vec<f32> {
        use rayon::prelude::*;
        let ph = &self.physics;
        let cfg = &self.lidar.config;
        let p = self.ego.state.pose;
        let ground = self.scene.road.height(self.scene.road.to_frenet(p.x, p.y).0);
        let origin = Vec3::new(p.x as f32, p.y as f32, (ground + cfg.mount_height) as f32);
        let cols: Vec<Vec<f32>> = (0..cfg.columns)
            .into_par_iter()
            .map(|c| {
                let qp = ph.broad_phase.as_query_pipeline(
                    ph.narrow_phase.query_dispatcher(),
                    &ph.bodies,
                    &ph.colliders,
                    QueryFilter::default().exclude_rigid_body(ph.ego),
                );
                let az = p.yaw + cfg.azimuth(c);
                (0..cfg.rings)
                    .map(|r| {
                        let e = cfg.elevation(r);
                        let dir = Vec3::new((e.cos() * az.cos()) as f32, (e.cos() * az.sin()) as f32, e.sin() as f32);
                        qp.cast_ray_and_get_normal(&Ray::new(origin, dir), cfg.max_range as f32, true)
                            .map_or(0.0, |(_, hit)| hit.time_of_impact)
                    })
                    .collect()
            })
            .collect();
        let mut out = vec![0.0; cfg.rays()];
        for (c, col) in cols.iter().enumerate() {
            for (r, &v) in col.iter().enumerate() {
                out[r * cfg.columns + c] = v;
            }
        }
        out
    }
}

/// The body at rest on the road's plane (height, roll, pitch), or level at
/// its height where the scene simulates no ride.
fn resting(scene: &Scene, [z, roll, pitch]: [f64; 3]) -> Ride {
    Ride::at_rest(if scene.model().ride { [z, roll, pitch] } else { [z, 0.0, 0.0] })
}
