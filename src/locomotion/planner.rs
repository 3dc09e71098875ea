//! The leg planner: ties the gait, the footholds and the swing paths into the MPC's
//! per-tick inputs (contact schedule `C(i)`, levers `ϑ(i)`) and, every physics step, into
//! the legs' joint torques (stance `−Jᵀ f`, swing Cartesian PD).

use crate::model::legs;
use nalgebra::Vector3;

use super::contact::{ContactSource, ContactTracker, LegContact};
use super::dynamics::{feedforward, swing_feedforward, LegDynamicsSettings};
use super::foothold::{raibert, BodyMotion, FootholdSettings};
use super::gait::{switch_time, Gait};
use super::legs::{clamp_torques, stance_torques};
use super::swing::{swing_point, swing_torques, FootVelocity, SwingSettings};
use crate::model::srb::{self, leg_force, Forces, Levers, State, NLEGS, P, V};
use crate::plant::terrain::Terrain;
use crate::plant::{LegCommand, RobotState, NJOINTS};

/// What one planner tick decides for the legs until the next: the reference's motion the
/// leg-dynamics feed-forward plans the joints' speeds for, the feet's touchdown targets, and
/// where each foot's swing starts. [`LegPlanner::horizon`] makes it from the last one;
/// [`LegPlanner::command`] marks the lift-offs in it at the physics step they happen; the
/// telemetry draws the swings from it. The leg planner itself keeps none of these.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LegPlan {
    /// The reference's CoM velocity now (world frame, m/s).
    pub velocity_des: Vector3<f64>,
    /// The reference's angular velocity now (world frame, rad/s).
    pub omega_des: Vector3<f64>,
    /// Touchdown targets of the feet (world, m).
    pub touchdown: [Vector3<f64>; NLEGS],
    /// Where each foot was at its last scheduled lift-off (world, m): its swing path's start.
    pub liftoff: [Vector3<f64>; NLEGS],
    /// Whether each leg was scheduled in stance at the last physics step.
    pub was_stance: [bool; NLEGS],
}

impl LegPlan {
    /// The plan before the first tick: standing still on the feet of `state`, touching down
    /// where they are.
    pub fn at_rest(state: &RobotState) -> Self {
        let feet = std::array::from_fn(|leg| state.feet[leg].position);
        Self {
            touchdown: feet,
            liftoff: feet,
            was_stance: [true; NLEGS],
            ..Self::default()
        }
    }
}

/// Per-leg planning state.
#[derive(Clone, Debug)]
pub struct LegPlanner {
    gait: Gait,
    gait_start: f64,
    footholds: FootholdSettings,
    swing: SwingSettings,
    dynamics: LegDynamicsSettings,
    terrain: Terrain,
    torque_limits: [[f64; 2]; NJOINTS],
    /// Hip positions in the body frame relative to the CoM (x, y only).
    hip_offsets: [Vector3<f64>; NLEGS],
    contacts: ContactTracker,
    /// A gait change asked for and not yet in force: when, the gait and its start time.
    next_gait: Option<(f64, Gait, f64)>,
}

/// The body motion the footholds are planned for.
/// One horizon stage of one leg, for [`LegPlanner::stage_foothold`].
#[derive(Clone, Copy)]
struct Stage {
    /// Whether the schedule has the leg in stance.
    stance: bool,
    /// The stage's middle (gait time, s).
    t_mid: f64,
    /// Gait time now (s).
    now: f64,
}

/// The MPC's contact schedule and foot levers over the horizon, one entry per stage
/// (reused tick after tick).
#[derive(Clone, Debug, Default)]
pub struct Schedule {
    /// Which feet stand at each stage.
    pub contacts: Vec<[bool; NLEGS]>,
    /// Each foot's lever from the CoM at each stage (m, world).
    pub levers: Vec<Levers>,
}

/// What the body is asked to do: now and over the horizon.
#[derive(Clone, Copy, Debug)]
pub struct Desired<'a> {
    /// The desired state now (i = 0).
    pub now: &'a State,
    /// The desired states of the horizon (i = 1..n).
    pub horizon: &'a [State],
}

