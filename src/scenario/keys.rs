//! Where each key of a YAML document is written: a map from dotted key paths to lines,
//! read with serde-saphyr's spans, so that validation errors can point at the line; and
//! where the document holds a non-finite number (`.nan`, `.inf`), which no key accepts.

use std::collections::BTreeMap;
use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::Spanned;

/// Dotted key path (sequence items as `key.0`, `key.1`, ...) to the 1-based line of its value.
#[derive(Debug, Default, Clone)]
pub(super) struct KeyLines {
    lines: BTreeMap<String, u64>,
    /// The first non-finite number in document order: its dotted key (empty for a
    /// document that is just the number), its line and its text as written.
    non_finite: Option<(String, u64, String)>,
}

impl KeyLines {
    /// Reads the key lines of `text`; empty if the text is not valid YAML. Non-finite
    /// numbers are read as such (not refused), so that they do not hide every line.
    pub(super) fn parse(text: &str) -> KeyLines {
        let mut out = KeyLines::default();
        let options = serde_saphyr::options! {
            non_finite_float_policy: serde_saphyr::NonFiniteFloatPolicy::PassThrough,
        };
        if let Ok(root) = serde_saphyr::from_str_with_options::<Spanned<Node>>(text, options) {
            out.collect("", &root);
        }
        out
    }

    fn collect(&mut self, prefix: &str, node: &Spanned<Node>) {
        if !prefix.is_empty() {
            self.lines
                .insert(prefix.to_string(), node.referenced.line());
        }
        if let Node::NonFinite(v) = node.value
            && self.non_finite.is_none()
        {
            let text = if v.is_nan() {
                ".nan"
            } else if v < 0.0 {
                "-.inf"
            } else {
                ".inf"
            };
            self.non_finite = Some((prefix.to_string(), node.referenced.line(), text.into()));
        }
        let join = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        match &node.value {
            Node::Map(entries) => {
                for (key, child) in entries {
                    self.collect(&join(key), child);
                }
            }
            Node::Seq(items) => {
                for (i, child) in items.iter().enumerate() {
                    self.collect(&join(&i.to_string()), child);
                }
            }
            Node::Leaf | Node::NonFinite(_) => {}
        }
    }

    /// The first non-finite number of the document: its dotted key (empty when the whole
    /// document is the number), its line and its canonical text (`.nan`, `.inf`, `-.inf`).
    pub(super) fn non_finite(&self) -> Option<(&str, u64, &str)> {
        self.non_finite
            .as_ref()
            .map(|(key, line, text)| (key.as_str(), *line, text.as_str()))
    }

    /// Whether `key` is written in the document itself (not only an ancestor of it).
    pub(super) fn contains(&self, key: &str) -> bool {
        self.lines.contains_key(key)
    }

    /// The line of `key`, or of its closest written ancestor.
    pub(super) fn line_of(&self, key: &str) -> Option<u64> {
        let mut key = key;
        loop {
            if let Some(line) = self.lines.get(key) {
                return Some(*line);
            }
            key = &key[..key.rfind('.')?];
        }
    }

    /// The deepest key whose value is written on `line`.
    pub(super) fn key_at_line(&self, line: u64) -> Option<String> {
        self.lines
            .iter()
            .filter(|(_, l)| **l == line)
            .max_by_key(|(k, _)| k.matches('.').count())
            .map(|(k, _)| k.clone())
    }
}

/// A YAML node reduced to its structure.
enum Node {
    Map(Vec<(String, Spanned<Node>)>),
    Seq(Vec<Spanned<Node>>),
    /// A non-finite number.
    NonFinite(f64),
    Leaf,
}

/// A mapping key of any scalar type, as text.
struct KeyText(String);

impl<'de> Deserialize<'de> for KeyText {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = KeyText;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a scalar key")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<KeyText, E> {
                Ok(KeyText(v.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<KeyText, E> {
                Ok(KeyText(v.to_string()))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<KeyText, E> {
                Ok(KeyText(v.to_string()))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<KeyText, E> {
                Ok(KeyText(v.to_string()))
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<KeyText, E> {
                Ok(KeyText(v.to_string()))
            }
            fn visit_unit<E: de::Error>(self) -> Result<KeyText, E> {
                Ok(KeyText("~".to_string()))
            }
        }
        deserializer.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Node;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("any YAML node")
            }
            fn visit_bool<E: de::Error>(self, _: bool) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_i64<E: de::Error>(self, _: i64) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_u64<E: de::Error>(self, _: u64) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Node, E> {
                Ok(if v.is_finite() {
                    Node::Leaf
                } else {
                    Node::NonFinite(v)
                })
            }
            fn visit_str<E: de::Error>(self, _: &str) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_unit<E: de::Error>(self) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_none<E: de::Error>(self) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Node, D::Error> {
                Node::deserialize(d)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element::<Spanned<Node>>()? {
                    items.push(item);
                }
                Ok(Node::Seq(items))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
                let mut entries = Vec::new();
                while let Some(KeyText(key)) = map.next_key::<KeyText>()? {
                    let value = map.next_value::<Spanned<Node>>()?;
                    entries.push((key, value));
                }
                Ok(Node::Map(entries))
            }
        }
        deserializer.deserialize_any(V)
    }
}
