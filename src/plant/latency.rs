//! Actuation latency as a plant wrapper: a leg command reaches the wrapped plant a fixed
//! number of physics steps after it was sent.

use std::collections::VecDeque;

use nalgebra::Vector3;

use super::visual::{BodyPose, Visual};
use super::{LegCommand, Plant, PlantError, RobotModel, RobotState, Sensors};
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

    fn sensors(&self) -> Result<Sensors, PlantError> {
        self.inner.sensors()
    }

    fn nominal_model(&self) -> Result<Option<Box<dyn RobotModel>>, PlantError> {
        self.inner.nominal_model()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::SrbParams;

    /// A plant that only records the first torque of every command it is stepped with.
    struct Recorder {
        state: RobotState,
        params: SrbParams,
        seen: Vec<f64>,
    }

    impl Plant for Recorder {
        fn state(&self) -> &RobotState {
            &self.state
        }
        fn timestep(&self) -> f64 {
            0.002
        }
        fn srb_params(&self) -> &SrbParams {
            &self.params
        }
        fn step(&mut self, command: &LegCommand) -> Result<(), PlantError> {
            self.seen.push(command.torques[0]);
            Ok(())
        }
        fn set_external_force(&mut self, _: Vector3<f64>, _: Vector3<f64>) {}
        fn visual(&self) -> Visual {
            Visual::default()
        }
        fn body_poses(&self) -> Vec<BodyPose> {
            Vec::new()
        }
    }

    fn delayed(ticks: usize) -> Vec<f64> {
        let inner = Recorder {
            state: RobotState::default(),
            params: SrbParams {
                mass: 1.0,
                inertia: nalgebra::Matrix3::identity(),
                gravity: 9.81,
            },
            seen: Vec::new(),
        };
        let mut plant = Delayed::new(inner, ticks);
        for k in 1..=5 {
            let mut c = LegCommand::default();
            c.torques[0] = k as f64;
            plant.step(&c).unwrap();
        }
        plant.inner.seen
    }

    #[test]
    fn commands_arrive_the_given_number_of_steps_late() {
        assert_eq!(delayed(0), [1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(delayed(2), [0.0, 0.0, 1.0, 2.0, 3.0]);
        assert_eq!(delayed(9), [0.0; 5]);
    }
}
