//! Structured mutations of a TOML file for the bounded parser fuzz (shared by
//! tests/fuzz_scenario.rs and codegen/tests/fuzz_model.rs): bytes replaced, inserted, deleted,
//! and values after `=` swapped for extreme tokens.

use proptest::prelude::*;

pub fn edits() -> impl Strategy<Value = Vec<(usize, u8, u8)>> {
    prop::collection::vec((any::<usize>(), 0u8..4, any::<u8>()), 1..8)
}

const ALPHABET: &[u8] = b" =.-0123456789e[]\"\nabcxyz_";

const TOKENS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-0.0",
    "1e-320",
    "\"x\"",
    "[]",
    "{}",
    "=",
    "\n[[phase]]\n",
    "999999999999999999999",
    "true",
];

pub fn apply(text: &str, edits: &[(usize, u8, u8)]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for &(pos, op, b) in edits {
        let p = pos % (bytes.len() + 1);
        match op {
            0 if p < bytes.len() => bytes[p] = ALPHABET[b as usize % ALPHABET.len()],
            1 => bytes.insert(p, ALPHABET[b as usize % 19]),
            2 if p < bytes.len() => {
                bytes.remove(p);
            }
            _ => {
                // replace the number after the p-th '=' with an extreme token
                let s = String::from_utf8_lossy(&bytes).into_owned();
                if let Some((i, _)) = s.match_indices('=').nth(p % 40) {
                    let end = s[i..].find('\n').map_or(s.len(), |e| i + e);
                    let replaced = format!(
                        "{}= {}{}",
                        &s[..i],
                        TOKENS[b as usize % TOKENS.len()],
                        &s[end..]
                    );
                    bytes = replaced.into_bytes();
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}
