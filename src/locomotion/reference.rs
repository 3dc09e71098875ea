//! The body reference: desired SRB states `x_des(i)` over the horizon from a velocity
//! command.
//!
//! The command (forward `v_x` and lateral `v_y` speed in the heading frame, yaw rate `ω_z`,
//! CoM height `h`) is first rate-limited (`|Δv| ≤ a_max δ`, `|Δω_z| ≤ α_max δ`) so a step in
//! the command does not jolt the plan. A reference pose `(p_ref, ψ_ref)` starts at the
//! robot's state and is integrated with the filtered command; it is kept on a leash (within
//! `max_lead` of the CoM and `max_yaw_lead` of the yaw) so a robot that lags is not pulled
//! by a runaway target. Then, for i = 1..N,
//!
//! ```text
//! ψ_des,i = ψ_ref + ω_z i δ,     p_des,i = p_ref + Σ_{j≤i} Rz(ψ_des,j) (v_x, v_y, 0) δ,  z = h
//! Θ_des,i = (0, 0, ψ_des,i),    v_des,i = Rz(ψ_des,i) (v_x, v_y, 0),   ω_des = (0, 0, ω_z)
//! ```

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::model::rotation::rot_z;
use crate::model::srb::{self, State, P, THETA, V};
use crate::plant::terrain::Terrain;

/// A velocity command.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// Forward speed in the heading frame (m/s).
    pub vx: f64,
    /// Lateral speed in the heading frame, left positive (m/s).
    pub vy: f64,
    /// Yaw rate, counter-clockwise positive (rad/s).
    pub yaw_rate: f64,
    /// CoM height above the ground (m).
    pub height: f64,
}

/// Reference settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReferenceSettings {
    /// Linear acceleration limit of the command filter (m/s²).
    pub max_acceleration: f64,
    /// Yaw acceleration limit of the command filter (rad/s²).
    pub max_yaw_acceleration: f64,
    /// Height rate limit (m/s).
    pub max_height_rate: f64,
    /// Largest distance of the reference pose from the CoM along the heading (m).
    pub max_lead: f64,
    /// Largest distance of the reference pose from the CoM across the heading (m).
    pub max_lateral_lead: f64,
    /// Largest yaw difference of the reference pose from the trunk (rad).
    pub max_yaw_lead: f64,
    /// Largest difference of the reference velocity from the measured one, per axis of the
    /// heading frame (m/s): after a push the reference starts near the velocity the robot
    /// has and returns to the command at `max_acceleration`, instead of asking for the
    /// command at once.
    pub max_velocity_lead: f64,
}

impl Default for ReferenceSettings {
    fn default() -> Self {
        Self {
            max_acceleration: 2.0,
            max_yaw_acceleration: 4.0,
            max_height_rate: 0.2,
            max_lead: 0.05,
            max_lateral_lead: 0.05,
            max_yaw_lead: 0.2,
            max_velocity_lead: 0.4,
        }
    }
}

/// The rate-limited command and the integrated reference pose.
#[derive(Clone, Debug)]
pub struct Reference {
    settings: ReferenceSettings,
    terrain: Terrain,
    filtered: Command,
    position: Vector3<f64>,
    yaw: f64,
    /// The feet's nominal positions relative to the CoM in the heading frame (m): where the
    /// body's height above uneven ground is measured.
    footprint: [[f64; 2]; 4],
}

fn step_toward(current: f64, target: f64, max_step: f64) -> f64 {
    current + (target - current).clamp(-max_step, max_step)
}

impl Reference {
    /// A reference starting at the robot's state `x` with the command `start` (normally
    /// at rest, at the current height).
    pub fn new(settings: ReferenceSettings, x: &State, start: Command) -> Self {
        Self {
            settings,
            terrain: Terrain::default(),
            filtered: start,
            position: srb::block(x, P),
            yaw: x[THETA + 2],
            footprint: [[0.0; 2]; 4],
        }
    }

    /// The same reference over `terrain`: the CoM height is kept above the mean ground
    /// height under the four feet's nominal positions `footprint` (relative to the CoM in
    /// the heading frame, m: the robot's own, from its model at the start pose), and its
    /// vertical velocity follows it.
    pub fn on_terrain(mut self, terrain: Terrain, footprint: [[f64; 2]; 4]) -> Self {
        self.terrain = terrain;
        self.footprint = footprint;
        self
    }

