//! The shipped scenarios, compiled into the binary: `quadlab run trot` works from any
//! directory and from an installed binary.

/// Name and text of every file in `scenarios/`.
pub const SCENARIOS: [(&str, &str); 12] = [
    ("bound", include_str!("../../scenarios/bound.toml")),
    ("gaits", include_str!("../../scenarios/gaits.toml")),
    ("pace", include_str!("../../scenarios/pace.toml")),
    ("push", include_str!("../../scenarios/push.toml")),
    ("rough", include_str!("../../scenarios/rough.toml")),
    ("slope", include_str!("../../scenarios/slope.toml")),
    ("stairs", include_str!("../../scenarios/stairs.toml")),
    ("stand", include_str!("../../scenarios/stand.toml")),
    ("trot", include_str!("../../scenarios/trot.toml")),
    (
        "trot_in_place",
        include_str!("../../scenarios/trot_in_place.toml"),
    ),
    (
        "trot_randomized",
        include_str!("../../scenarios/trot_randomized.toml"),
    ),
    ("turn", include_str!("../../scenarios/turn.toml")),
];

/// How shipped scenarios (like shipped models) are named in paths and messages.
pub const PREFIX: &str = crate::plant::mujoco::shipped::PREFIX;

/// The text of shipped scenario `name` (`trot` or `trot.toml`).
pub fn text(name: &str) -> Option<&'static str> {
    let name = name.strip_suffix(".toml").unwrap_or(name);
    SCENARIOS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The scenario's one-line description: its first comment line.
pub fn description(text: &str) -> &str {
    text.lines()
        .find_map(|l| l.strip_prefix('#'))
        .map(str::trim)
        .unwrap_or("")
}

/// The shipped names, comma-separated.
pub fn names() -> String {
    SCENARIOS.map(|(n, _)| n).join(", ")
}
