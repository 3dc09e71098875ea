//! Terrain added to the MuJoCo scene at load: the scene's MJCF text gets the terrain's geoms
//! (boxes for ramps and steps, a heightfield for rough ground) before `</worldbody>`, and is
//! compiled from memory with the files it includes.

use std::fmt::Write;
use std::path::Path;

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::MjVfs;

use super::shipped;
use super::shipped::LoadError;
use crate::plant::terrain::{Terrain, TerrainKind};

/// Thickness of a ramp slab (m).
const SLAB: f64 = 0.1;

/// `(assets, worldbody geoms)` of the terrain, as MJCF text.
fn geoms(t: &Terrain) -> (String, String) {
    let mut assets = String::new();
    let mut world = String::new();
    let w = t.half_width;
    let style =
        r#"contype="1" conaffinity="1" condim="3" friction="0.8 0.02 0.01" rgba="0.45 0.5 0.55 1""#;
    let add_box = |world: &mut String, name: &str, x0: f64, x1: f64, top: f64| {
        let _ = writeln!(
            world,
            r#"    <geom name="{name}" type="box" pos="{} 0 {}" size="{} {w} {}" {style}/>"#,
            0.5 * (x0 + x1),
            0.5 * top,
            0.5 * (x1 - x0),
            0.5 * top
        );
    };
    match t.kind {
        TerrainKind::Flat => {}
        TerrainKind::Steps => {
            let (d, n) = (t.steps_depth, t.steps_count);
            for i in 0..n {
                let x0 = t.start + i as f64 * d;
                let top = t.steps_height * (i + 1) as f64;
                add_box(&mut world, &format!("terrain_up{i}"), x0, x0 + d, top);
            }
            let landing = t.start + n as f64 * d;
            add_box(
                &mut world,
                "terrain_landing",
                landing,
                landing + t.top_length,
                t.steps_height * n as f64,
            );
            for i in 0..n.saturating_sub(1) {
                let x0 = landing + t.top_length + i as f64 * d;
                let top = t.steps_height * (n - 1 - i) as f64;
                add_box(&mut world, &format!("terrain_down{i}"), x0, x0 + d, top);
            }
        }
        TerrainKind::Slope => {
            let theta = t.slope_deg.to_radians();
            let (l, top) = (t.slope_length, t.top_length);
            let rise = l * theta.tan();
            let half = 0.5 * l / theta.cos();
            // A slab whose top face is the ramp: its centre sits half a thickness below the
            // ramp's midpoint, along the slab's normal; oriented by a quaternion (a scene's
            // `compiler angle` may be degrees or radians).
            let (nx, nz) = (-theta.sin(), theta.cos());
            for (name, mid_x, pitch, normal_x) in [
                ("terrain_ramp_up", t.start + 0.5 * l, -theta, nx),
                ("terrain_ramp_down", t.start + 1.5 * l + top, theta, -nx),
            ] {
                let _ = writeln!(
                    world,
                    r#"    <geom name="{name}" type="box" pos="{} 0 {}" quat="{} 0 {} 0" size="{half} {w} {}" {style}/>"#,
                    mid_x - 0.5 * SLAB * normal_x,
                    0.5 * rise - 0.5 * SLAB * nz,
                    (0.5 * pitch).cos(),
                    (0.5 * pitch).sin(),
                    0.5 * SLAB
                );
            }
            if top > 0.0 {
                add_box(
                    &mut world,
                    "terrain_top",
                    t.start + l,
                    t.start + l + top,
                    rise,
                );
            }
        }
        TerrainKind::Rough => {
            let (ncol, nrow) = t.grid();
            let field = t.field();
            let lo = field.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = field.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let span = (hi - lo).max(1e-9);
            let mut elevation = String::with_capacity(field.len() * 8);
            // MuJoCo's first heightfield row is at +y (image order); ours is at −y.
            for r in (0..nrow).rev() {
                for v in &field[r * ncol..(r + 1) * ncol] {
                    let _ = write!(elevation, "{:.6} ", (v - lo) / span);
                }
            }
            let _ = writeln!(
                assets,
                r#"    <hfield name="terrain_rough" nrow="{nrow}" ncol="{ncol}" size="{} {w} {span} 0.05" elevation="{}"/>"#,
                0.5 * t.rough_length,
                elevation.trim_end()
            );
            let _ = writeln!(
                world,
                r#"    <geom name="terrain_rough" type="hfield" hfield="terrain_rough" pos="{} 0 {lo}" {style}/>"#,
                t.start + 0.5 * t.rough_length
            );
        }
    }
    (assets, world)
}

impl super::MujocoPlant {
    /// Height of the first static surface below `(x, y, 5 m)` (a ray cast; the robot's own
    /// geoms count too, so probe away from it), or `None` if there is none.
    pub fn surface_height(&mut self, x: f64, y: f64) -> Option<f64> {
        let top = 5.0;
        let (geom, distance) =
            self.data
                .ray(&[x, y, top], &[0.0, 0.0, -1.0], None, true, None, None);
        geom.map(|_| top - distance)
    }
}

/// `scene` (MJCF text) with `terrain` added.
pub(super) fn scene_text(scene: &str, terrain: &Terrain) -> Result<String, LoadError> {
    let (assets, world) = geoms(terrain);
    let end = scene.rfind("</worldbody>").ok_or(LoadError::Scene(
        "the scene has no <worldbody> to add terrain to",
    ))?;
    let mut text = format!("{}{world}  {}", &scene[..end], &scene[end..]);
    if !assets.is_empty() {
        let at = text.find("<worldbody").ok_or(LoadError::Scene(
            "the scene has no <worldbody> to add terrain to",
        ))?;
        text.insert_str(at, &format!("<asset>\n{assets}  </asset>\n\n  "));
    }
    Ok(text)
}

/// Compiles the scene at `path` (shipped or on disk) with `terrain` added; the files it
/// includes come from the shipped set or from the scene's folder.
pub(super) fn load(path: &Path, terrain: &Terrain) -> Result<MjModel, LoadError> {
    let shipped_name = path
        .to_str()
        .and_then(|p| p.strip_prefix(shipped::PREFIX))
        .map(str::to_string);
    let (mut vfs, name, scene) = match shipped_name {
        Some(name) => {
            let text = shipped::FILES
                .iter()
                .find(|(f, _)| *f == name)
                .map(|(_, t)| t.to_string())
                .ok_or_else(|| LoadError::file(&name)("no such shipped file"))?;
            (shipped::vfs_without(Some(&name))?, name, text)
        }
        None => {
            let mut vfs = MjVfs::new();
            let text = std::fs::read_to_string(path)
                .map_err(LoadError::file(&path.display().to_string()))?;
            let dir = path.parent().unwrap_or(Path::new("."));
            let name = path
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("scene.xml")
                .to_string();
            let folder = dir.display().to_string();
            for entry in std::fs::read_dir(dir)
                .map_err(LoadError::file(&folder))?
                .flatten()
            {
                let p = entry.path();
                let file = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
                if file != name && p.extension().is_some_and(|e| e == "xml") {
                    let bytes = std::fs::read(&p).map_err(LoadError::file(file))?;
                    vfs.add_from_buffer(file, &bytes)
                        .map_err(LoadError::file(file))?;
                }
            }
            (vfs, name, text)
        }
    };
    let text = scene_text(&scene, terrain)?;
    vfs.add_from_buffer(&name, text.as_bytes())
        .map_err(LoadError::file(&name))?;
    MjModel::from_xml_vfs(&name, &vfs).map_err(|e| LoadError::Compile(e.into()))
}