fn body_motion(state: &RobotState, desired: &Desired) -> BodyMotion {
    BodyMotion {
        com: state.com_position,
        velocity: state.com_velocity,
        velocity_des: srb::block(desired.now, V),
        yaw: state.euler.z,
        yaw_rate_des: desired.now[srb::OMEGA + 2],
    }
}

impl LegPlanner {
    /// A planner for `gait` starting at time `gait_start`, clamping joint torques to
    /// `torque_limits` (`[min, max]` per joint, leg-major, N·m: the model's motor ranges);
    /// the hips' offsets are taken from the robot's nominal stance `state` (feet under the
    /// hips).
    pub fn new(
        gait: Gait,
        gait_start: f64,
        footholds: FootholdSettings,
        swing: SwingSettings,
        dynamics: LegDynamicsSettings,
        torque_limits: [[f64; 2]; NJOINTS],
        state: &RobotState,
    ) -> Self {
        let hip_offsets = std::array::from_fn(|leg| {
            let d = state.rotation.transpose() * (state.feet[leg].position - state.com_position);
            Vector3::new(d.x, d.y, 0.0)
        });
        Self {
            gait,
            gait_start,
            footholds,
            swing,
            dynamics,
            terrain: Terrain::default(),
            torque_limits,
            hip_offsets,
            contacts: ContactTracker::new(ContactSource::Schedule),
            next_gait: None,
        }
    }

    /// The same planner with its contact state from `source`.
    pub fn with_contacts(mut self, source: ContactSource) -> Self {
        self.contacts = ContactTracker::new(source);
        self
    }

    /// The legs' first stage of a physics step at `t`: a pending gait change put in force
    /// once its time has come, and the schedule reconciled with the feet's sensors in
    /// `state`. [`LegPlanner::horizon`] and [`LegPlanner::command`] of the same step act on
    /// what it returns; they change nothing in the planner.
    pub fn sense(&mut self, state: &RobotState, t: f64) -> [LegContact; NLEGS] {
        self.advance_gait(t);
        let sensed = std::array::from_fn(|leg| state.feet[leg].contact);
        self.contacts
            .update(self.stance(t), self.swing_progress(t), sensed)
    }

    /// The same planner over `terrain`: footholds on the ground under them, off step edges.
    pub fn on_terrain(mut self, terrain: Terrain) -> Self {
        self.terrain = terrain;
        self
    }

    /// A flat-ground foothold (`z = ground_height + foot_radius`) moved off step edges (by
    /// the foot's radius plus 2 cm) and raised onto the terrain.
    fn on_ground(&self, foothold: Vector3<f64>) -> Vector3<f64> {
        if self.terrain.is_flat() {
            return foothold;
        }
        let margin = self.footholds.foot_radius + 0.02;
        let (x, y) = self.terrain.off_edges(foothold.x, foothold.y, margin);
        Vector3::new(x, y, foothold.z + self.terrain.height(x, y))
    }

    /// The height of a foot's centre resting on the ground at `(x, y)` (world, m).
    pub fn rest_height(&self, x: f64, y: f64) -> f64 {
        self.footholds.ground_height + self.footholds.foot_radius + self.terrain.height(x, y)
    }

    /// The motor ranges the stance torques are clamped to, `[min, max]` per joint (N·m).
    pub fn torque_limits(&self) -> &[[f64; 2]; NJOINTS] {
        &self.torque_limits
    }

    /// The gait.
    pub fn gait(&self) -> &Gait {
        &self.gait
    }

    /// Changes to `gait`, asked for at `t`: it takes over at the first instant from `t` on
    /// at which neither gait has a leg in mid-swing ([`switch_time`]), which is returned.
    /// Until then (and over a horizon that reaches past it) the planner keeps the old gait.
    pub fn change_gait(&mut self, t: f64, gait: Gait) -> f64 {
        let (at, start) = switch_time(&self.gait, self.gait_start, &gait, t);
        self.next_gait = Some((at, gait, start));
        at
    }

    /// Puts a pending gait change in force once its time has come.
    fn advance_gait(&mut self, t: f64) {
        if self
            .next_gait
            .as_ref()
            .is_some_and(|(at, _, _)| t >= at - 1e-9)
        {
            let (_, gait, start) = self.next_gait.take().expect("checked above");
            self.gait = gait;
            self.gait_start = start;
        }
    }

