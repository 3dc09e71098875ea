//! `--set key.path=value` overrides, applied to the parsed TOML before it is typed.

use super::ScenarioError;

/// Splits `key.path=value` and parses the value as a TOML literal (a bare word is a string).
pub(super) fn parse_override(text: &str) -> Result<(Vec<String>, toml::Value), ScenarioError> {
    let err = |message: &str| ScenarioError::Override {
        text: text.to_string(),
        message: message.to_string(),
    };
    let (key, value) = text
        .split_once('=')
        .ok_or_else(|| err("expected KEY=VALUE"))?;
    let path: Vec<String> = key
        .trim()
        .split('.')
        .map(|s| s.trim().to_string())
        .collect();
    if path.iter().any(String::is_empty) {
        return Err(err("empty key segment"));
    }
    Ok((path, parse_literal(value)))
}

/// Parses `text` as a TOML literal (`4`, `0.5`, `"rql"`, `[0.0, 0.5, 0.5, 0.0]`, `true`);
/// anything that is not one is taken as a bare string (`rql`).
pub fn parse_literal(text: &str) -> toml::Value {
    let text = text.trim();
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

pub(super) fn apply_override(
    table: &mut toml::Table,
    path: &[String],
    value: toml::Value,
    text: &str,
) -> Result<(), ScenarioError> {
    let (last, parents) = path.split_last().expect("override paths are non-empty");
    let mut cursor = table;
    for p in parents {
        let entry = cursor
            .entry(p.clone())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cursor = match entry {
            toml::Value::Table(t) => t,
            _ => {
                return Err(ScenarioError::Override {
                    text: text.to_string(),
                    message: format!("`{p}` is not a table"),
                })
            }
        };
    }
    cursor.insert(last.clone(), value);
    Ok(())
}
