//! A small glTF 2.0 writer: a JSON value with ordered keys and stable number formatting,
//! and the GLB container.

use std::fmt::Write as _;

/// A JSON value whose objects keep their keys in insertion order.
#[derive(Clone, Debug, PartialEq)]
pub enum Json {
    /// `true` / `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A number, written as the shortest decimal that reads back as the same `f32` (glTF
    /// numbers are single precision).
    Num(f64),
    /// A string.
    Str(String),
    /// An array.
    Arr(Vec<Json>),
    /// An object, keys in order.
    Obj(Vec<(String, Json)>),
}

impl Json {
    /// An object from `(key, value)` pairs, in order.
    pub fn obj<K: Into<String>>(pairs: impl IntoIterator<Item = (K, Json)>) -> Json {
        Json::Obj(pairs.into_iter().map(|(k, v)| (k.into(), v)).collect())
    }

    /// An array of numbers.
    pub fn nums(values: impl IntoIterator<Item = f64>) -> Json {
        Json::Arr(values.into_iter().map(Json::Num).collect())
    }

    /// Appends `(key, value)` to an object.
    ///
    /// # Panics
    ///
    /// If `self` is not an object.
    pub fn push(&mut self, key: &str, value: Json) {
        match self {
            Json::Obj(pairs) => pairs.push((key.to_owned(), value)),
            _ => panic!("push on a non-object"),
        }
    }

    /// The compact JSON text.
    ///
    /// # Panics
    ///
    /// On a non-finite number (a bug in the generator).
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        self.write(&mut out);
        out
    }

    fn write(&self, out: &mut String) {
        match self {
            Json::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
            Json::Int(i) => write!(out, "{i}").expect("write to a String"),
            Json::Num(x) => {
                let v = *x as f32;
                assert!(v.is_finite(), "non-finite number in the glTF JSON");
                // `Display` for f32 is the shortest round-trip decimal, never an exponent.
                let v = if v == 0.0 { 0.0 } else { v };
                write!(out, "{v}").expect("write to a String");
            }
            Json::Str(s) => write_str(s, out),
            Json::Arr(items) => {
                out.push('[');
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    item.write(out);
                }
                out.push(']');
            }
            Json::Obj(pairs) => {
                out.push('{');
                for (i, (k, v)) in pairs.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    write_str(k, out);
                    out.push(':');
                    v.write(out);
                }
                out.push('}');
            }
        }
    }
}

impl From<&str> for Json {
    fn from(s: &str) -> Json {
        Json::Str(s.to_owned())
    }
}

impl From<usize> for Json {
    fn from(i: usize) -> Json {
        Json::Int(i as i64)
    }
}

impl From<bool> for Json {
    fn from(b: bool) -> Json {
        Json::Bool(b)
    }
}

fn write_str(s: &str, out: &mut String) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if (c as u32) < 0x20 => write!(out, "\\u{:04x}", c as u32).expect("write"),
            c => out.push(c),
        }
    }
    out.push('"');
}

/// A GLB file: the JSON chunk (padded with spaces) and the binary chunk (padded with zeros),
/// both to 4 bytes, as the spec requires.
pub fn glb(json: &Json, bin: &[u8]) -> Vec<u8> {
    let mut text = json.to_text().into_bytes();
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    let mut bin = bin.to_vec();
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_ordered_compact_json() {
        let j = Json::obj([
            ("b", Json::Int(1)),
            ("a", Json::nums([0.1, 1.0, -0.0, 1e-7])),
            ("s", Json::from("q\"\\")),
        ]);
        assert_eq!(
            j.to_text(),
            r#"{"b":1,"a":[0.1,1,0,0.0000001],"s":"q\"\\"}"#
        );
    }

    #[test]
    fn glb_is_aligned() {
        let g = glb(&Json::obj([("a", Json::Int(1))]), &[1, 2, 3]);
        assert_eq!(&g[0..4], b"glTF");
        assert_eq!(g.len() % 4, 0);
        assert_eq!(
            u32::from_le_bytes([g[8], g[9], g[10], g[11]]) as usize,
            g.len()
        );
    }
}
