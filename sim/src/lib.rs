//! drbench's world: the scene schema, the road and its Frenet frame, the
//! rapier world, the VLP-16 ray caster, the ego vehicle and the traffic.

#![warn(missing_docs)]

pub mod beam;
pub mod ground;
pub mod layout;
pub mod lidar;
pub mod profile;
pub mod ride;
pub mod road;
pub mod scan;
pub mod scene;
pub mod sensor;
pub mod shapes;
pub mod traffic;
pub mod vehicle;
pub mod world;

pub use lidar::Lidar;
pub use road::Road;
pub use scan::{Scan, SensorPose};
pub use scene::{Scene, SceneError};
pub use sensor::LidarConfig;
pub use shapes::{Class, Primitive, Shape};
pub use traffic::TrafficState;
pub use vehicle::{Control, Pose2, Pose3, VehicleParams, VehicleState};
pub use world::{StepEvents, World};
