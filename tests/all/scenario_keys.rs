//! The scenario keys declared once (`quadlab::scenario::keys`): the key tables of
//! `scenarios/README.md` are generated from the declarations, every key of those sections
//! is declared, and every real key's range is checked with the error naming it.

use std::collections::BTreeSet;
use std::path::Path;

use quadlab::scenario::keys::{all, section_of, tables, Value, SECTIONS};
use quadlab::scenario::{keys_of, Scenario};

const README: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/README.md");

#[test]
fn the_readme_key_tables_are_the_declarations() {
    let text = std::fs::read_to_string(README).unwrap();
    let generated = tables(&text).unwrap();
    if std::env::var_os("QUADLAB_BLESS").is_some() {
        std::fs::write(README, &generated).unwrap();
        return;
    }
    assert!(
        generated == text,
        "scenarios/README.md's key tables are stale: rerun this test with QUADLAB_BLESS=1"
    );
    assert_eq!(
        tables("<!-- keys: plnt -->\n").unwrap_err(),
        "no keys are declared for the section \"plnt\""
    );
    for section in SECTIONS {
        assert!(
            text.contains(&format!(
                "<!-- keys: {} -->",
                if section.is_empty() {
                    "top level"
                } else {
                    section
                }
            )),
            "no table marker for {section:?}"
        );
    }
}

#[test]
fn every_key_of_the_declared_sections_is_declared() {
    let s = Scenario::parse("duration = 1.0", Path::new("defaults.toml"), &[]).unwrap();
    let table = toml::Table::try_from(&s).unwrap();
    let keys = keys_of(&table);
    let declared: BTreeSet<&str> = all().map(|k| k.path).collect();
    // A key is in a declared section when one of them is its longest prefix (not an
    // undeclared subsection), or it is a top-level key (no dot).
    let in_sections = |key: &str| match section_of(key).0 {
        "" => !key.contains('.'),
        section => SECTIONS.contains(&section),
    };
    // Tables of their own (`[[commands]]`, `[[pushes]]`, `[[randomize.pushes]]`), not keys.
    let arrays = ["commands", "pushes", "randomize.pushes"];
    for key in keys.iter().filter(|k| !arrays.contains(&k.as_str())) {
        if in_sections(key) {
            assert!(declared.contains(key.as_str()), "`{key}` is not declared");
        }
    }
    // And every declared key is in one of the sections (the Option-valued keys, which the
    // defaults leave out, are not checked against the parser).
    for key in &declared {
        assert!(in_sections(key), "`{key}` is outside the sections");
    }
}

#[test]
fn every_real_key_rejects_nan_naming_itself_and_its_range() {
    let mut checked = 0;
    for key in all() {
        let Value::Real { bounds, .. } = &key.value else {
            continue;
        };
        let set = format!("{}=nan", key.path);
        let err = Scenario::parse("duration = 1.0", Path::new("s.toml"), &[set])
            .unwrap_err()
            .to_string();
        let range = match key.unit {
            "—" => bounds.interval(),
            unit => format!("{} {unit}", bounds.interval()),
        };
        assert!(
            err.contains(&format!(
                "`{}` = NaN is out of range (allowed: {range})",
                key.path
            )),
            "{}: {err}",
            key.path
        );
        checked += 1;
    }
    assert!(checked >= 28, "{checked} real keys");
}

#[test]
fn every_integer_key_rejects_one_past_its_largest_value_naming_its_range() {
    let mut checked = 0;
    for key in all() {
        let Value::Integer { min, max, .. } = &key.value else {
            continue;
        };
        let set = format!("{}={}", key.path, max + 1);
        let err = Scenario::parse("duration = 1.0", Path::new("s.toml"), &[set])
            .unwrap_err()
            .to_string();
        let expected = format!(
            "`{}` = {} is out of range (allowed: {min}..={max})",
            key.path,
            max + 1
        );
        assert!(err.ends_with(&expected), "{}: {err}", key.path);
        checked += 1;
    }
    assert!(checked >= 1, "{checked} integer keys");
}
