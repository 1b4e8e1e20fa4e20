//! Versioned, position-independent byte format of a saved FMU state
//! (`fmi2SerializeFMUstate`/`fmi2DeSerializeFMUstate`), little-endian throughout:
//!
//! ```text
//! magic "RTSCFMU\0" | version u32 | guid len u32 + bytes | time f64 | state u8 | stale u8
//! | n u32 + n×f64 (Reals) | n u32 + n×i32 (Integers) | n u32 + n×u8 (Booleans)
//! | n u32 + n×f64 (model internal state)
//! ```

use crate::state_machine::MachineState;
use crate::variable::Values;
use thiserror::Error;

/// First bytes of every serialized state.
pub const MAGIC: [u8; 8] = *b"RTSCFMU\0";
/// Current format version.
pub const FORMAT_VERSION: u32 = 1;

/// A complete instance state in the layer's terms.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSnapshot {
    /// Current communication time [s].
    pub time: f64,
    /// State-machine state.
    pub machine_state: MachineState,
    /// Whether outputs must be recomputed before the next get.
    pub outputs_stale: bool,
    /// Variable values.
    pub values: Values,
    /// The model's internal state ([`crate::FmuModel::write_state`]).
    pub model_state: Vec<f64>,
}

/// Why a byte buffer is not a state of this FMU.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum StateFormatError {
    /// Wrong magic bytes.
    #[error("not a serialized FMU state of this layer")]
    BadMagic,
    /// Written by another format version.
    #[error("unsupported FMU state format version {0} (expected {FORMAT_VERSION})")]
    UnsupportedVersion(u32),
    /// Written by another FMU.
    #[error("FMU state belongs to GUID {0:?}")]
    ForeignGuid(String),
    /// Truncated or with trailing bytes.
    #[error("FMU state has the wrong length")]
    BadLength,
    /// Invalid state-machine code or Boolean byte.
    #[error("FMU state holds an invalid {0}")]
    BadField(&'static str),
    /// Variable counts differ from this FMU's table.
    #[error("FMU state has {found} {kind} values, expected {expected}")]
    CountMismatch {
        /// Base type.
        kind: &'static str,
        /// Expected count.
        expected: usize,
        /// Count in the buffer.
        found: usize,
    },
}

/// Serializes `snapshot` of the FMU with `guid` into the versioned byte format.
pub fn serialize_state(guid: &str, snapshot: &StateSnapshot) -> Vec<u8> {
    let v = &snapshot.values;
    let mut out = Vec::with_capacity(
        64 + guid.len()
            + 8 * (v.real.len() + snapshot.model_state.len())
            + 4 * v.integer.len()
            + v.boolean.len(),
    );
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    write_len(&mut out, guid.len());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&snapshot.time.to_le_bytes());
    out.push(snapshot.machine_state.code());
    out.push(u8::from(snapshot.outputs_stale));
    write_len(&mut out, v.real.len());
    v.real
        .iter()
        .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
    write_len(&mut out, v.integer.len());
    v.integer
        .iter()
        .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
    write_len(&mut out, v.boolean.len());
    v.boolean.iter().for_each(|&x| out.push(u8::from(x)));
    write_len(&mut out, snapshot.model_state.len());
    snapshot
        .model_state
        .iter()
        .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
    out
}

fn write_len(out: &mut Vec<u8>, len: usize) {
    out.extend_from_slice(&u32::try_from(len).unwrap_or(u32::MAX).to_le_bytes());
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], StateFormatError> {
        if self.bytes.len() < n {
            return Err(StateFormatError::BadLength);
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], StateFormatError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    fn u32(&mut self) -> Result<u32, StateFormatError> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    fn count(&mut self, kind: &'static str, expected: usize) -> Result<usize, StateFormatError> {
        let found = self.u32()? as usize;
        if found != expected {
            return Err(StateFormatError::CountMismatch {
                kind,
                expected,
                found,
            });
        }
        Ok(found)
    }
}

