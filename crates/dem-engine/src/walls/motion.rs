//! Prescribed wall kinematics: translation at constant velocity, removal.

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

/// A wall's prescribed motion: it translates at `velocity` between
/// `start_time` and `stop_time`, and stops existing at `removal_time`.
///
/// The furrow opener is `velocity = (1, 0, 0)`; the lateral wall of the
/// collapse test is either removed at once (`removal_time`) or lifted
/// (`velocity = (0, 0, v)` from `start_time`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WallMotion {
    /// Velocity while moving (m/s). Default: zero.
    pub velocity: Vec3,
    /// Time the motion starts (s). Default: 0.
    pub start_time: f64,
    /// Time the motion stops (s). Default: never.
    pub stop_time: Option<f64>,
    /// Time from which the wall no longer exists (s). Default: never.
    pub removal_time: Option<f64>,
}

impl Default for WallMotion {
    fn default() -> Self {
        Self { velocity: Vec3::zeros(), start_time: 0.0, stop_time: None, removal_time: None }
    }
}

impl WallMotion {
    /// Displacement from the reference position at time `t` (m).
    pub fn displacement(&self, t: f64) -> Vec3 {
        let end = self.stop_time.map_or(t, |s| t.min(s));
        self.velocity * (end - self.start_time).max(0.0)
    }

    /// Velocity at time `t` (m/s).
    pub fn velocity_at(&self, t: f64) -> Vec3 {
        let moving = t >= self.start_time && self.stop_time.is_none_or(|s| t < s);
        if moving {
            self.velocity
        } else {
            Vec3::zeros()
        }
    }

    /// Whether the wall exists at time `t`.
    pub fn active(&self, t: f64) -> bool {
        self.removal_time.is_none_or(|r| t < r)
    }
}
