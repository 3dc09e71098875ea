//! One step of perception: sensors (or the truth) → base estimate → the nominal model's
//! state, the controller's whole view of the robot.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::kf::{FootMeasurement, Kf};
use super::{complete, of_truth, Accuracy, EstimatorKind, EstimatorSettings};
use crate::model::rotation::{euler_zyx, unwrap_near};
use crate::plant::terrain::Terrain;
use crate::plant::{BaseState, Plant, PlantError, RobotModel, RobotState};

/// The controller's perception of the robot.
pub struct Perception {
    settings: EstimatorSettings,
    /// The nominal model (none: the plant's state is the nominal model's already).
    model: Option<Box<dyn RobotModel>>,
    kf: Option<Kf>,
    /// The controller's map of the ground.
    terrain: Terrain,
    /// The nominal feet's radii (m): how high a planted foot's centre stands.
    radii: [f64; 4],
    contact_threshold: f64,
    gravity: f64,
    dt: f64,
    view: RobotState,
    yaw: f64,
    accuracy: Accuracy,
}

impl Perception {
    /// Perception of `plant` under `settings`, on the controller's map of the ground
    /// `terrain`; a foot is in contact while its force exceeds `contact_threshold` (N).
    /// `kf` needs the plant's sensors and its model.
    pub fn new(
        settings: &EstimatorSettings,
        plant: &dyn Plant,
        terrain: Terrain,
        contact_threshold: f64,
    ) -> Result<Self, PlantError> {
        let model = plant.nominal_model()?;
        if settings.kind == EstimatorKind::Kf {
            if model.is_none() {
                return Err(PlantError::InvalidInput {
                    what: "estimator",
                    detail: "estimator.kind = \"kf\" needs plant.kind = \"mujoco\" (the rigid-body plant has no legs to measure)".into(),
                });
            }
            plant.sensors()?;
        }
        let radii = model.as_ref().map_or([0.0; 4], |m| m.foot_radii());
        Ok(Self {
            settings: settings.clone(),
            model,
            kf: None,
            terrain,
            radii,
            contact_threshold,
            gravity: plant.srb_params().gravity,
            dt: plant.timestep(),
            view: RobotState::default(),
            yaw: plant.state().euler.z,
            accuracy: Accuracy::default(),
        })
    }

    /// The nominal model at the plant's start state `truth` (the robot starts where it
    /// believes it does): what the leg stack and the reference are set up from.
    pub fn start(&mut self, truth: &RobotState) -> RobotState {
        match &mut self.model {
            None => truth.clone(),
            Some(model) => {
                let mut view = RobotState::default();
                of_truth(model.as_mut(), truth, &mut view);
                view
            }
        }
    }

    /// The controller's view of the robot now. `truth` is the plant's state (read for
    /// `ground_truth`, and scored against); `stance` each leg's progress through its
    /// scheduled stance (`None` in swing); `normal` draws the sensors' noise.
    pub fn perceive(
        &mut self,
        plant: &dyn Plant,
        truth: &RobotState,
        stance: &[Option<f64>; 4],
        normal: &mut dyn FnMut() -> f64,
    ) -> Result<&RobotState, PlantError> {
        match (&mut self.model, self.settings.kind) {
            (None, _) => self.view.clone_from(truth),
            // The nominal model is the plant's own robot: its state at the true base and
            // joints is the truth, with the Euler angles of its own rotation (the truth's yaw
            // comes unwrapped), so evaluating it would give these very numbers.
            (Some(model), EstimatorKind::GroundTruth) if model.matches_plant() => {
                self.view.clone_from(truth);
                self.view.euler = euler_zyx(&truth.rotation);
            }
            (Some(model), EstimatorKind::GroundTruth) => {
                of_truth(model.as_mut(), truth, &mut self.view)
            }
            (Some(_), EstimatorKind::Kf) => self.filter(plant, truth, stance, normal)?,
        }
        self.yaw = unwrap_near(self.view.euler.z, self.yaw);
        self.view.euler.z = self.yaw;
        Ok(&self.view)
    }

    /// Scores the controller's final view (after any observation noise) against the truth.
    pub fn score(&mut self, seen: &RobotState, truth: &RobotState) {
        self.accuracy.record(seen, truth);
    }

    /// The estimator's errors so far.
    pub fn accuracy(&self) -> &Accuracy {
        &self.accuracy
    }

    /// The Kalman filter's step: predict with the IMU, evaluate the nominal model at the
    /// prediction, correct with the legs' kinematics, and shift the view by the correction
    /// (positions and velocities are exact translations of a free-floating model; its bias
    /// forces do not depend on the trunk's position or linear velocity).
    fn filter(
        &mut self,
        plant: &dyn Plant,
        truth: &RobotState,
        stance: &[Option<f64>; 4],
        normal: &mut dyn FnMut() -> f64,
    ) -> Result<(), PlantError> {
        let mut s = plant.sensors()?;
        self.settings.noise.corrupt(&mut s, normal);
        let [w, x, y, z] = s.orientation;
        let q = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
        let contact = s.foot_forces.map(|f| f > self.contact_threshold);
        let mut base = BaseState {
            time: s.time,
            position: truth.trunk_position,
            quaternion: [q.w, q.i, q.j, q.k],
            velocity: Vector3::zeros(),
            omega_body: s.gyro,
            joint_positions: s.joint_positions,
            joint_velocities: s.joint_velocities,
        };
        let mut trust = [0.0; 4];
        if let Some(kf) = &mut self.kf {
            trust = kf.trust(s.time, stance, &contact);
            let a = q * s.accelerometer - Vector3::new(0.0, 0.0, self.gravity);
            kf.predict(&a, self.dt, &trust);
            base.position = kf.position();
            base.velocity = kf.velocity();
        }
        let model = self.model.as_mut().expect("kf runs on a model");
        let force = s.foot_forces.map(|f| Vector3::new(0.0, 0.0, f));
        complete(model.as_mut(), &base, &contact, &force, &mut self.view);
        let view = &mut self.view;
        let relative = view
            .feet
            .each_ref()
            .map(|f| f.position - view.trunk_position);
        let Some(kf) = &mut self.kf else {
            // The first step: the filter starts at the trunk's start pose (the odometry's
            // origin), its velocity unknown.
            self.kf = Some(Kf::new(self.settings.kf.clone(), base.position, &relative));
            return Ok(());
        };
        // A planted foot rolls: its centre, which the filter's foot states are, moves at
        // `ω_foot × ρ n` (the centre's velocity less its lowest point's).
        kf.roll_feet(
            &view
                .feet
                .each_ref()
                .map(|f| (f.velocity - f.ground_velocity) * self.dt),
        );
        let (terrain, radii) = (&self.terrain, &self.radii);
        let feet = std::array::from_fn(|i| {
            let f = kf.foot(i);
            FootMeasurement {
                relative: relative[i],
                velocity: base.velocity - view.feet[i].ground_velocity,
                ground: terrain.height(f.x, f.y) + radii[i],
                trust: trust[i],
            }
        });
        kf.update(&feet);
        let dp = kf.position() - base.position;
        let dv = kf.velocity() - base.velocity;
        view.com_position += dp;
        view.trunk_position += dp;
        view.com_velocity += dv;
        view.trunk_velocity += dv;
        for foot in view.feet.iter_mut() {
            foot.position += dp;
            foot.velocity += dv;
            foot.ground_velocity += dv;
        }
        Ok(())
    }
}
