//! Splitting a long straight-line body into parts compiled as separate functions.
//!
//! LLVM's time on one huge basic block grows faster than linearly with its length,
//! so bodies longer than a threshold are cut into consecutive parts of at most
//! `max_lets` `let`s. A value defined in one part and read in a later one travels
//! through a scratch array: the defining part stores it (`w[k] = xN;`), the reading
//! part loads it (`let xN = w[k];`). Works on language-neutral [`Statement`]s, so the
//! Rust and C back-ends split identically. Each output assignment goes to the part that
//! defines the last value it reads. Operations and their order are unchanged, so
//! results are bit-identical to the unsplit body.

use std::collections::{BTreeMap, BTreeSet};

use super::straight_line::{Statement, StraightLineBody};

/// One part of a split body.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Part {
    /// Loads, bindings, output writes, stores.
    pub statements: Vec<Statement>,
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
pub(crate) fn value_names(text: &str) -> impl Iterator<Item = &str> {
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
        for name in statement.defined_names() {
            defined_in.insert(name, index / max_lets);
        }
    }
    let mut lets: Vec<Vec<&Statement>> = vec![Vec::new(); part_count];
    let mut writes: Vec<Vec<&Statement>> = vec![Vec::new(); part_count];
    let mut transfers = Transfers {
        slot_of: BTreeMap::new(),
        loads: vec![Vec::new(); part_count],
        loaded: vec![BTreeSet::new(); part_count],
        stores: vec![Vec::new(); part_count],
    };
    for (index, statement) in body.lets.iter().enumerate() {
        let part = index / max_lets;
        for name in value_names(statement.read_text()) {
            if let Some(&from) = defined_in.get(name) {
                if from != part {
                    transfers.import(name, from, part);
                }
            }
        }
        lets[part].push(statement);
    }
    for statement in &body.writes {
        let part = value_names(statement.read_text())
            .filter_map(|name| defined_in.get(name).copied())
            .max()
            .unwrap_or(0);
        for name in value_names(statement.read_text()) {
            if let Some(&from) = defined_in.get(name) {
                if from != part {
                    transfers.import(name, from, part);
                }
            }
        }
        writes[part].push(statement);
    }
    let parts =
        (0..part_count)
            .map(|p| {
                let mut statements = Vec::new();
                statements.extend(
                    transfers.loads[p]
                        .iter()
                        .map(|(name, slot)| Statement::Load {
                            name: (*name).to_owned(),
                            slot: *slot,
                        }),
                );
                statements.extend(lets[p].iter().map(|s| (*s).clone()));
                statements.extend(writes[p].iter().map(|s| (*s).clone()));
                statements.extend(transfers.stores[p].iter().map(|(name, slot)| {
                    Statement::Store {
                        name: (*name).to_owned(),
                        slot: *slot,
                    }
                }));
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
    use crate::emit::straight_line::Dialect;

    fn let_(name: &str, value: &str) -> Statement {
        Statement::Let {
            name: name.into(),
            value: value.into(),
        }
    }

    fn write(target: &str, value: &str) -> Statement {
        Statement::Write {
            target: target.into(),
            value: value.into(),
        }
    }

    #[test]
    fn names_are_whole_words_only() {
        let text = "x3.sin_cos(); out.matrix[0] = x4 * max5 + dq[1] + x;";
        let names: Vec<&str> = value_names(text).collect();
        assert_eq!(names, ["x3", "x4"]);
        let sin_cos = Statement::SinCos {
            sine: "x1".into(),
            cosine: "x22".into(),
            arg: "x3".into(),
        };
        assert_eq!(sin_cos.defined_names(), ["x1", "x22"]);
        assert_eq!(let_("x7", "x1 + x2").defined_names(), ["x7"]);
    }

    #[test]
    fn values_cross_parts_through_the_scratch_array() {
        let body = StraightLineBody {
            lets: vec![
                let_("x0", "q[0] + q[1]"),
                let_("x1", "x0 * x0"),
                let_("x2", "x0 - q[2]"),
                let_("x3", "x1 * x2"),
            ],
            writes: vec![write("out[0]", "x1"), write("out[1]", "x3 + x0")],
            ..StraightLineBody::default()
        };
        assert!(split_body(&body, 4).is_none());
        let split = split_body(&body, 2).unwrap();
        assert_eq!(split.scratch_len, 2);
        let rendered = |part: &Part, dialect| -> Vec<String> {
            part.statements.iter().map(|s| s.render(dialect)).collect()
        };
        assert_eq!(
            rendered(&split.parts[0], Dialect::Rust),
            [
                "let x0 = q[0] + q[1];",
                "let x1 = x0 * x0;",
                "out[0] = x1;",
                "w[0] = x0;",
                "w[1] = x1;"
            ]
        );
        assert_eq!(
            rendered(&split.parts[1], Dialect::Rust),
            [
                "let x0 = w[0];",
                "let x1 = w[1];",
                "let x2 = x0 - q[2];",
                "let x3 = x1 * x2;",
                "out[1] = x3 + x0;"
            ]
        );
        assert_eq!(
            rendered(&split.parts[1], Dialect::C)[..3],
            [
                "const double x0 = w[0];",
                "const double x1 = w[1];",
                "const double x2 = x0 - q[2];",
            ]
        );
    }
}