    /// Scheduled stance of every leg at time `t`.
    pub fn stance(&self, t: f64) -> [bool; NLEGS] {
        std::array::from_fn(|leg| self.gait.in_stance(leg, t - self.gait_start))
    }

    /// Each leg's phase in its gait cycle at time `t`, in [0, 1) (stance first, for the
    /// gait's duty).
    pub fn phase(&self, t: f64) -> [f64; NLEGS] {
        std::array::from_fn(|leg| self.gait.phase(leg, t - self.gait_start))
    }

    /// Progress of each leg through its swing at time `t` (`None` in stance).
    pub fn swing_progress(&self, t: f64) -> [Option<f64>; NLEGS] {
        std::array::from_fn(|leg| self.gait.swing_progress(leg, t - self.gait_start))
    }

    /// Progress of each leg through its scheduled stance at time `t` (`None` in swing).
    pub fn stance_progress(&self, t: f64) -> [Option<f64>; NLEGS] {
        std::array::from_fn(|leg| self.gait.stance_progress(leg, t - self.gait_start))
    }

    /// The swing path of `leg` under `plan`, `samples + 1` points (world), as the foot
    /// tracks it; empty when the leg is in stance at `t`.
    pub fn swing_path(
        &self,
        leg: usize,
        plan: &LegPlan,
        t: f64,
        samples: usize,
    ) -> Vec<Vector3<f64>> {
        if self.gait.swing_progress(leg, t - self.gait_start).is_none() {
            return Vec::new();
        }
        let end = self.swing_end(leg, plan);
        (0..=samples)
            .map(|i| {
                self.swing_at(plan, leg, &end, i as f64 / samples as f64)
                    .position
            })
            .collect()
    }

    /// Where `leg`'s swing ends under `plan`: its touchdown target pushed `touchdown_depth`
    /// into the ground.
    fn swing_end(&self, leg: usize, plan: &LegPlan) -> Vector3<f64> {
        let mut end = plan.touchdown[leg];
        end.z -= self.swing.touchdown_depth;
        end
    }

    /// The swing path's point at progress `s` from `plan`'s lift-off to `end`.
    fn swing_at(
        &self,
        plan: &LegPlan,
        leg: usize,
        end: &Vector3<f64>,
        s: f64,
    ) -> super::swing::SwingPoint {
        let duration = self.gait.swing_time();
        swing_point(&plan.liftoff[leg], end, self.swing.height, s, duration)
    }

    /// The MPC's contact schedule and levers over `n` steps of `delta` from time `t`, for the
    /// `desired` motion and the step's sensed `legs` ([`LegPlanner::sense`]), into `out`
    /// (reused), and the legs' plan that follows `last`: the touchdown targets of the
    /// swinging legs re-planned, the others' and the lift-offs kept.
    pub fn horizon(
        &self,
        state: &RobotState,
        desired: &Desired,
        last: &LegPlan,
        legs: &[LegContact; NLEGS],
        (t, delta): (f64, f64),
        out: &mut Schedule,
    ) -> LegPlan {
        let Schedule {
            contacts: schedule,
            levers,
        } = out;
        let x_des = desired.horizon;
        let n = x_des.len();
        let tg = t - self.gait_start;
        let body = body_motion(state, desired);
        let mut plan = LegPlan {
            velocity_des: srb::block(desired.now, V),
            omega_des: state.rotation * srb::block(desired.now, srb::OMEGA),
            ..last.clone()
        };
        for leg in 0..NLEGS {
            if !self.gait.in_stance(leg, tg) {
                let ttd = self.gait.time_to_touchdown(leg, tg);
                plan.touchdown[leg] = self.foothold(&body, leg, ttd);
            }
        }
        self.gait.schedule_into(tg, delta, n, schedule);
        // An early foot is a stance foot until the schedule's next stance begins (which it
        // then continues).
        for leg in (0..NLEGS).filter(|&leg| legs[leg] == LegContact::Early) {
            for stage in schedule.iter_mut().take_while(|c| !c[leg]) {
                stage[leg] = true;
            }
        }
        // The stance the foot is on the ground for now (its start time), if any: its stages
        // use the foot's position as the lever.
        let planted: [Option<f64>; NLEGS] = std::array::from_fn(|leg| match legs[leg] {
            LegContact::Stance => Some(self.gait.stance_start(leg, tg)),
            LegContact::Early => Some(tg + self.gait.time_to_touchdown(leg, tg)),
            LegContact::Swing => None,
        });
        levers.clear();
        levers.extend((0..n).map(|i| {
            let com = if i == 0 {
                state.com_position
            } else {
                srb::block(&x_des[i - 1], P)
            };
            let t_mid = tg + (i as f64 + 0.5) * delta;
            std::array::from_fn(|leg| {
                let stage = Stage {
                    stance: schedule[i][leg],
                    t_mid,
                    now: tg,
                };
                let foot = match self.stage_foothold(state, &body, leg, stage, planted[leg]) {
                    Some(foot) => foot,
                    None => plan.touchdown[leg],
                };
                foot - com
            })
        }));
        plan
    }

