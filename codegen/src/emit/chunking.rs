//! Splitting a long straight-line body into parts compiled as separate functions.
//!
//! LLVM's time on one huge basic block grows faster than linearly with its length,
//! so bodies longer than a threshold are cut into consecutive parts of at most
//! `max_lets` `let`s. A value defined in one part and read in a later one travels
//! through a scratch array: the defining part stores it (`w[k] = xN;`), the reading
//! part loads it (`let xN = w[k];`). Each output assignment goes to the part that
//! defines the last value it reads. Operations and their order are unchanged, so
//! results are bit-identical to the unsplit body.

use std::collections::{BTreeMap, BTreeSet};

use super::straight_line::StraightLineBody;

/// One part of a split body.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Part {
    /// Statements, without indentation: loads, `let`s, output writes, stores.
    pub statements: Vec<String>,
}

/// A body split into parts sharing a scratch array of `scratch_len` doubles.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct SplitBody {
    pub parts: Vec<Part>,
    pub scratch_len: usize,
}

fn is_identifier_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// The emitted value names (`x` followed by digits, as whole words) in `text`.
fn value_names(text: &str) -> impl Iterator<Item = &str> {
    let bytes = text.as_bytes();
    let mut i = 0;
    std::iter::from_fn(move || {
        while i < bytes.len() {
            let start = i;
            let at_word_start = start == 0 || !is_identifier_char(bytes[start - 1]);
            if at_word_start && bytes[start] == b'x' {
                let mut end = start + 1;
                while end < bytes.len() && bytes[end].is_ascii_digit() {
                    end += 1;
                }
                let whole_word = end == bytes.len() || !is_identifier_char(bytes[end]);
                i = end.max(start + 1);
                if end > start + 1 && whole_word {
                    return Some(&text[start..end]);
                }
            } else {
                i += 1;
            }
        }
        None
    })
}

/// Names a `let` defines: `let xN = …;` or `let (xS, xC) = …;`.
fn defined_names(statement: &str) -> Vec<&str> {
    let head = statement
        .strip_prefix("let ")
        .and_then(|rest| rest.split(" = ").next())
        .unwrap_or("");
    value_names(head).collect()
}

/// Values moving between parts: their scratch slots, and per part what it loads/stores.
struct Transfers<'a> {
    slot_of: BTreeMap<&'a str, usize>,
    loads: Vec<Vec<(&'a str, usize)>>,
    loaded: Vec<BTreeSet<&'a str>>,
    stores: Vec<Vec<(&'a str, usize)>>,
}

impl<'a> Transfers<'a> {
    /// Makes `name` (defined in part `from`) available in part `into`.
    fn import(&mut self, name: &'a str, from: usize, into: usize) {
        let next = self.slot_of.len();
        let stores = &mut self.stores;
        let slot = *self.slot_of.entry(name).or_insert_with(|| {
            stores[from].push((name, next));
            next
        });
        if self.loaded[into].insert(name) {
            self.loads[into].push((name, slot));
        }
    }
}

/// Splits `body` into parts of at most `max_lets` `let`s (`None` if it is not longer).
pub(crate) fn split_body(body: &StraightLineBody, max_lets: usize) -> Option<SplitBody> {
    if max_lets == 0 || body.lets.len() <= max_lets {
        return None;
    }
    let part_count = body.lets.len().div_ceil(max_lets);
    let mut defined_in: BTreeMap<&str, usize> = BTreeMap::new();
    for (index, statement) in body.lets.iter().enumerate() {
        for name in defined_names(statement) {
            defined_in.insert(name, index / max_lets);
        }
    }
    let mut lets: Vec<Vec<&str>> = vec![Vec::new(); part_count];
    let mut writes: Vec<Vec<&str>> = vec![Vec::new(); part_count];
    let mut transfers = Transfers {
        slot_of: BTreeMap::new(),
        loads: vec![Vec::new(); part_count],
        loaded: vec![BTreeSet::new(); part_count],
        stores: vec![Vec::new(); part_count],
    };
    for (index, statement) in body.lets.iter().enumerate() {
        let part = index / max_lets;
        for name in value_names(statement) {
            if let Some(&from) = defined_in.get(name) {
                if from != part {
                    transfers.import(name, from, part);
                }
            }
        }
        lets[part].push(statement);
    }
    for statement in &body.writes {
        let part = value_names(statement)
            .filter_map(|name| defined_in.get(name).copied())
            .max()
            .unwrap_or(0);
        for name in value_names(statement) {
            if let Some(&from) = defined_in.get(name) {
                if from != part {
                    transfers.import(name, from, part);
                }
            }
        }
        writes[part].push(statement);
    }
    let parts = (0..part_count)
        .map(|p| {
            let mut statements = Vec::new();
            statements.extend(
                transfers.loads[p]
                    .iter()
                    .map(|(name, slot)| format!("let {name} = w[{slot}];")),
            );
            statements.extend(lets[p].iter().map(|s| (*s).to_owned()));
            statements.extend(writes[p].iter().map(|s| (*s).to_owned()));
            statements.extend(
                transfers.stores[p]
                    .iter()
                    .map(|(name, slot)| format!("w[{slot}] = {name};")),
            );
            Part { statements }
        })
        .collect();
    Some(SplitBody {
        parts,
        scratch_len: transfers.slot_of.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_whole_words_only() {
        let text = "let (x1, x22) = x3.sin_cos(); out.matrix[0] = x4 * max5 + dq[1] + x;";
        let names: Vec<&str> = value_names(text).collect();
        assert_eq!(names, ["x1", "x22", "x3", "x4"]);
        assert_eq!(
            defined_names("let (x1, x22) = x3.sin_cos();"),
            ["x1", "x22"]
        );
        assert_eq!(defined_names("let x7 = x1 + x2;"), ["x7"]);
    }

    #[test]
    fn values_cross_parts_through_the_scratch_array() {
        let body = StraightLineBody {
            lets: vec![
                "let x0 = q[0] + q[1];".into(),
                "let x1 = x0 * x0;".into(),
                "let x2 = x0 - q[2];".into(),
                "let x3 = x1 * x2;".into(),
            ],
            writes: vec!["out[0] = x1;".into(), "out[1] = x3 + x0;".into()],
            ..StraightLineBody::default()
        };
        assert!(split_body(&body, 4).is_none());
        let split = split_body(&body, 2).unwrap();
        assert_eq!(split.scratch_len, 2);
        assert_eq!(
            split.parts[0].statements,
            [
                "let x0 = q[0] + q[1];",
                "let x1 = x0 * x0;",
                "out[0] = x1;",
                "w[0] = x0;",
                "w[1] = x1;"
            ]
        );
        assert_eq!(
            split.parts[1].statements,
            [
                "let x0 = w[0];",
                "let x1 = w[1];",
                "let x2 = x0 - q[2];",
                "let x3 = x1 * x2;",
                "out[1] = x3 + x0;"
            ]
        );
    }
}
