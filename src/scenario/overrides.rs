//! Overrides of scenario keys given on the command line (`talus run --set`, `talus converge
//! --compare`): a dotted key and a TOML value, set in the scenario's TOML before it is read,
//! so that the schema and its checks see the scenario as it will run. Each override is checked
//! as it is applied: one the schema refuses (an unknown key, a value of the wrong type) or a
//! check refuses is named as it was given, with what was expected.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{Scenario, ScenarioError};

/// One override, `KEY=VALUE`: a dotted key (`numerics.dx`, `end.time`; `structure[1].height`
/// for a key of the first `[[structure]]`) and a TOML value (`0.5`, `true`, `"text"`,
/// `{ kind = "no_slip" }`, `[0.0, 120.0]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(into = "Given", try_from = "Given")]
pub struct Override {
    /// The command-line flag it was given with (`--set`), for messages.
    flag: String,
    /// `KEY=VALUE`, as given.
    setting: String,
    /// The dotted key, as given.
    key: String,
    /// The value.
    value: toml::Value,
}

/// An override as a checkpoint stores it: its flag and `KEY=VALUE` as TOML text (a TOML value
/// is not self-describing in every serde format).
#[derive(Clone, Serialize, Deserialize)]
struct Given {
    flag: String,
    setting: String,
}

impl From<Override> for Given {
    fn from(o: Override) -> Self {
        Self {
            flag: o.flag.clone(),
            setting: o.setting,
        }
    }
}

impl TryFrom<Given> for Override {
    type Error = String;
    fn try_from(g: Given) -> Result<Self, String> {
        Override::parse(&g.flag, &g.setting)
    }
}

/// One part of a dotted key: a table's key, and the entry (from 1) of an array of tables.
struct Part<'a> {
    name: &'a str,
    entry: Option<usize>,
}

impl Override {
    /// `setting` (`KEY=VALUE`) as given with `flag` (`--set`): an error when it has no `=`,
    /// the key is not a dotted key, or the value is not TOML (the message does not repeat
    /// `setting`: the caller names it).
    pub fn parse(flag: &str, setting: &str) -> Result<Self, String> {
        let (key, value) = setting
            .split_once('=')
            .ok_or_else(|| format!("expected KEY=VALUE, e.g. {flag} numerics.dx=0.5"))?;
        let key = key.trim();
        parts(key)?;
        let value: toml::Value = value.trim().parse().map_err(|e: toml::de::Error| {
            format!(
                "the value is not TOML (a number, true or false, a \"quoted\" string, an [array] or an {{ inline = \"table\" }}; quote a string for the shell too: {flag} '{key}=\"text\"'): {}",
                e.message().trim_end()
            )
        })?;
        Ok(Self {
            flag: flag.to_string(),
            setting: setting.trim().to_string(),
            key: key.to_string(),
            value,
        })
    }

    /// The override of `key` by `value`, given with `flag` (as `KEY=VALUE`, the value as
    /// TOML).
    pub fn new(flag: &str, key: &str, value: toml::Value) -> Self {
        Self {
            flag: flag.to_string(),
            setting: format!("{key}={value}"),
            key: key.to_string(),
            value,
        }
    }

    /// The dotted key, as given.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// `KEY=VALUE`, as given.
    pub fn setting(&self) -> &str {
        &self.setting
    }

    /// Sets the key in the scenario's TOML `doc`, making the tables it names where they are
    /// missing (the schema then refuses a table it does not know).
    fn set(&self, doc: &mut toml::Table) -> Result<(), String> {
        let parts = parts(&self.key)?;
        let mut table = doc;
        for (k, part) in parts.iter().enumerate() {
            let here = self.key_to(k);
            let slot = match part.entry {
                None if k + 1 == parts.len() => {
                    table.insert(part.name.to_string(), self.value.clone());
                    return Ok(());
                }
                None => table
                    .entry(part.name)
                    .or_insert_with(|| toml::Value::Table(toml::Table::new())),
                Some(n) => {
                    let entries = match table.get_mut(part.name) {
                        Some(toml::Value::Array(a)) => a,
                        _ => {
                            return Err(format!(
                                "the scenario has no [[{}]] entries to set `{here}` in",
                                part.name
                            ));
                        }
                    };
                    let len = entries.len();
                    let slot = entries.get_mut(n - 1).ok_or_else(|| {
                        format!(
                            "the scenario has {len} [[{}]] entries: `{here}` is not one (they count from 1)",
                            part.name
                        )
                    })?;
                    if k + 1 == parts.len() {
                        *slot = self.value.clone();
                        return Ok(());
                    }
                    slot
                }
            };
            table = match slot {
                toml::Value::Table(t) => t,
                toml::Value::Array(_) => {
                    return Err(format!(
                        "`{here}` is a list ([[{}]]): name an entry, as in {}[1].{}",
                        part.name,
                        part.name,
                        parts[k + 1..]
                            .iter()
                            .map(|p| p.name)
                            .collect::<Vec<_>>()
                            .join(".")
                    ));
                }
                _ => {
                    return Err(format!(
                        "`{here}` is a value, not a table: it has no key to set"
                    ));
                }
            };
        }
        Ok(())
    }

