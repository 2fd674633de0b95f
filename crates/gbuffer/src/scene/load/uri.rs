//! Reading the files a model or look file names, safely: `data:` URIs, relative paths that
//! stay inside the holder's folder (after following symbolic links), size caps.

use crate::scene::{Limits, SceneError};
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// Where references are resolved: the file that holds them and its canonical folder.
#[derive(Debug, Clone)]
pub(crate) struct Origin {
    /// The file that holds the references (model or look file), for error messages.
    pub holder: PathBuf,
    /// The holder's canonical folder; resolved files must stay inside it.
    pub folder: PathBuf,
}

impl Origin {
    /// The origin of references held by `holder` (which must exist).
    pub fn of(holder: &Path) -> Result<Origin, SceneError> {
        let canonical = holder.canonicalize().map_err(|source| SceneError::Io {
            path: holder.to_path_buf(),
            source,
        })?;
        let folder = canonical
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("/"));
        Ok(Origin {
            holder: holder.to_path_buf(),
            folder,
        })
    }

    fn uri_error(&self, uri: &str, problem: impl Into<String>) -> SceneError {
        SceneError::Uri {
            path: self.holder.clone(),
            uri: uri.to_string(),
            problem: problem.into(),
        }
    }

    /// The bytes a glTF URI names: a `data:` URI or a percent-encoded relative path.
    pub fn read_uri(&self, uri: &str, limits: &Limits) -> Result<Vec<u8>, SceneError> {
        if uri
            .get(..5)
            .is_some_and(|p| p.eq_ignore_ascii_case("data:"))
        {
            return self.read_data_uri(uri, limits);
        }
        let decoded = percent_decode(uri).map_err(|p| self.uri_error(uri, p))?;
        let path = self.resolve(uri, &decoded)?;
        read_capped(&path, limits, Some((&self.holder, uri)))
    }

    /// The canonical path of a plain relative file path (a look file's image), checked like
    /// a URI: relative, inside the folder after following symbolic links, existing.
    pub fn canonical_path(&self, reference: &str) -> Result<PathBuf, SceneError> {
        self.resolve(reference, reference)
    }

    /// Resolves `decoded` (the path `uri` spells) inside the folder, or says why not.
    fn resolve(&self, uri: &str, decoded: &str) -> Result<PathBuf, SceneError> {
        if has_scheme(decoded) {
            return Err(self.uri_error(
                uri,
                "only relative file paths and data: URIs are allowed (no scheme)",
            ));
        }
        if decoded.is_empty() {
            return Err(self.uri_error(uri, "empty path"));
        }
        if decoded.contains('\0') {
            return Err(self.uri_error(uri, "NUL byte in path"));
        }
        if decoded.starts_with('/') || decoded.starts_with('\\') || Path::new(decoded).is_absolute()
        {
            return Err(self.uri_error(uri, "absolute paths are not allowed"));
        }
        let mut depth: usize = 0;
        for component in Path::new(decoded).components() {
            match component {
                Component::Normal(_) => depth += 1,
                Component::CurDir => {}
                Component::ParentDir => {
                    depth = depth.checked_sub(1).ok_or_else(|| {
                        self.uri_error(uri, "the path leaves the folder of the file that names it")
                    })?;
                }
                Component::RootDir | Component::Prefix(_) => {
                    return Err(self.uri_error(uri, "absolute paths are not allowed"));
                }
            }
        }
        let joined = self.folder.join(decoded);
        let canonical = joined.canonicalize().map_err(|e| SceneError::Io {
            path: joined.clone(),
            source: std::io::Error::new(
                e.kind(),
                format!("{e} (named by {} as {uri:?})", self.holder.display()),
            ),
        })?;
        if !canonical.starts_with(&self.folder) {
            return Err(self.uri_error(
                uri,
                format!(
                    "resolves to {}, outside the folder {} (symbolic link?)",
                    canonical.display(),
                    self.folder.display()
                ),
            ));
        }
        Ok(canonical)
    }

    fn read_data_uri(&self, uri: &str, limits: &Limits) -> Result<Vec<u8>, SceneError> {
        let rest = uri.get(5..).unwrap_or_default();
        let comma = rest
            .find(',')
            .ok_or_else(|| self.uri_error(short(uri), "data: URI without a comma"))?;
        let (header, payload) = (&rest[..comma], &rest[comma + 1..]);
        let decoded_estimate = (payload.len() as u64 / 4).saturating_mul(3);
        if decoded_estimate > limits.max_file_bytes {
            return Err(SceneError::TooLarge {
                path: self.holder.clone(),
                problem: format!(
                    "data: URI of about {decoded_estimate} bytes, the limit is {}",
                    limits.max_file_bytes
                ),
            });
        }
        let is_base64 = header
            .len()
            .checked_sub(7)
            .and_then(|at| header.get(at..))
            .is_some_and(|tail| tail.eq_ignore_ascii_case(";base64"));
        if is_base64 {
            base64_decode(payload).map_err(|p| self.uri_error(short(uri), p))
        } else {
            percent_decode_bytes(payload).map_err(|p| self.uri_error(short(uri), p))
        }
    }
}

