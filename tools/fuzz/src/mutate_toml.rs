//! Mutations of look files: the keys and values of the parsed TOML (boundary numbers,
//! type swaps, deleted and unknown keys, hostile globs and paths, duplicated entries), or
//! the text itself.

use crate::rng::Rng;
use toml::{Table, Value};

fn boundary(rng: &mut Rng) -> Value {
    let options = [
        Value::Integer(0),
        Value::Integer(-1),
        Value::Integer(1),
        Value::Integer(3),
        Value::Integer(i64::from(u32::MAX)),
        Value::Integer(1 << 32),
        Value::Integer(i64::MAX),
        Value::Integer(i64::MIN),
        Value::Float(f64::NAN),
        Value::Float(f64::INFINITY),
        Value::Float(f64::NEG_INFINITY),
        Value::Float(1e39),
        Value::Float(-1e39),
        Value::Float(1e-45),
        Value::Float(-0.0),
        Value::Float(0.5),
    ];
    rng.pick(&options).clone()
}

fn hostile(rng: &mut Rng) -> Value {
    let options = [
        "../ramp.png",
        "/etc/passwd",
        "file:///etc/passwd",
        "data:image/png;base64,iVBORw0K",
        "nonexistent.png",
        "",
        ".",
        "look.toml",
        "sub/../../x.png",
        "a%00.png",
        "*",
        "**",
        "[",
        "{a,",
        "[!]",
        "{,}",
        "\\",
        "Head",
        "head",
        "face",
        "body",
        "hair",
        "eyebrow",
        "Hai?",
        "\u{0}",
        "ramp.png/",
    ];
    Value::String((*rng.pick(&options)).to_string())
}

fn swap(rng: &mut Rng, v: &Value) -> Value {
    let options = [
        Value::String("x".into()),
        Value::Integer(2),
        Value::Float(2.5),
        Value::Boolean(true),
        Value::Array(vec![]),
        Value::Array(vec![v.clone(), v.clone(), v.clone(), v.clone()]),
        Value::Table(Table::new()),
        Value::Array(vec![Value::Float(1.0); 2]),
    ];
    rng.pick(&options).clone()
}

/// A mutable reference to a random value in `t` (tables and arrays included), by walking
/// down a random number of levels.
fn pick_mut<'a>(rng: &mut Rng, t: &'a mut Table) -> Option<&'a mut Value> {
    let keys: Vec<String> = t.keys().cloned().collect();
    if keys.is_empty() {
        return None;
    }
    let mut v = t.get_mut(rng.pick(&keys))?;
    for _ in 0..rng.below(4) {
        let next_is_some = match &*v {
            Value::Array(a) => !a.is_empty(),
            Value::Table(t) => !t.is_empty(),
            _ => false,
        };
        if !next_is_some {
            break;
        }
        v = match v {
            Value::Array(a) => {
                let i = rng.below(a.len());
                &mut a[i]
            }
            Value::Table(t) => {
                let keys: Vec<String> = t.keys().cloned().collect();
                t.get_mut(rng.pick(&keys))?
            }
            other => other,
        };
    }
    Some(v)
}

const KEYS: &[&str] = &[
    "match",
    "model",
    "ramp",
    "shadow_mask",
    "shadow_mask_alpha",
    "ao",
    "ao_intensity",
    "face_shadow_map",
    "face_shadow_smoothing",
    "head",
    "highlight_mask",
    "highlight_intensity",
    "shininess",
    "highlight_edges",
    "rim_color",
    "rim_exponent",
    "rim_threshold",
    "outline_color",
    "outline_width",
    "outline",
    "lines_mask",
    "hair_mask",
    "receives_hair_shadow",
    "receives_shadows",
    "image",
    "row",
    "rows",
    "tex_coord",
    "node",
    "name",
    "front",
    "right",
    "unknown_key",
    "heads",
    "materials",
];

/// One structured mutation of the look `table`.
pub fn mutate_table(rng: &mut Rng, table: &mut Table) {
    if rng.chance(1, 6) {
        let key = (*rng.pick(KEYS)).to_string();
        let value = match rng.below(3) {
            0 => boundary(rng),
            1 => hostile(rng),
            _ => Value::Array(vec![Value::Table(Table::new())]),
        };
        table.insert(key, value);
        return;
    }
    let Some(v) = pick_mut(rng, table) else {
        table.insert("materials".into(), Value::Array(vec![]));
        return;
    };
    match v {
        Value::Array(a) if !a.is_empty() && rng.chance(1, 2) => {
            let i = rng.below(a.len());
            match rng.below(3) {
                0 => {
                    let copy = a[i].clone();
                    for _ in 0..*rng.pick(&[1usize, 10, 500]) {
                        a.push(copy.clone());
                    }
                }
                1 => {
                    a.remove(i);
                }
                _ => a[i] = boundary(rng),
            }
        }
        Value::Table(t) if !t.is_empty() && rng.chance(2, 3) => {
            let keys: Vec<String> = t.keys().cloned().collect();
            let key = rng.pick(&keys).clone();
            if rng.chance(1, 2) {
                t.remove(&key);
            } else {
                let new = (*rng.pick(KEYS)).to_string();
                t.insert(new, boundary(rng));
            }
        }
        _ => {
            *v = match rng.below(3) {
                0 => boundary(rng),
                1 => hostile(rng),
                _ => swap(rng, v),
            }
        }
    }
}

/// One structured mutation of look `text`, returned as new text (the text is returned
/// unchanged when it does not parse: a text mutation came first).
pub fn mutate_look(rng: &mut Rng, text: &str) -> String {
    let Ok(mut table) = text.parse::<Table>() else {
        return text.to_string();
    };
    mutate_table(rng, &mut table);
    toml::to_string(&table).unwrap_or_else(|_| text.to_string())
}

/// Inflation: one `[[heads]]` or `[[materials]]` entry repeated thousands of times (heads
/// renamed per copy), to find work that grows faster than the look file.
pub fn inflate_look(rng: &mut Rng, text: &str) -> String {
    let Ok(mut table) = text.parse::<Table>() else {
        return text.to_string();
    };
    let key = if rng.chance(1, 2) {
        "heads"
    } else {
        "materials"
    };
    let entry = match table
        .get(key)
        .and_then(Value::as_array)
        .and_then(|a| a.first())
    {
        Some(e) => e.clone(),
        None => {
            let mut head = Table::new();
            head.insert("node".into(), Value::String("Head".into()));
            Value::Table(head)
        }
    };
    let size = toml::to_string(&entry).map_or(16, |t| t.len().max(16));
    let copies = (*rng.pick(&[1_000usize, 10_000, 60_000, 150_000])).min((6 << 20) / size);
    let list = table
        .entry(key.to_string())
        .or_insert_with(|| Value::Array(Vec::new()));
    if let Value::Array(a) = list {
        for k in 0..copies {
            let mut copy = entry.clone();
            if let (Value::Table(t), "heads") = (&mut copy, key) {
                t.insert("name".into(), Value::String(format!("head{k}")));
            }
            a.push(copy);
        }
    }
    toml::to_string(&table).unwrap_or_else(|_| text.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inflation_is_fast_and_parses() {
        let text = "[[heads]]\nnode = \"Head\"\n\n[[materials]]\nmatch = \"*\"\nmodel = \"body\"\n";
        for seed in 0..8 {
            let start = std::time::Instant::now();
            let out = inflate_look(&mut Rng::new(seed), text);
            assert!(out.parse::<Table>().is_ok());
            let secs = start.elapsed().as_secs_f64();
            eprintln!("seed {seed}: {} bytes in {secs:.2} s", out.len());
        }
    }
}
