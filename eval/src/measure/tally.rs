//! What an episode counts besides the drift: progress along the road, the
//! distance driven (DRL), collisions, departures from the carriageway and
//! the clearance to traffic, step by step.

use sim::{Pose2, StepEvents, World};

/// The running counts of one episode.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    /// Arc length of the rear axle at the start (m).
    s_start: f64,
    /// Distance covered along the road (m), capped at the run length.
    pub progress_m: f64,
    /// Distance driven (m), up to the finish line if it was crossed.
    pub drl_m: f64,
    /// Simulated time at which the run length was covered.
    pub time_to_finish_s: Option<f64>,
    /// Onsets of contact with anything solid, and the classes touched.
    pub collisions: u32,
    /// Classes touched, in order of first contact.
    pub collision_classes: Vec<String>,
    in_contact: bool,
    /// Smallest distance from the body to a traffic vehicle (m).
    pub min_traffic_clearance_m: Option<f64>,
    /// Times the footprint left the carriageway, and the time off it (s).
    pub road_departures: u32,
    /// Time off the carriageway (s).
    pub time_off_road_s: f64,
    off_road: bool,
    /// Largest |d| of the rear axle (m).
    pub max_abs_d_m: f64,
}

/// Whether the episode goes on after a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Not finished yet.
    Continue,
    /// The run length was covered.
    Finished,
    /// The time limit, or a collision in a scene that stops on one.
    Cut,
}

impl Tally {
    /// Starts counting from the world as built.
    pub fn new(world: &World) -> Tally {
        Tally { s_start: world.ego_frenet().0, ..Tally::default() }
    }

    /// Counts the step that took the rear axle from `before` to where the
    /// world now has it, with the step's contacts and clearance.
    pub fn step(&mut self, world: &World, before: Pose2, events: &StepEvents) -> Verdict {
        let ego = &world.scene.spec.ego;
        let after = world.ego.state.pose;
        let step_len = (after.x - before.x).hypot(after.y - before.y);
        let (s_now, d_now) = world.ego_frenet();
        let new_progress = s_now - self.s_start;
        self.max_abs_d_m = self.max_abs_d_m.max(d_now.abs());

        let hit = !events.contacts.is_empty();
        if hit && !self.in_contact {
            self.collisions += 1;
            for c in &events.contacts {
                let name = c.name().to_string();
                if !self.collision_classes.contains(&name) {
                    self.collision_classes.push(name);
                }
            }
        }
        self.in_contact = hit;
        if let Some(c) = events.traffic_clearance {
            self.min_traffic_clearance_m = Some(self.min_traffic_clearance_m.map_or(c, |m| m.min(c)));
        }
        let half_width = world.scene.road.width / 2.0;
        let off = footprint_d(world).iter().any(|d| d.abs() > half_width);
        if off && !self.off_road {
            self.road_departures += 1;
        }
        self.off_road = off;
        if off {
            self.time_off_road_s += world.period();
        }

        if new_progress >= ego.run_length {
            // Count only the part of the last step up to the finish line.
            let frac =
                ((ego.run_length - self.progress_m) / (new_progress - self.progress_m).max(1e-9)).clamp(0.0, 1.0);
            self.drl_m += frac * step_len;
            self.progress_m = ego.run_length;
            self.time_to_finish_s = Some(world.time - world.period() * (1.0 - frac));
            return Verdict::Finished;
        }
        self.drl_m += step_len;
        self.progress_m = new_progress;
        if world.time >= ego.time_limit() - 1e-9 || (hit && ego.stop_on_collision) {
            Verdict::Cut
        } else {
            Verdict::Continue
        }
    }
}

/// Signed lateral offsets of the body's four corners.
fn footprint_d(world: &World) -> [f64; 4] {
    let c = world.ego.center();
    let (hl, hw) = (world.ego.params.length / 2.0, world.ego.params.width / 2.0);
    let (s, co) = c.yaw.sin_cos();
    [(hl, hw), (hl, -hw), (-hl, hw), (-hl, -hw)]
        .map(|(a, b)| world.scene.road.to_frenet(c.x + co * a - s * b, c.y + s * a + co * b).1)
}