/// The first characters of a (possibly huge) URI, for messages.
fn short(uri: &str) -> &str {
    match uri.char_indices().nth(48) {
        Some((i, _)) => &uri[..i],
        None => uri,
    }
}

/// Whether `s` starts with a URI scheme (`http:`, `file:`, `C:`...).
fn has_scheme(s: &str) -> bool {
    let Some(colon) = s.find(':') else {
        return false;
    };
    let scheme = &s[..colon];
    let mut chars = scheme.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
}

/// Reads `path` if its size is within `limits.max_file_bytes`. `named_by` (holder, reference)
/// goes into I/O error messages.
pub(crate) fn read_capped(
    path: &Path,
    limits: &Limits,
    named_by: Option<(&Path, &str)>,
) -> Result<Vec<u8>, SceneError> {
    let io_error = |e: std::io::Error| SceneError::Io {
        path: path.to_path_buf(),
        source: match named_by {
            Some((holder, reference)) => std::io::Error::new(
                e.kind(),
                format!("{e} (named by {} as {reference:?})", holder.display()),
            ),
            None => e,
        },
    };
    let too_large = |size: u64| SceneError::TooLarge {
        path: path.to_path_buf(),
        problem: format!(
            "the file is {size} bytes, the limit (max_file_bytes) is {}",
            limits.max_file_bytes
        ),
    };
    let metadata = std::fs::metadata(path).map_err(io_error)?;
    if !metadata.is_file() {
        return Err(io_error(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        )));
    }
    if metadata.len() > limits.max_file_bytes {
        return Err(too_large(metadata.len()));
    }
    let file = std::fs::File::open(path).map_err(io_error)?;
    let mut data = Vec::new();
    file.take(limits.max_file_bytes.saturating_add(1))
        .read_to_end(&mut data)
        .map_err(io_error)?;
    if data.len() as u64 > limits.max_file_bytes {
        return Err(too_large(data.len() as u64));
    }
    Ok(data)
}

/// Percent-decodes a URI path into a UTF-8 string.
fn percent_decode(s: &str) -> Result<String, String> {
    if !s.contains('%') {
        return Ok(s.to_string());
    }
    String::from_utf8(percent_decode_bytes(s)?)
        .map_err(|_| "percent-decoded path is not UTF-8".to_string())
}

/// Percent-decodes bytes (`%41` -> `A`).
fn percent_decode_bytes(s: &str) -> Result<Vec<u8>, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hi = bytes.get(i + 1).and_then(|&b| hex_value(b));
            let lo = bytes.get(i + 2).and_then(|&b| hex_value(b));
            match (hi, lo) {
                (Some(hi), Some(lo)) => out.push(hi << 4 | lo),
                _ => return Err(format!("bad percent escape at byte {i}")),
            }
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Ok(out)
}

fn hex_value(b: u8) -> Option<u8> {
    match b {
        b'0'..=b'9' => Some(b - b'0'),
        b'a'..=b'f' => Some(b - b'a' + 10),
        b'A'..=b'F' => Some(b - b'A' + 10),
        _ => None,
    }
}

/// Decodes base64 (standard or URL-safe alphabet, padding optional).
pub(crate) fn base64_decode(s: &str) -> Result<Vec<u8>, String> {
    let s = s.trim_end_matches('=');
    if s.len() % 4 == 1 {
        return Err("bad base64 length".into());
    }
    let mut out = Vec::with_capacity(s.len() / 4 * 3 + 2);
    let mut acc: u32 = 0;
    let mut bits = 0u32;
    for (i, b) in s.bytes().enumerate() {
        let v = match b {
            b'A'..=b'Z' => b - b'A',
            b'a'..=b'z' => b - b'a' + 26,
            b'0'..=b'9' => b - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return Err(format!("bad base64 character at byte {i}")),
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips_known_vectors() {
        assert_eq!(base64_decode("").unwrap(), b"");
        assert_eq!(base64_decode("Zg==").unwrap(), b"f");
        assert_eq!(base64_decode("Zm8=").unwrap(), b"fo");
        assert_eq!(base64_decode("Zm9v").unwrap(), b"foo");
        assert_eq!(base64_decode("Zm9vYmFy").unwrap(), b"foobar");
        assert!(base64_decode("Zm9v!").is_err());
        assert!(base64_decode("Z").is_err());
    }

    #[test]
    fn schemes_and_percent_escapes() {
        assert!(has_scheme("http://x"));
        assert!(has_scheme("file:///etc/passwd"));
        assert!(has_scheme("C:/x"));
        assert!(!has_scheme("a/b:c.png"));
        assert!(!has_scheme("textures/face.png"));
        assert_eq!(percent_decode("a%20b.png").unwrap(), "a b.png");
        assert!(percent_decode("a%2").is_err());
    }
}
