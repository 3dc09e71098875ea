//! The summary metrics a study tabulates, read from the typed [`Summary`] (a renamed field
//! is a compile error here, not an empty column).

use crate::sim::metrics::{Status, Summary};

/// One metric's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A real number.
    Real(f64),
    /// A count.
    Count(usize),
    /// How the run ended.
    Status(Status),
}

impl Value {
    /// The number, for statistics (a status counts 1 when completed).
    pub fn number(&self) -> f64 {
        match self {
            Value::Real(v) => *v,
            Value::Count(n) => *n as f64,
            Value::Status(s) => (*s == Status::Completed) as u8 as f64,
        }
    }

    /// As JSON.
    pub fn json(&self) -> serde_json::Value {
        match self {
            Value::Real(v) => serde_json::json!(v),
            Value::Count(n) => serde_json::json!(n),
            Value::Status(s) => serde_json::to_value(s).unwrap_or_default(),
        }
    }

    /// As a CSV cell (numbers as JSON writes them: `1.0`, not `1`; empty when not finite).
    pub fn cell(&self) -> String {
        match self {
            Value::Real(v) if !v.is_finite() => String::new(),
            Value::Status(s) => self
                .json()
                .as_str()
                .map(str::to_string)
                .unwrap_or_else(|| format!("{s:?}")),
            other => other.json().to_string(),
        }
    }
}

type Getter = fn(&Summary) -> Value;

/// Every metric, in column order: name and how to read it.
const METRICS: [(&str, Getter); 29] = [
    ("status", |s| Value::Status(s.status)),
    ("sim_time_s", |s| Value::Real(s.sim_time_s)),
    ("distance_m", |s| Value::Real(s.distance_m)),
    ("mean_forward_speed_mps", |s| {
        Value::Real(s.mean_forward_speed_mps)
    }),
    ("rms_roll_deg", |s| Value::Real(s.rms_roll_deg)),
    ("rms_pitch_deg", |s| Value::Real(s.rms_pitch_deg)),
    ("rms_height_error_m", |s| Value::Real(s.rms_height_error_m)),
    ("accumulated_running_cost", |s| {
        Value::Real(s.accumulated_running_cost)
    }),
    ("mean_running_cost", |s| Value::Real(s.mean_running_cost)),
    ("mpc_solve_ms_mean", |s| Value::Real(s.mpc_solve_ms_mean)),
    ("solver_fallbacks", |s| Value::Count(s.solver_fallbacks)),
    ("riccati_fallbacks", |s| Value::Count(s.riccati_fallbacks)),
    ("wall_time_s", |s| Value::Real(s.wall_time_s)),
    ("mean_lateral_speed_mps", |s| {
        Value::Real(s.mean_lateral_speed_mps)
    }),
    ("mean_yaw_rate_rps", |s| Value::Real(s.mean_yaw_rate_rps)),
    ("qp_iterations_mean", |s| Value::Real(s.qp_iterations_mean)),
    ("mpc_ticks", |s| Value::Count(s.mpc_ticks)),
    ("critic_weight_change", |s| {
        Value::Real(s.critic.as_ref().map_or(f64::NAN, |c| c.weight_change))
    }),
    ("critic_td_residual_final", |s| {
        Value::Real(s.critic.as_ref().map_or(f64::NAN, |c| c.td_residual))
    }),
    ("critic_updates", |s| {
        Value::Count(s.critic.as_ref().map_or(0, |c| c.updates))
    }),
    ("stance_without_contact_fraction", |s| {
        Value::Real(s.stance_without_contact_fraction)
    }),
    ("force_without_contact_ns", |s| {
        Value::Real(s.force_without_contact_ns)
    }),
    ("estimator_velocity_rms_mps", |s| {
        Value::Real(s.estimator_velocity_rms_mps)
    }),
    ("estimator_position_drift_m", |s| {
        Value::Real(s.estimator_position_drift_m)
    }),
    ("estimator_height_rms_m", |s| {
        Value::Real(s.estimator_height_rms_m)
    }),
    ("tracking_vx_mps", |s| tracked(s, 0)),
    ("tracking_vy_mps", |s| tracked(s, 1)),
    ("tracking_yaw_rate_rps", |s| tracked(s, 2)),
    ("tracking_max_error", |s| {
        Value::Real(s.tracking.as_ref().map_or(f64::NAN, |t| {
            t.relative_error()
                .into_iter()
                .flatten()
                .fold(f64::NAN, f64::max)
        }))
    }),
];

/// Axis `axis` of the velocity measured over the tracking window (NaN without one).
fn tracked(s: &Summary, axis: usize) -> Value {
    Value::Real(s.tracking.as_ref().map_or(f64::NAN, |t| t.measured[axis]))
}

/// The metric names, in column order.
pub const NAMES: [&str; METRICS.len()] = {
    let mut names = [""; METRICS.len()];
    let mut i = 0;
    while i < METRICS.len() {
        names[i] = METRICS[i].0;
        i += 1;
    }
    names
};

/// Every metric of `summary`, in column order.
pub fn all(summary: &Summary) -> Vec<(&'static str, Value)> {
    METRICS.iter().map(|(n, get)| (*n, get(summary))).collect()
}

/// The reader of metric `name`.
pub fn by_name(name: &str) -> Option<Getter> {
    METRICS.iter().find(|(n, _)| *n == name).map(|(_, g)| *g)
}