    /// The key up to and including its part number `k`.
    fn key_to(&self, k: usize) -> String {
        self.key
            .split('.')
            .take(k + 1)
            .collect::<Vec<_>>()
            .join(".")
    }

    /// The error `message` of this override in the scenario file `path`.
    fn error(&self, path: &Path, message: String) -> ScenarioError {
        ScenarioError::Override {
            path: path.to_path_buf(),
            given: self.to_string(),
            message,
        }
    }
}

/// `--set KEY=VALUE`, as given.
impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.flag, self.setting())
    }
}

/// The parts of a dotted key: bare TOML keys, each perhaps with an entry `[N]` (from 1).
fn parts(key: &str) -> Result<Vec<Part<'_>>, String> {
    let bare = |s: &str| {
        !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    };
    key.split('.')
        .map(|part| {
            let (name, entry) = match part.strip_suffix(']').and_then(|p| p.split_once('[')) {
                Some((name, n)) => match n.parse::<usize>() {
                    Ok(n) if n >= 1 => (name, Some(n)),
                    _ => return Err(format!("`{part}`: an entry is a number from 1, as in structure[1].height")),
                },
                None => (part, None),
            };
            if bare(name) {
                Ok(Part { name, entry })
            } else {
                Err(format!(
                    "`{key}` is not a dotted key of the scenario (e.g. numerics.dx, end.time, structure[1].height)"
                ))
            }
        })
        .collect()
}

/// The scenario of the TOML `text` of the file `path` with `overrides` set in order, checked.
/// After each override the scenario is read and checked again: an error that it brings is
/// the override's, named as given; an error the file has without the overrides is the file's,
/// with its line.
pub(super) fn apply(
    text: &str,
    path: &Path,
    overrides: &[Override],
) -> Result<Scenario, ScenarioError> {
    let mut doc: toml::Table =
        toml::from_str(text).map_err(|e| own_error(text, path, e.to_string()))?;
    let mut error = read(&doc).err();
    for o in overrides {
        o.set(&mut doc).map_err(|m| o.error(path, m))?;
        match read(&doc) {
            Ok(_) => error = None,
            Err(m) if error.as_ref() != Some(&m) => return Err(o.error(path, m)),
            Err(_) => {}
        }
    }
    read(&doc).map_err(|m| own_error(text, path, m))
}

/// The file's own error, which no override changed: as [`Scenario::parse`] says it, with its
/// line, or `message` should the file read without the overrides.
fn own_error(text: &str, path: &Path, message: String) -> ScenarioError {
    match Scenario::parse(text, path) {
        Err(e) => e,
        Ok(_) => ScenarioError::Parse {
            path: path.to_path_buf(),
            message,
        },
    }
}

