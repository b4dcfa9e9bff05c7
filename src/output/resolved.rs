//! `scenario.resolved.toml`.

use std::path::Path;

use super::OutputError;
use crate::scenario::Scenario;

/// Writes the scenario with every default filled in, as TOML that `talus run` accepts again;
/// returns the SHA-256 of the file's bytes as lowercase hex, so that `sha256sum
/// scenario.resolved.toml` checks which scenario made a result.
pub fn write(path: &Path, scenario: &Scenario, source: &Path) -> Result<String, OutputError> {
    let text = text(scenario, source).map_err(OutputError::at(path))?;
    super::atomic::write(path, &text)?;
    Ok(sha256_hex(text.as_bytes()))
}

/// The text [`write()`] writes.
pub fn text(scenario: &Scenario, source: &Path) -> Result<String, std::io::Error> {
    let body =
        toml::to_string_pretty(scenario).map_err(|e| std::io::Error::other(e.to_string()))?;
    Ok(format!(
        "# The scenario as run: {}, with every default filled in.\n# Units: SI (m, s, kg, Pa); angles in degrees. See docs/scenario.md.\n{body}",
        source.display()
    ))
}

/// SHA-256 of `bytes` as 64 lowercase hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest as _;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[cfg(test)]
mod tests {
    /// The FIPS 180-2 test vector: a wrong digest, or hex in the wrong order, fails.
    #[test]
    fn sha256_of_abc_is_the_standard_digest() {
        assert_eq!(
            super::sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