    /// Mean terrain height under the nominal feet of a body at `p` with heading `yaw`.
    fn ground(&self, p: &Vector3<f64>, yaw: f64) -> f64 {
        if self.terrain.is_flat() {
            return 0.0;
        }
        let r = rot_z(yaw);
        self.footprint
            .iter()
            .map(|[x, y]| {
                let q = p + r * Vector3::new(*x, *y, 0.0);
                self.terrain.height(q.x, q.y)
            })
            .sum::<f64>()
            / self.footprint.len() as f64
    }

    /// The filtered command.
    pub fn command(&self) -> &Command {
        &self.filtered
    }

    /// Advances the filter and the reference pose by `delta` toward `target`, leashed to the
    /// robot's current state `x`.
    pub fn advance(&mut self, target: &Command, x: &State, delta: f64) {
        let s = &self.settings;
        let f = &mut self.filtered;
        f.vx = step_toward(f.vx, target.vx, s.max_acceleration * delta);
        f.vy = step_toward(f.vy, target.vy, s.max_acceleration * delta);
        let measured = rot_z(self.yaw).transpose() * srb::block(x, V);
        let leash = s.max_velocity_lead;
        f.vx = f.vx.clamp(measured.x - leash, measured.x + leash);
        f.vy = f.vy.clamp(measured.y - leash, measured.y + leash);
        f.yaw_rate = step_toward(f.yaw_rate, target.yaw_rate, s.max_yaw_acceleration * delta);
        f.height = step_toward(f.height, target.height, s.max_height_rate * delta);
        self.yaw += f.yaw_rate * delta;
        self.position += rot_z(self.yaw) * Vector3::new(f.vx, f.vy, 0.0) * delta;
        // Leash, per axis of the heading frame, so a lag along the path does not drag the
        // reference sideways.
        let com = srb::block(x, P);
        let heading = rot_z(self.yaw);
        let mut lead = heading.transpose() * (self.position - com);
        lead.x = lead.x.clamp(-s.max_lead, s.max_lead);
        lead.y = lead.y.clamp(-s.max_lateral_lead, s.max_lateral_lead);
        lead.z = 0.0;
        self.position = com + heading * lead;
        let yaw = x[THETA + 2];
        self.yaw = yaw + (self.yaw - yaw).clamp(-s.max_yaw_lead, s.max_yaw_lead);
        self.position.z = f.height;
    }

    /// The desired state now (i = 0).
    pub fn current(&self) -> State {
        self.state_at(self.position, self.yaw)
    }

    fn state_at(&self, p: Vector3<f64>, yaw: f64) -> State {
        let c = &self.filtered;
        let mut v = rot_z(yaw) * Vector3::new(c.vx, c.vy, 0.0);
        let ground = self.ground(&p, yaw);
        if !self.terrain.is_flat() {
            // d(ground)/dt along the velocity, by a central difference over ±5 cm.
            let speed = v.norm();
            if speed > 1e-9 {
                let d = v / speed * 0.05;
                v.z = (self.ground(&(p + d), yaw) - self.ground(&(p - d), yaw)) / 0.1 * speed;
            }
        }
        srb::state(
            Vector3::new(p.x, p.y, c.height + ground),
            Vector3::new(0.0, 0.0, yaw),
            v,
            Vector3::new(0.0, 0.0, c.yaw_rate),
        )
    }

    /// `x_des(i)` for i = 1..=n at step `delta`.
    pub fn horizon(&self, delta: f64, n: usize) -> Vec<State> {
        let mut out = Vec::with_capacity(n);
        self.horizon_into(delta, n, &mut out);
        out
    }