/// The scenario of `doc`, deserialised and checked, or what is wrong with it.
fn read(doc: &toml::Table) -> Result<Scenario, String> {
    let scenario: Scenario = toml::Value::Table(doc.clone())
        .try_into()
        .map_err(|e: toml::de::Error| e.to_string().trim_end().replace('\n', " "))?;
    scenario.validate()?;
    Ok(scenario)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "[numerics]\ndx = 0.01\n[[structure]]\ns = 1.0\nheight = 0.1\n";

    fn set(doc: &mut toml::Table, setting: &str) -> Result<(), String> {
        Override::parse("--set", setting)?.set(doc)
    }

    #[test]
    fn dotted_keys_and_entries_are_set_where_they_point() {
        let mut v: toml::Table = toml::from_str(BASE).unwrap();
        set(&mut v, "numerics.gradient_correction=true").unwrap();
        set(&mut v, "bed.friction = { kind = \"no_slip\" }").unwrap();
        set(&mut v, "structure[1].height=0.25").unwrap();
        assert_eq!(v["numerics"]["gradient_correction"].as_bool(), Some(true));
        assert_eq!(v["numerics"]["dx"].as_float(), Some(0.01), "kept");
        assert_eq!(v["bed"]["friction"]["kind"].as_str(), Some("no_slip"));
        assert_eq!(v["structure"][0]["height"].as_float(), Some(0.25));
    }

    #[test]
    fn a_malformed_override_or_one_past_the_scenario_says_what_was_expected() {
        let mut v: toml::Table = toml::from_str(BASE).unwrap();
        let err = |s: &str, v: &mut toml::Table| set(v, s).unwrap_err();
        assert!(err("no equals sign", &mut v).contains("expected KEY=VALUE"));
        assert!(err("numerics.dx=abc", &mut v).contains("not TOML"));
        assert!(err("numerics.dx=1 2", &mut v).contains("not TOML"));
        assert!(err("numerics..dx=1", &mut v).contains("not a dotted key"));
        assert!(err("structure[0].height=1", &mut v).contains("from 1"));
        assert!(err("structure[2].height=1", &mut v).contains("has 1 [[structure]] entries"));
        assert!(err("release[1].thickness=1", &mut v).contains("no [[release]] entries"));
        assert!(err("numerics.dx.x=1", &mut v).contains("`numerics.dx` is a value"));
        assert!(err("structure.height=1", &mut v).contains("as in structure[1].height"));
    }

    /// A scene with every required key, but for `[end]` when `end` is false.
    fn scene(end: bool) -> String {
        let text = "[terrain]\npoints = [[0.0, 0.5], [1.0, 0.0]]\n[material]\ndensity = 1500.0\nrheology = { kind = \"mohr_coulomb\", caps = \"lachamp2002_table1\" }\n[numerics]\ndx = 0.01\nsound_speed = 20.0\n[[release]]\ns_start = 0.1\ns_end = 0.3\nthickness = 0.04\n";
        if end {
            format!("{text}[end]\ntime = 0.5\n")
        } else {
            text.to_string()
        }
    }

    fn applied(text: &str, settings: &[&str]) -> Result<Scenario, ScenarioError> {
        let overrides: Vec<Override> = settings
            .iter()
            .map(|s| Override::parse("--set", s).unwrap())
            .collect();
        apply(text, Path::new("s.toml"), &overrides)
    }

    #[test]
    fn an_error_is_the_overrides_that_brings_it_and_the_files_otherwise() {
        let s = applied(
            &scene(true),
            &["end.time=2", "numerics.gradient_correction=true"],
        )
        .unwrap();
        assert_eq!(s.end.time, 2.0);
        assert!(s.numerics.as_ref().is_some_and(|n| n.gradient_correction));
        // The second override brings the error: it is named, as given.
        match applied(&scene(true), &["end.time=2", "numerics.dx=true"]) {
            Err(ScenarioError::Override { given, message, .. }) => {
                assert_eq!(given, "--set numerics.dx=true");
                assert!(message.contains("expected f64"), "{message}");
            }
            other => panic!("expected the override's error, got {other:?}"),
        }
        // An override may give what the file lacks.
        assert_eq!(
            applied(&scene(false), &["end.time=1"]).unwrap().end.time,
            1.0
        );
        // The file's own error, which the override does not change, is the file's.
        match applied(&scene(false), &["numerics.dx=0.02"]) {
            Err(ScenarioError::Parse { path, message }) => {
                assert_eq!(path, Path::new("s.toml"));
                assert!(message.contains("missing field `end`"), "{message}");
            }
            other => panic!("expected the file's error, got {other:?}"),
        }
        // Not TOML at all: the file's error, with its line.
        match applied("[numerics\n", &["end.time=1"]) {
            Err(ScenarioError::Parse { message, .. }) => {
                assert!(message.contains("line 1"), "{message}")
            }
            other => panic!("expected the file's error, got {other:?}"),
        }
    }

    #[test]
    fn an_override_stored_and_read_back_is_the_same() {
        let o = Override::parse(
            "--set",
            " bed.friction = { kind = \"coulomb\", angle = 30.0 }",
        )
        .unwrap();
        let back: Override = Given::from(o.clone()).try_into().unwrap();
        assert_eq!(back, o);
        assert_eq!(back.value["angle"].as_float(), Some(30.0));
        assert_eq!(
            o.to_string(),
            "--set bed.friction = { kind = \"coulomb\", angle = 30.0 }"
        );
    }
}