    /// The Raibert foothold of `leg` for a touchdown `ttd` from now, on the ground.
    fn foothold(&self, body: &BodyMotion, leg: usize, ttd: f64) -> Vector3<f64> {
        let stance_time = self.gait.stance_time();
        self.on_ground(raibert(
            &self.footholds,
            body,
            &self.hip_offsets[leg],
            ttd,
            stance_time,
        ))
    }

    /// Where `leg`'s foot is during one horizon stage: its touchdown target while it
    /// swings (`None`: the plan's); its position while it stands on the stance it is planted
    /// for (`planted`: that stance's start) or before its scheduled stance (an early foot);
    /// else its Raibert foothold for that stance.
    fn stage_foothold(
        &self,
        state: &RobotState,
        body: &BodyMotion,
        leg: usize,
        stage: Stage,
        planted: Option<f64>,
    ) -> Option<Vector3<f64>> {
        let same = |a: f64, b: f64| a == b || (a - b).abs() < 1e-9;
        if !stage.stance {
            return None;
        }
        if !self.gait.in_stance(leg, stage.t_mid) {
            // An early foot's stages before its scheduled stance.
            return Some(state.feet[leg].position);
        }
        let start = self.gait.stance_start(leg, stage.t_mid);
        Some(if planted.is_some_and(|s| same(s, start)) {
            state.feet[leg].position
        } else {
            self.foothold(body, leg, (start - stage.now).max(0.0))
        })
    }

