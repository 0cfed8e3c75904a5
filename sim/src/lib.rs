//! drbench's world: the scene schema, the road and its Frenet frame, the
//! rapier world, the VLP-16 ray caster, the ego vehicle and the traffic.

pub mod layout;
pub mod lidar;
pub mod road;
pub mod scene;
pub mod shapes;
pub mod traffic;
pub mod vehicle;
pub mod world;

pub use lidar::{Lidar, LidarConfig, Scan, SensorPose};
pub use road::Road;
pub use scene::{Scene, SceneError};
pub use shapes::{Class, Primitive, Shape};
pub use traffic::TrafficState;
pub use vehicle::{Control, Pose2, VehicleParams, VehicleState};
pub use world::{StepEvents, World};
