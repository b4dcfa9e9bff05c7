//! The files a scenario reads (a profile CSV, a DEM and its path, release polygons), each with
//! the SHA-256 of its bytes, so that a run records which inputs made it: its resolved scenario
//! and its summary list them.

use std::io::Read as _;
use std::path::{Path, PathBuf};

use sha2::Digest as _;

use super::{Scenario, ScenarioError};

/// A file the scenario reads.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// Its key in the scenario (`terrain.dem`, `release[1].polygon`).
    pub key: String,
    /// The file, as the scene reads it.
    pub path: PathBuf,
    /// SHA-256 of its bytes (64 lowercase hex digits).
    pub sha256: String,
}

/// Every file `scenario` names, with its SHA-256; `source` names the scenario in the error of
/// a file that cannot be read.
pub fn hashed(scenario: &Scenario, source: &Path) -> Result<Vec<Input>, ScenarioError> {
    // The list of files is made once, by `files_mut`; a copy lends it.
    let mut scenario = scenario.clone();
    scenario
        .files_mut()
        .into_iter()
        .map(|(key, path)| {
            let sha256 = sha256_of_file(path).map_err(|e| ScenarioError::Invalid {
                path: source.to_path_buf(),
                message: format!("{key} = {}: cannot read it: {e}", path.display()),
            })?;
            Ok(Input {
                key,
                path: path.clone(),
                sha256,
            })
        })
        .collect()
}

/// SHA-256 of the file `path` as 64 lowercase hex digits, read in pieces.
fn sha256_of_file(path: &Path) -> std::io::Result<String> {
    let mut file = std::fs::File::open(path)?;
    let mut hasher = sha2::Sha256::new();
    let mut buffer = vec![0u8; 1 << 16];
    loop {
        match file.read(&mut buffer)? {
            0 => break,
            n => hasher.update(&buffer[..n]),
        }
    }
    Ok(hex(&hasher.finalize()))
}

/// SHA-256 of `bytes` as 64 lowercase hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&sha2::Sha256::digest(bytes))
}

fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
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

    /// A file read in pieces has the digest of its bytes read whole.
    #[test]
    fn a_file_longer_than_a_piece_has_the_digest_of_its_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f");
        let bytes: Vec<u8> = (0..200_000u32).map(|k| (k % 251) as u8).collect();
        std::fs::write(&path, &bytes).unwrap();
        assert_eq!(
            super::sha256_of_file(&path).unwrap(),
            super::sha256_hex(&bytes)
        );
    }
}
