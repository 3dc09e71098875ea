//! Every scenario key of the sections below, declared once (the run's in `run.rs`, the
//! robot stack's in `robot.rs`): its unit, its doc, and either its range and the value it is
//! read from (a number; the default is the default scenario's, scaled where `scaled.rs` has
//! a rule for it) or its default as written (a value its type checks: a name, a flag, a
//! path; its default is written here by hand). [`check`] checks the ranges; [`tables`]
//! writes the key tables of `scenarios/README.md` (a test fails when that file is stale;
//! `QUADLAB_BLESS=1` rewrites it). The other sections (the critic, estimator, commands,
//! pushes, mismatch) keep their tables and checks by their types. The controller's ranges
//! are the MPC's own ([`crate::control::mpc::ranges`]), which its settings check for
//! callers outside a scenario too.

mod robot;
mod run;

use super::scaled::rule_of;
use super::Scenario;
use crate::range::{Bounds, RangeError};

/// One scenario key.
pub struct Key {
    /// Its dotted path (`swing.kp`).
    pub path: &'static str,
    /// Its unit (`—`: none).
    pub unit: &'static str,
    /// What it does.
    pub doc: &'static str,
    /// Its value.
    pub value: Value,
}

/// What kind of value a key holds.
pub enum Value {
    /// A real number inside `bounds`, read by `get`; `required` keys have no default.
    Real {
        /// The key's value in a scenario.
        get: fn(&Scenario) -> f64,
        /// Its allowed values.
        bounds: Bounds,
        /// Whether a scenario must set it.
        required: bool,
    },
    /// Three real numbers, each inside `bounds`, read by `get`.
    Real3 {
        /// The key's value in a scenario.
        get: fn(&Scenario) -> [f64; 3],
        /// Each entry's allowed values.
        bounds: Bounds,
    },
    /// A whole number in `min..=max`, read by `get` (its type rejects fractions and NaN).
    Integer {
        /// The key's value in a scenario.
        get: fn(&Scenario) -> u64,
        /// Its smallest allowed value.
        min: u64,
        /// Its largest allowed value.
        max: u64,
    },
    /// A value its type checks; the default as the docs give it.
    Typed {
        /// The default, as written.
        default: &'static str,
    },
}

/// The sections whose keys are declared here, by path prefix (`""`: the top level; its
/// marker in `scenarios/README.md` says `top level`).
pub const SECTIONS: [&str; 12] = [
    "",
    "controller",
    "plant",
    "gait",
    "termination",
    "reference",
    "footholds",
    "swing",
    "leg_dynamics",
    "randomize",
    "terrain",
    "output",
];

/// Every key of [`SECTIONS`]: the run's (top level, controller, randomize, terrain, output)
/// and the robot stack's (plant, gait, termination, reference, footholds, swing, legs).
pub fn all() -> impl Iterator<Item = &'static Key> {
    run::KEYS.iter().chain(robot::KEYS)
}

/// Checks every real key's range: the first out of its range, as a [`RangeError`].
pub fn check(s: &Scenario) -> Result<(), RangeError> {
    for key in all() {
        match &key.value {
            Value::Real { get, bounds, .. } => bounds.check(key.path, key.unit, get(s))?,
            Value::Real3 { get, bounds } => {
                let v = get(s);
                if !v.iter().all(|x| bounds.contains(*x)) {
                    let range = format!("each in {}", bounds.in_unit(key.unit));
                    return Err(RangeError::new(key.path, range, format!("{v:?}")));
                }
            }
            Value::Integer { get, min, max } => {
                let v = get(s);
                if !(*min..=*max).contains(&v) {
                    return Err(RangeError::new(key.path, format!("{min}..={max}"), v));
                }
            }
            Value::Typed { .. } => {}
        }
    }
    Ok(())
}

/// Sections inside declared ones whose keys are not declared here (their types check them,
/// their tables are written by hand).
pub const UNDECLARED: [&str; 1] = ["controller.critic"];

/// The section of `path` and its name there: the longest of [`SECTIONS`] and [`UNDECLARED`]
/// it lies in (`""`: the top level) and the rest (`randomize.initial.yaw`: `randomize`,
/// `initial.yaw`).
pub fn section_of(path: &str) -> (&'static str, &str) {
    SECTIONS
        .iter()
        .chain(&UNDECLARED)
        .filter(|s| !s.is_empty())
        .filter_map(|s| Some((*s, path.strip_prefix(s)?.strip_prefix('.')?)))
        .max_by_key(|(s, _)| s.len())
        .unwrap_or(("", path))
}

/// `x` as the docs write it: `5e-4` below 0.001, else as Rust prints it (`0.03`, `200`).
fn short(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// The key table of `section` (markdown: key, unit, default, meaning).
pub fn table(section: &str) -> String {
    // Every key but `duration` has a default.
    let defaults: Scenario = toml::from_str("duration = 1.0").expect("the defaults parse");
    let mut out = String::from("| key | unit | default | meaning |\n|---|---|---|---|\n");
    for key in all().filter(|k| section_of(k.path).0 == section) {
        let name = section_of(key.path).1;
        let (default, meaning) = match &key.value {
            Value::Typed { default } => (default.to_string(), key.doc.to_string()),
            Value::Real3 { get, bounds } => {
                let [x, y, z] = get(&defaults);
                (
                    format!("`[{x}, {y}, {z}]`"),
                    format!("{}, each in {}", key.doc, bounds.interval()),
                )
            }
            Value::Integer { get, min, max } => (
                get(&defaults).to_string(),
                format!("{}, {min}..={max}", key.doc),
            ),
            Value::Real {
                get,
                bounds,
                required,
            } => {
                let value = short(get(&defaults));
                let default = match (required, rule_of(key.path)) {
                    (true, _) => "required".to_string(),
                    (false, None) => value.to_string(),
                    (false, Some(rule)) => match rule.factor() {
                        Some(factor) => format!("{value}, scaled {factor}"),
                        None => format!("the model's (A1: {value})"),
                    },
                };
                (default, format!("{}, {}", key.doc, bounds.interval()))
            }
        };
        out += &format!("| `{name}` | {} | {default} | {meaning} |\n", key.unit);
    }
    out
}

/// `readme` with the table right after each `<!-- keys: SECTION -->` marker (its `|` lines)
/// replaced by [`table`] of that section (`top level`: the keys outside any section); an
/// unknown section is an error naming it.
pub fn tables(readme: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut lines = readme.split_inclusive('\n').peekable();
    while let Some(line) = lines.next() {
        out += line;
        let Some(section) = line
            .trim()
            .strip_prefix("<!-- keys: ")
            .and_then(|rest| rest.strip_suffix(" -->"))
        else {
            continue;
        };
        let section = if section == "top level" { "" } else { section };
        if !SECTIONS.contains(&section) {
            return Err(format!("no keys are declared for the section {section:?}"));
        }
        while lines.next_if(|l| l.starts_with('|')).is_some() {}
        out += &table(section);
    }
    Ok(out)
}
