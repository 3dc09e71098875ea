//! Actuation latency as a plant wrapper: a leg command reaches the wrapped plant a fixed
//! number of physics steps after it was sent.

use std::collections::VecDeque;

use nalgebra::Vector3;

use super::visual::{BodyPose, Visual};
use super::{LegCommand, Plant, PlantError, RobotState};
use crate::model::params::SrbParams;

/// Delays every command by `ticks` physics steps; until the first one arrives the plant
/// gets a zero-torque all-stance command.
pub struct Delayed<P> {
    inner: P,
    ticks: usize,
    queue: VecDeque<LegCommand>,
}

impl<P: Plant> Delayed<P> {
    /// Wraps `inner` with a latency of `ticks` physics steps (0 passes commands through).
    pub fn new(inner: P, ticks: usize) -> Self {
        Self {
            inner,
            ticks,
            queue: VecDeque::with_capacity(ticks + 1),
        }
    }
}

impl<P: Plant> Plant for Delayed<P> {
    fn state(&self) -> &RobotState {
        self.inner.state()
    }

    fn timestep(&self) -> f64 {
        self.inner.timestep()
    }

    fn srb_params(&self) -> &SrbParams {
        self.inner.srb_params()
    }

    fn step(&mut self, command: &LegCommand) -> Result<(), PlantError> {
        if self.ticks == 0 {
            return self.inner.step(command);
        }
        self.queue.push_back(command.clone());
        if self.queue.len() > self.ticks {
            let due = self.queue.pop_front().expect("the queue is not empty");
            self.inner.step(&due)
        } else {
            self.inner.step(&LegCommand {
                stance: [true; 4],
                ..Default::default()
            })
        }
    }

    fn set_external_force(&mut self, force: Vector3<f64>, point: Vector3<f64>) {
        self.inner.set_external_force(force, point);
    }

    fn visual(&self) -> Visual {
        self.inner.visual()
    }

    fn body_poses(&self) -> Vec<BodyPose> {
        self.inner.body_poses()
    }
}
