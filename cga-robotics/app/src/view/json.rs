//! A small JSON writer for the page's data: numbers rounded to what the view needs (the file
//! stays small), non-finite numbers as `null`, and `<` escaped so that the text can stand
//! inside a `<script>` element.

use std::fmt::Write as _;

/// JSON text being written; commas are placed by the writer.
#[derive(Debug, Default)]
pub(super) struct JsonOut {
    out: String,
    /// Per open object or list: whether it has an entry yet.
    first: Vec<bool>,
}

impl JsonOut {
    fn comma(&mut self) {
        if let Some(first) = self.first.last_mut() {
            if !*first {
                self.out.push(',');
            }
            *first = false;
        }
    }

    /// Opens an object (as a value: after `key`, `item` or at the top).
    pub fn open(&mut self) {
        self.out.push('{');
        self.first.push(true);
    }

    /// Closes the innermost object.
    pub fn close(&mut self) {
        self.first.pop();
        self.out.push('}');
    }

    /// Opens a list (as a value).
    pub fn open_list(&mut self) {
        self.out.push('[');
        self.first.push(true);
    }

    /// Closes the innermost list.
    pub fn close_list(&mut self) {
        self.first.pop();
        self.out.push(']');
    }

    /// Starts an object entry; the value follows.
    pub fn key(&mut self, key: &str) -> &mut Self {
        self.comma();
        push_string(&mut self.out, key);
        self.out.push(':');
        self
    }

    /// Starts a list item; the value follows.
    pub fn item(&mut self) -> &mut Self {
        self.comma();
        self
    }

    /// `null`.
    pub fn null(&mut self) {
        self.out.push_str("null");
    }

    /// A string.
    pub fn string(&mut self, s: &str) {
        push_string(&mut self.out, s);
    }

    /// A list of strings.
    pub fn strings(&mut self, items: &[String]) {
        self.out.push('[');
        for (i, s) in items.iter().enumerate() {
            if i > 0 {
                self.out.push(',');
            }
            push_string(&mut self.out, s);
        }
        self.out.push(']');
    }

    /// A list of booleans.
    pub fn bools(&mut self, items: &[bool]) {
        self.out.push('[');
        for (i, b) in items.iter().enumerate() {
            if i > 0 {
                self.out.push(',');
            }
            self.out.push_str(if *b { "true" } else { "false" });
        }
        self.out.push(']');
    }

    /// A list of numbers with `decimals` decimals (trailing zeros dropped).
    pub fn numbers(&mut self, items: &[f64], decimals: usize) {
        self.out.push('[');
        for (i, x) in items.iter().enumerate() {
            if i > 0 {
                self.out.push(',');
            }
            push_fixed(&mut self.out, *x, decimals);
        }
        self.out.push(']');
    }

    /// A list of numbers with 4 significant digits (for plots spanning decades).
    pub fn significant(&mut self, items: &[f64]) {
        self.out.push('[');
        for (i, x) in items.iter().enumerate() {
            if i > 0 {
                self.out.push(',');
            }
            if !x.is_finite() {
                self.out.push_str("null");
            } else if *x == 0.0 {
                self.out.push('0');
            } else {
                let _ = write!(self.out, "{x:.3e}");
            }
        }
        self.out.push(']');
    }

    /// The text.
    pub fn finish(self) -> String {
        self.out
    }
}

/// `x` with `decimals` decimals, trailing zeros (and a bare point) dropped; `null` when not
/// finite.
fn push_fixed(out: &mut String, x: f64, decimals: usize) {
    if !x.is_finite() {
        out.push_str("null");
        return;
    }
    let start = out.len();
    let _ = write!(out, "{x:.decimals$}");
    if out[start..].contains('.') {
        let trimmed = out.trim_end_matches('0').trim_end_matches('.').len();
        out.truncate(trimmed);
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

/// A JSON string; `<`, `>` and `&` as `\u` escapes (safe inside HTML `<script>`).
fn push_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '<' | '>' | '&' => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c if (c as u32) < 0x20 || c == '\u{2028}' || c == '\u{2029}' => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_text_is_json_with_the_values() {
        let mut o = JsonOut::default();
        o.open();
        o.key("name").string("a</script>\"b\\\n");
        o.key("x")
            .numbers(&[1.0, -0.000001, 0.25, f64::NAN, 123.456789, -2.5], 4);
        o.key("e")
            .significant(&[0.0, 1.23456e-7, f64::INFINITY, -42.0]);
        o.key("flags").bools(&[true, false]);
        o.key("nested");
        o.open_list();
        o.item().numbers(&[], 2);
        o.item().null();
        o.close_list();
        o.close();
        let text = o.finish();
        assert!(!text.contains('<'), "{text}");
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["name"], "a</script>\"b\\\n");
        assert_eq!(
            v["x"],
            serde_json::json!([1, 0, 0.25, null, 123.4568, -2.5])
        );
        let e = v["e"].as_array().unwrap();
        assert_eq!(e[0], 0);
        assert!((e[1].as_f64().unwrap() / 1.23456e-7 - 1.0).abs() < 1e-3);
        assert!(e[2].is_null());
        assert_eq!(e[3].as_f64(), Some(-42.0));
        assert_eq!(v["flags"], serde_json::json!([true, false]));
        assert_eq!(v["nested"], serde_json::json!([[], null]));
    }
}
