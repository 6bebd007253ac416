//! Where each key of a scenario file is: the 1-based line of every dotted key path
//! (`conveyor.depth`, `holes[1].position`, `population.heights.min`,
//! `search.seeds[0].posture_gain`), from toml's span-keeping parser, so that an error names
//! the key and *its* line — in a `[table]`, an inline table or an array of tables alike.

use std::collections::BTreeMap;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The line of every key of a TOML text.
#[derive(Debug, Clone, Default)]
pub struct KeyLines {
    lines: BTreeMap<String, usize>,
}

impl KeyLines {
    /// The keys of `text` (none when it does not parse: syntax errors carry their own line).
    pub fn parse(text: &str) -> KeyLines {
        let starts: Vec<usize> = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        let line_of = |offset: usize| starts.partition_point(|&s| s <= offset);
        let mut lines = BTreeMap::new();
        if let Ok(root) = DeTable::parse(text) {
            walk_table(root.get_ref(), "", &line_of, &mut lines);
        }
        KeyLines { lines }
    }

    /// Whether the text sets `key`.
    pub fn contains(&self, key: &str) -> bool {
        self.lines.contains_key(key)
    }

    /// The keys the text sets directly under table `prefix` (their last part).
    pub fn children<'a>(&'a self, prefix: &str) -> impl Iterator<Item = &'a str> + 'a {
        let p = format!("{prefix}.");
        self.lines
            .keys()
            .filter_map(move |k| k.strip_prefix(p.as_str()))
            .filter(|rest| !rest.contains(['.', '[']))
    }

    /// The line of `key`; when the text does not set it (a default), the line of its
    /// nearest parent that the text sets (a table header); 0 when none is.
    pub fn line(&self, key: &str) -> usize {
        let mut k = key;
        loop {
            if let Some(&l) = self.lines.get(k) {
                return l;
            }
            match parent(k) {
                Some(p) => k = p,
                None => return 0,
            }
        }
    }
}

/// `a.b[2]` → `a.b`; `a.b` → `a`; `a` → none.
fn parent(key: &str) -> Option<&str> {
    if key.ends_with(']') {
        return key.rfind('[').map(|i| &key[..i]);
    }
    key.rfind('.').map(|i| &key[..i])
}

fn walk_table(
    table: &DeTable<'_>,
    prefix: &str,
    line_of: &dyn Fn(usize) -> usize,
    out: &mut BTreeMap<String, usize>,
) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        out.entry(path.clone())
            .or_insert_with(|| line_of(key.span().start));
        walk_value(value, &path, line_of, out);
    }
}

fn walk_value(
    value: &Spanned<DeValue<'_>>,
    path: &str,
    line_of: &dyn Fn(usize) -> usize,
    out: &mut BTreeMap<String, usize>,
) {
    match value.get_ref() {
        DeValue::Table(t) => walk_table(t, path, line_of, out),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let p = format!("{path}[{i}]");
                out.entry(p.clone())
                    .or_insert_with(|| line_of(item.span().start));
                walk_value(item, &p, line_of, out);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_of_tables_inline_tables_and_arrays_of_tables_have_their_lines() {
        let text = "[a]\nx = 1\ny = { min = 2,\n max = 3 }\n\n[[h]]\np = [1, 2]\n[[h]]\np = 5\n[b.c]\nz = 4\n";
        let k = KeyLines::parse(text);
        assert_eq!(k.line("a.x"), 2);
        assert_eq!(k.line("a.y"), 3);
        assert_eq!(k.line("a.y.min"), 3);
        assert_eq!(k.line("a.y.max"), 4);
        assert_eq!(k.line("h[1].p"), 9);
        assert_eq!(k.line("h[0].p[1]"), 7);
        assert_eq!(k.line("b.c.z"), 11);
        // Absent keys: their nearest present parent.
        assert_eq!(k.line("a.w"), 1);
        assert_eq!(k.line("b.c.q"), 10);
        assert_eq!(k.line("nowhere.at.all"), 0);
        assert!(k.contains("a.y.max") && !k.contains("a.w"));
    }
}