    /// The legs' command for one physics step of length `dt` from time `t` under the last
    /// tick's `plan` and the step's sensed `legs` ([`LegPlanner::sense`]): stance legs exert
    /// `forces`, swing legs track their paths; a leg whose scheduled stance ended since the
    /// last step has its lift-off marked in `plan`.
    pub fn command(
        &self,
        state: &RobotState,
        legs: &[LegContact; NLEGS],
        forces: &Forces,
        plan: &mut LegPlan,
        (t, dt): (f64, f64),
    ) -> LegCommand {
        let tg = t - self.gait_start;
        let scheduled = self.stance(t);
        let mut command = LegCommand {
            stance: legs.map(LegContact::bears_load),
            ..LegCommand::default()
        };
        let swing_time = self.gait.swing_time();
        for leg in 0..NLEGS {
            let foot = &state.feet[leg];
            if plan.was_stance[leg] && !scheduled[leg] {
                plan.liftoff[leg] = foot.position;
            }
            plan.was_stance[leg] = scheduled[leg];
            let tau = if command.stance[leg] {
                let f = leg_force(forces, leg);
                command
                    .forces
                    .fixed_rows_mut::<3>(legs::start(leg))
                    .copy_from(&f);
                command.swing_targets[leg] = foot.position;
                stance_torques(&foot.jacobian, &f)
                    + feedforward(
                        &self.dynamics,
                        state,
                        leg,
                        &plan.velocity_des,
                        &plan.omega_des,
                    )
            } else {
                let lead = self.swing.lead / swing_time.max(1e-9);
                let s = self
                    .gait
                    .swing_progress(leg, tg)
                    .map_or(1.0, |s| (s + lead).min(1.0));
                let end = self.swing_end(leg, plan);
                let target = self.swing_at(plan, leg, &end, s);
                let s_next = (s + dt / swing_time.max(1e-9)).min(1.0);
                command.swing_targets[leg] = self.swing_at(plan, leg, &end, s_next).position;
                let foot_velocity = match self.swing.foot_velocity {
                    FootVelocity::World => foot.velocity,
                    FootVelocity::Encoders => {
                        let qd =
                            Vector3::from_fn(|k, _| state.joint_velocities[legs::index(leg, k)]);
                        foot.jacobian * qd
                            + plan.velocity_des
                            + plan.omega_des.cross(&(foot.position - state.com_position))
                    }
                };
                swing_torques(
                    &self.swing,
                    &foot.jacobian,
                    &foot.position,
                    &foot_velocity,
                    &target,
                    &swing_feedforward(
                        &self.dynamics,
                        state,
                        leg,
                        &target.velocity,
                        &plan.velocity_des,
                        &plan.omega_des,
                    ),
                )
            };
            let limits = &self.torque_limits[legs::range(leg)];
            let tau = clamp_torques(tau, limits.try_into().expect("three joints per leg"));
            command.torques[legs::range(leg)].copy_from_slice(tau.as_slice());
        }
        command
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Matrix3;

    use super::*;
    use crate::model::srb::NLEGS;

    /// The drawn swing path is the tracked one: at the swing's last physics step the swing
    /// target is the path's last point (before, the drawing went to the touchdown target
    /// while the foot tracked it `touchdown_depth` lower).
    #[test]
    fn the_drawn_swing_path_ends_where_the_tracked_one_does() {
        let mut state = RobotState {
            com_position: Vector3::new(0.0, 0.0, 0.26),
            rotation: Matrix3::identity(),
            ..Default::default()
        };
        for (leg, (x, y)) in [(0.18, -0.13), (0.18, 0.13), (-0.18, -0.13), (-0.18, 0.13)]
            .into_iter()
            .enumerate()
        {
            state.feet[leg].position = Vector3::new(x, y, 0.02);
            state.feet[leg].jacobian = Matrix3::identity();
        }
        let gait = Gait::built_in("trot").unwrap();
        let mut legs = LegPlanner::new(
            gait.clone(),
            0.0,
            FootholdSettings::default(),
            SwingSettings::default(),
            LegDynamicsSettings::default(),
            [[-33.5, 33.5]; NJOINTS],
            &state,
        );
        let x_des = crate::model::srb::state(
            state.com_position,
            Vector3::zeros(),
            Vector3::new(0.5, 0.0, 0.0),
            Vector3::zeros(),
        );
        let dt = 0.002;
        // Leg 0 (FR) swings in the trot's second half-period; plan at its lift-off and step
        // through to one step before its touchdown.
        let swing_leg = (0..NLEGS).find(|&l| !gait.in_stance(l, 0.0)).unwrap_or(0);
        let t0 = (0..1000)
            .map(|k| k as f64 * dt)
            .find(|&t| gait.swing_progress(swing_leg, t).is_some_and(|s| s < 0.05))
            .unwrap();
        let mut schedule = Schedule::default();
        let desired = Desired {
            now: &x_des,
            horizon: &[x_des; 4],
        };
        let last = LegPlan::at_rest(&state);
        let sensed = legs.sense(&state, t0);
        let mut plan = legs.horizon(&state, &desired, &last, &sensed, (t0, 0.03), &mut schedule);
        let forces = Forces::zeros();
        let t_end = t0 + gait.swing_time();
        let mut t = t0;
        let mut last_target = Vector3::zeros();
        let mut path = Vec::new();
        while t + dt < t_end - 1e-9 {
            path = legs.swing_path(swing_leg, &plan, t, 20);
            let sensed = legs.sense(&state, t);
            last_target = legs
                .command(&state, &sensed, &forces, &mut plan, (t, dt))
                .swing_targets[swing_leg];
            t += dt;
        }
        let end = *path.last().unwrap();
        // One physics step short of the end of a 0.2 s swing: within 0.1 mm of the path's
        // end, where the old drawing was `touchdown_depth` (1 cm) off.
        assert!((end - last_target).norm() < 1e-4, "{end} vs {last_target}");
        let depth = SwingSettings::default().touchdown_depth;
        assert!((end.z - (plan.touchdown[swing_leg].z - depth)).abs() < 1e-12);
    }
}