    /// [`Reference::horizon`] into a reused vector.
    pub fn horizon_into(&self, delta: f64, n: usize, out: &mut Vec<State>) {
        let c = &self.filtered;
        let mut p = self.position;
        let mut yaw = self.yaw;
        out.clear();
        out.extend((1..=n).map(|_| {
            yaw += c.yaw_rate * delta;
            p += rot_z(yaw) * Vector3::new(c.vx, c.vy, 0.0) * delta;
            self.state_at(p, yaw)
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at_rest() -> State {
        srb::state(
            Vector3::new(1.0, 2.0, 0.25),
            Vector3::new(0.0, 0.0, 0.5),
            Vector3::zeros(),
            Vector3::zeros(),
        )
    }

    #[test]
    fn a_step_in_the_command_is_rate_limited() {
        let x = at_rest();
        let start = Command {
            vx: 0.0,
            vy: 0.0,
            yaw_rate: 0.0,
            height: 0.25,
        };
        // A robot that keeps up: its measured velocity is the reference's.
        let mut x = x;
        let mut r = Reference::new(ReferenceSettings::default(), &x, start);
        let target = Command { vx: 1.0, ..start };
        r.advance(&target, &x, 0.03);
        assert!((r.command().vx - 0.06).abs() < 1e-12);
        let heading = rot_z(x[THETA + 2]);
        for _ in 0..100 {
            x.fixed_rows_mut::<3>(V)
                .copy_from(&(heading * Vector3::new(r.command().vx, 0.0, 0.0)));
            r.advance(&target, &x, 0.03);
        }
        assert_eq!(r.command().vx, 1.0);
    }

    #[test]
    fn the_reference_velocity_stays_near_the_measured_one() {
        let mut x = at_rest();
        let settings = ReferenceSettings::default();
        let lead = settings.max_velocity_lead;
        let cmd = Command {
            vx: 1.0,
            vy: 0.0,
            yaw_rate: 0.0,
            height: 0.25,
        };
        // A robot that stands still holds the reference within the lead of rest.
        let mut r = Reference::new(settings, &x, cmd);
        r.advance(&cmd, &x, 0.03);
        assert!((r.command().vx - lead).abs() < 1e-12, "{}", r.command().vx);
        // Pushed sideways to 1.5 m/s (heading 0.5 rad): the reference starts at 1.5 − lead
        // and returns toward the command's 0 at the acceleration limit.
        let heading = rot_z(x[THETA + 2]);
        x.fixed_rows_mut::<3>(V)
            .copy_from(&(heading * Vector3::new(1.0, 1.5, 0.0)));
        r.advance(&cmd, &x, 0.03);
        assert!(
            (r.command().vy - (1.5 - lead)).abs() < 1e-12,
            "{}",
            r.command().vy
        );
        x.fixed_rows_mut::<3>(V)
            .copy_from(&(heading * Vector3::new(1.0, 0.0, 0.0)));
        r.advance(&cmd, &x, 0.03);
        assert!((r.command().vy - lead).abs() < 1e-12, "{}", r.command().vy);
    }

    #[test]
    fn the_horizon_follows_the_heading_and_yaw_rate() {
        let x = at_rest();
        let cmd = Command {
            vx: 0.5,
            vy: 0.0,
            yaw_rate: 0.4,
            height: 0.25,
        };
        let r = Reference::new(ReferenceSettings::default(), &x, cmd);
        let h = r.horizon(0.03, 10);
        assert_eq!(h.len(), 10);
        let last = h[9];
        assert!((last[THETA + 2] - (0.5 + 0.4 * 0.3)).abs() < 1e-12);
        // Moving along the heading (yaw ≈ 0.5–0.62 rad): both x and y grow.
        assert!(last[0] > 1.0 && last[1] > 2.0);
        let travelled = ((last[0] - 1.0).powi(2) + (last[1] - 2.0).powi(2)).sqrt();
        assert!((travelled - 0.15).abs() < 1e-3, "{travelled}");
        assert_eq!(last[2], 0.25);
    }

    #[test]
    fn the_leash_keeps_the_reference_near_a_lagging_robot() {
        let x = at_rest();
        let cmd = Command {
            vx: 1.0,
            vy: 0.0,
            yaw_rate: 0.0,
            height: 0.25,
        };
        let mut r = Reference::new(ReferenceSettings::default(), &x, cmd);
        for _ in 0..100 {
            r.advance(&cmd, &x, 0.03);
        }
        let lead = srb::block(&r.current(), P) - srb::block(&x, P);
        // Heading 0.5 rad: the lead is along the heading, clamped to `max_lead`.
        let max = ReferenceSettings::default().max_lead;
        assert!((lead.xy().norm() - max).abs() < 1e-9, "{lead}");
        assert!((lead.y.atan2(lead.x) - 0.5).abs() < 1e-9);
    }
}
