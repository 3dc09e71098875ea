//! Rust values as Python dicts of float64 numpy arrays.

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadlab::plant::RobotState;

use crate::value_error;

/// A robot state: time, CoM, trunk pose and velocities, joints, and per foot (quadlab's
/// order FR, FL, RR, RL) position, velocity, ground force and contact.
pub fn robot_state<'py>(py: Python<'py>, s: &RobotState) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let vec3 = |v: &nalgebra::Vector3<f64>| PyArray1::from_slice(py, v.as_slice());
    d.set_item("time", s.time)?;
    d.set_item("com_position", vec3(&s.com_position))?;
    d.set_item("com_velocity", vec3(&s.com_velocity))?;
    d.set_item("trunk_position", vec3(&s.trunk_position))?;
    d.set_item("trunk_velocity", vec3(&s.trunk_velocity))?;
    d.set_item(
        "trunk_quaternion",
        PyArray1::from_slice(py, &s.trunk_quaternion),
    )?;
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|r| (0..3).map(|c| s.rotation[(r, c)]).collect())
        .collect();
    d.set_item(
        "rotation",
        PyArray2::from_vec2(py, &rows).map_err(value_error)?,
    )?;
    d.set_item("euler", vec3(&s.euler))?;
    d.set_item("omega_body", vec3(&s.omega_body))?;
    d.set_item(
        "joint_positions",
        PyArray1::from_slice(py, &s.joint_positions),
    )?;
    d.set_item(
        "joint_velocities",
        PyArray1::from_slice(py, &s.joint_velocities),
    )?;
    let per_foot = |f: &dyn Fn(&quadlab::plant::FootState) -> nalgebra::Vector3<f64>| {
        let rows: Vec<Vec<f64>> = s
            .feet
            .iter()
            .map(|foot| f(foot).iter().copied().collect())
            .collect();
        PyArray2::from_vec2(py, &rows).map_err(value_error)
    };
    d.set_item("foot_positions", per_foot(&|f| f.position)?)?;
    d.set_item("foot_velocities", per_foot(&|f| f.velocity)?)?;
    d.set_item("foot_forces", per_foot(&|f| f.force)?)?;
    let contacts: Vec<f64> = s
        .feet
        .iter()
        .map(|f| f64::from(u8::from(f.contact)))
        .collect();
    d.set_item("contacts", PyArray1::from_slice(py, &contacts))?;
    Ok(d)
}

/// Copies `src` into the caller's array `dst` of the same length; an error names `who`.
pub fn copy_into<T: numpy::Element + Copy>(
    who: &str,
    dst: &Bound<'_, PyArray1<T>>,
    src: &[T],
) -> PyResult<()> {
    let mut dst = dst.readwrite();
    let slice = dst
        .as_slice_mut()
        .map_err(|e| value_error(format!("{who}: {e}")))?;
    if slice.len() != src.len() {
        return Err(value_error(format!(
            "{who}: an array of {} for {} values",
            slice.len(),
            src.len()
        )));
    }
    slice.copy_from_slice(src);
    Ok(())
}
