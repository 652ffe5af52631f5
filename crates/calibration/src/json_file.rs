//! Reading a JSON data file: an unreadable file or a parse error names the
//! file (and, for a parse error, serde's field, line and column).

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::CalibError;

/// Reads and parses `path` as `T`.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T, CalibError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CalibError::Io { path: file.clone(), reason: e.to_string() })?;
    let text = without_schema_key(&text);
    serde_json::from_str(&text).map_err(|e| CalibError::Config {
        file,
        field: "(parse)".into(),
        reason: e.to_string(),
    })
}

/// The text with its top-level `"$schema": "…",` blanked out (spaces, so
/// serde's line and column still point into the file). A file names its
/// JSON Schema for editors (`schemas/`); the types themselves refuse
/// unknown fields.
pub fn without_schema_key(text: &str) -> std::borrow::Cow<'_, str> {
    let top_level = serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .is_some_and(|v| v.as_object().is_some_and(|m| m.contains_key("$schema")));
    let Some(start) = text.find("\"$schema\"").filter(|_| top_level) else {
        return std::borrow::Cow::Borrowed(text);
    };
    let b = text.as_bytes();
    let mut k = start + "\"$schema\"".len();
    let skip_ws = |k: &mut usize| {
        while *k < b.len() && b[*k].is_ascii_whitespace() {
            *k += 1;
        }
    };
    skip_ws(&mut k);
    if b.get(k) != Some(&b':') {
        return std::borrow::Cow::Borrowed(text);
    }
    k += 1;
    skip_ws(&mut k);
    if b.get(k) != Some(&b'"') {
        return std::borrow::Cow::Borrowed(text);
    }
    k += 1;
    while k < b.len() && b[k] != b'"' {
        k += if b[k] == b'\\' { 2 } else { 1 };
    }
    k += 1;
    let mut end = k;
    skip_ws(&mut end);
    if b.get(end) == Some(&b',') {
        k = end + 1;
    }
    let blank: String =
        text[start..k.min(text.len())].chars().map(|c| if c == '\n' { '\n' } else { ' ' }).collect();
    std::borrow::Cow::Owned(format!("{}{}{}", &text[..start], blank, &text[k.min(text.len())..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_schema_key_is_blanked_and_positions_kept() {
        let t = "{\n  \"$schema\": \"../schemas/x.json\",\n  \"a\": 1\n}";
        let out = without_schema_key(t);
        assert_eq!(out.len(), t.len());
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v, serde_json::json!({ "a": 1 }));
        assert_eq!(out.lines().nth(2), t.lines().nth(2), "later lines unchanged");
        // Nothing to take off: the text as it is.
        assert!(matches!(without_schema_key("{\"a\": 1}"), std::borrow::Cow::Borrowed(_)));
        // A nested "$schema" is data, not the file's schema.
        let nested = "{\"b\": {\"$schema\": \"x\"}}";
        assert_eq!(without_schema_key(nested), nested);
    }
}