/// Parses a buffer written by [`serialize_state`] for the FMU with `guid` and the given
/// numbers of (Real, Integer, Boolean) slots.
pub fn deserialize_state(
    guid: &str,
    slot_counts: (usize, usize, usize),
    bytes: &[u8],
) -> Result<StateSnapshot, StateFormatError> {
    let mut r = Reader { bytes };
    if r.array::<8>()? != MAGIC {
        return Err(StateFormatError::BadMagic);
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(StateFormatError::UnsupportedVersion(version));
    }
    let guid_len = r.u32()? as usize;
    let stored_guid = r.take(guid_len)?;
    if stored_guid != guid.as_bytes() {
        return Err(StateFormatError::ForeignGuid(
            String::from_utf8_lossy(stored_guid).into_owned(),
        ));
    }
    let time = f64::from_le_bytes(r.array()?);
    let machine_state = MachineState::from_code(r.array::<1>()?[0])
        .ok_or(StateFormatError::BadField("machine state"))?;
    let outputs_stale = match r.array::<1>()?[0] {
        0 => false,
        1 => true,
        _ => return Err(StateFormatError::BadField("stale flag")),
    };
    let n = r.count("Real", slot_counts.0)?;
    let real = (0..n)
        .map(|_| Ok(f64::from_le_bytes(r.array()?)))
        .collect::<Result<Vec<_>, _>>()?;
    let n = r.count("Integer", slot_counts.1)?;
    let integer = (0..n)
        .map(|_| Ok(i32::from_le_bytes(r.array()?)))
        .collect::<Result<Vec<_>, _>>()?;
    let n = r.count("Boolean", slot_counts.2)?;
    let boolean = (0..n)
        .map(|_| match r.array::<1>()?[0] {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(StateFormatError::BadField("Boolean value")),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let n = r.u32()? as usize;
    if r.bytes.len() != n * 8 {
        return Err(StateFormatError::BadLength);
    }
    let model_state = (0..n)
        .map(|_| Ok(f64::from_le_bytes(r.array()?)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(StateSnapshot {
        time,
        machine_state,
        outputs_stale,
        values: Values {
            real,
            integer,
            boolean,
        },
        model_state,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snapshot() -> StateSnapshot {
        StateSnapshot {
            time: 0.25,
            machine_state: MachineState::StepComplete,
            outputs_stale: true,
            values: Values {
                real: vec![1.5, -2.0, f64::MIN_POSITIVE],
                integer: vec![4, -7],
                boolean: vec![true, false],
            },
            model_state: vec![3.0, 9.5],
        }
    }

    #[test]
    fn round_trips_exactly() {
        let bytes = serialize_state("{g}", &snapshot());
        assert_eq!(deserialize_state("{g}", (3, 2, 2), &bytes), Ok(snapshot()));
    }

    #[test]
    fn rejects_foreign_truncated_and_mismatched_buffers() {
        let bytes = serialize_state("{g}", &snapshot());
        assert!(matches!(
            deserialize_state("{h}", (3, 2, 2), &bytes),
            Err(StateFormatError::ForeignGuid(_))
        ));
        assert_eq!(
            deserialize_state("{g}", (3, 2, 2), &bytes[..bytes.len() - 1]),
            Err(StateFormatError::BadLength)
        );
        assert!(matches!(
            deserialize_state("{g}", (4, 2, 2), &bytes),
            Err(StateFormatError::CountMismatch { .. })
        ));
        let mut wrong_version = bytes.clone();
        wrong_version[8] = 9;
        assert_eq!(
            deserialize_state("{g}", (3, 2, 2), &wrong_version),
            Err(StateFormatError::UnsupportedVersion(9))
        );
        let mut wrong_magic = bytes;
        wrong_magic[0] = b'X';
        assert_eq!(
            deserialize_state("{g}", (3, 2, 2), &wrong_magic),
            Err(StateFormatError::BadMagic)
        );
    }
}
