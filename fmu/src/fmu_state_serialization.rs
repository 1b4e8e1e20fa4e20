//! The serialized FMU state (`fmi2SerializeFMUstate`/`fmi2DeSerializeFMUstate`): one
//! versioned serde envelope, encoded as CBOR (RFC 8949, crate `ciborium`), followed by
//! the CRC-32 (IEEE) of those CBOR bytes, 4 bytes little-endian:
//!
//! ```text
//! CBOR map { format: "rtsc-fmu-state", version: 2, guid: "{…}", time: f64,
//!            machine_state: "StepComplete", outputs_stale: bool,
//!            values: { real: [f64…], integer: [i32…], boolean: [bool…] },
//!            model: <the model's FmuModel::State> }  ‖  CRC-32 (u32 LE)
//! ```
//!
//! Floats are written in the shortest CBOR width that holds them exactly, so every f64
//! reads back bit for bit. Reading checks, in this order and each with its own message:
//! the length (truncated), the checksum (flipped or appended bytes), the format name and
//! version, the GUID, every field's type, the variable counts against this FMU's table,
//! finiteness of every Real, and the machine state's name; the model then checks its own
//! state ([`crate::FmuModel::restore_state`]). `format`, `version` and `guid` are read
//! before anything else, and stay in every later version of the format.

use crate::state_machine::MachineState;
use crate::variable::{BaseType, Values, VariableTable};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use thiserror::Error;

/// The `format` field of every serialized state of this layer.
pub const FORMAT: &str = "rtsc-fmu-state";
/// Current format version (1 was the hand-written byte layout before serde).
pub const FORMAT_VERSION: u32 = 2;
/// First bytes of a version-1 state (recognised only to say so).
const VERSION_1_MAGIC: &[u8; 8] = b"RTSCFMU\0";
/// Length of the CRC-32 trailer.
const CHECKSUM_LEN: usize = 4;

/// A complete instance state in the layer's terms, borrowed for writing.
#[derive(Clone, Copy, Debug)]
pub struct StateRef<'a, S> {
    /// Current communication time [s].
    pub time: f64,
    /// State-machine state.
    pub machine_state: MachineState,
    /// Whether outputs must be recomputed before the next get.
    pub outputs_stale: bool,
    /// Variable values.
    pub values: &'a Values,
    /// The model's internal state ([`crate::FmuModel::state`]).
    pub model: &'a S,
}

/// A state read back by [`deserialize_state`] (checked against the FMU's table; the model
/// part is checked by the model).
#[derive(Clone, Debug, PartialEq)]
pub struct DecodedState<S> {
    /// Communication time [s].
    pub time: f64,
    /// State-machine state.
    pub machine_state: MachineState,
    /// Whether outputs must be recomputed before the next get.
    pub outputs_stale: bool,
    /// Variable values.
    pub values: Values,
    /// The model's internal state.
    pub model: S,
}

/// Why a byte buffer is not a state this FMU can continue from.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum StateFormatError {
    /// Shorter than its content says.
    #[error(
        "serialized FMU state is truncated or corrupted: its CBOR envelope does not end \
         within the {found} bytes, and the CRC-32 does not match"
    )]
    Truncated {
        /// Length received.
        found: usize,
    },
    /// The checksum does not match: bytes were flipped, changed or appended.
    #[error(
        "serialized FMU state is corrupted: CRC-32 {stored:#010x} stored, {computed:#010x} \
         computed over its {len} bytes (flipped, changed or appended bytes)"
    )]
    ChecksumMismatch {
        /// Checksum in the trailer.
        stored: u32,
        /// Checksum of the content.
        computed: u32,
        /// Length of the content.
        len: usize,
    },
    /// The version-1 byte layout of earlier builds.
    #[error(
        "serialized FMU state has format version 1 (the hand-written layout of earlier \
         builds); this FMU reads version {FORMAT_VERSION} only"
    )]
    Version1,
    /// The checksum matches but the content is not an envelope of this layer.
    #[error("serialized FMU state is not readable: {0}")]
    Malformed(String),
    /// Another format.
    #[error("serialized FMU state has format {0:?}, expected {FORMAT:?}")]
    ForeignFormat(String),
    /// Written by another format version.
    #[error(
        "serialized FMU state has format version {0}, this FMU reads version {FORMAT_VERSION}"
    )]
    UnsupportedVersion(u32),
    /// Written by another FMU.
    #[error("serialized FMU state belongs to GUID {found:?}, this FMU is {expected:?}")]
    ForeignGuid {
        /// GUID in the state.
        found: String,
        /// This FMU's GUID.
        expected: String,
    },
    /// Variable counts differ from this FMU's table.
    #[error("serialized FMU state has {found} {kind} values, this FMU has {expected}")]
    CountMismatch {
        /// Base type.
        kind: &'static str,
        /// Expected count.
        expected: usize,
        /// Count in the buffer.
        found: usize,
    },
    /// A Real variable's value is NaN or infinite.
    #[error("serialized FMU state: the value {value} of {variable} is not finite")]
    NonFinite {
        /// Variable name.
        variable: String,
        /// The value.
        value: f64,
    },
    /// The state could not be encoded.
    #[error("FMU state could not be serialized: {0}")]
    Encoding(String),
}

/// Machine states are written by name, and an unknown name is refused by name.
mod machine_state_name {
    use super::*;

    pub fn serialize<S: Serializer>(state: &MachineState, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(state.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<MachineState, D::Error> {
        let name = String::deserialize(d)?;
        MachineState::from_name(&name).ok_or_else(|| {
            let known: Vec<&str> = MachineState::ALL.iter().map(|s| s.name()).collect();
            serde::de::Error::custom(format!(
                "unknown machine state {name:?} (one of {})",
                known.join(", ")
            ))
        })
    }
}

/// What is written.
#[derive(Serialize)]
struct EnvelopeOut<'a, S> {
    format: &'a str,
    version: u32,
    guid: &'a str,
    time: f64,
    #[serde(with = "machine_state_name")]
    machine_state: MachineState,
    outputs_stale: bool,
    values: &'a Values,
    model: &'a S,
}

/// The fields every version has, read first (the others are skipped).
#[derive(Deserialize)]
struct Header {
    format: String,
    version: u32,
    guid: String,
}

/// What is read.
#[derive(Deserialize)]
#[serde(bound = "S: DeserializeOwned")]
struct EnvelopeIn<S> {
    time: f64,
    #[serde(with = "machine_state_name")]
    machine_state: MachineState,
    outputs_stale: bool,
    values: Values,
    model: S,
}

/// Serializes `state` of the FMU with `guid` and variable `table` (CBOR envelope, then
/// its CRC-32). A state [`deserialize_state`] would refuse (a non-finite Real) is not
/// written.
pub fn serialize_state<S: Serialize>(
    guid: &str,
    table: &VariableTable,
    state: &StateRef<'_, S>,
) -> Result<Vec<u8>, StateFormatError> {
    check_values(table, state.values)?;
    let envelope = EnvelopeOut {
        format: FORMAT,
        version: FORMAT_VERSION,
        guid,
        time: state.time,
        machine_state: state.machine_state,
        outputs_stale: state.outputs_stale,
        values: state.values,
        model: state.model,
    };
    let mut bytes = Vec::with_capacity(64 + 9 * state.values.real.len());
    ciborium::into_writer(&envelope, &mut bytes)
        .map_err(|e| StateFormatError::Encoding(e.to_string()))?;
    let checksum = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    Ok(bytes)
}

/// Decodes one CBOR item of type `T` that must span all of `content`.
fn decode<T: DeserializeOwned>(content: &[u8]) -> Result<T, DecodeError> {
    let mut reader = content;
    let value = ciborium::from_reader(&mut reader).map_err(|e| match e {
        ciborium::de::Error::Io(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            DecodeError::EndOfInput
        }
        ciborium::de::Error::Io(io) => DecodeError::Other(io.to_string()),
        ciborium::de::Error::Syntax(offset) => {
            DecodeError::Other(format!("invalid CBOR at byte {offset}"))
        }
        ciborium::de::Error::Semantic(_, message) => DecodeError::Other(message),
        ciborium::de::Error::RecursionLimitExceeded => {
            DecodeError::Other("CBOR nested too deeply".to_owned())
        }
    })?;
    if reader.is_empty() {
        Ok(value)
    } else {
        Err(DecodeError::Other(format!(
            "{} bytes follow the envelope",
            reader.len()
        )))
    }
}

enum DecodeError {
    EndOfInput,
    Other(String),
}

impl DecodeError {
    fn into_format_error(self, len: usize) -> StateFormatError {
        match self {
            DecodeError::EndOfInput => StateFormatError::Truncated { found: len },
            DecodeError::Other(message) => StateFormatError::Malformed(message),
        }
    }
}

/// Parses a buffer written by [`serialize_state`] for the FMU with `guid` and variable
/// `table`; the model state is returned as decoded, for the model to check.
pub fn deserialize_state<S: DeserializeOwned>(
    guid: &str,
    table: &VariableTable,
    bytes: &[u8],
) -> Result<DecodedState<S>, StateFormatError> {
    if bytes.starts_with(VERSION_1_MAGIC) {
        return Err(StateFormatError::Version1);
    }
    if bytes.len() <= CHECKSUM_LEN {
        return Err(StateFormatError::Truncated { found: bytes.len() });
    }
    let (content, trailer) = bytes.split_at(bytes.len() - CHECKSUM_LEN);
    let mut stored = [0u8; CHECKSUM_LEN];
    stored.copy_from_slice(trailer);
    let stored = u32::from_le_bytes(stored);
    let computed = crc32fast::hash(content);
    if stored != computed {
        // A content that ends early was cut off; anything else was altered.
        return Err(match decode::<Header>(content) {
            Err(DecodeError::EndOfInput) => StateFormatError::Truncated { found: bytes.len() },
            _ => StateFormatError::ChecksumMismatch {
                stored,
                computed,
                len: content.len(),
            },
        });
    }
    let header: Header = decode(content).map_err(|e| e.into_format_error(bytes.len()))?;
    if header.format != FORMAT {
        return Err(StateFormatError::ForeignFormat(header.format));
    }
    if header.version != FORMAT_VERSION {
        return Err(StateFormatError::UnsupportedVersion(header.version));
    }
    if header.guid != guid {
        return Err(StateFormatError::ForeignGuid {
            found: header.guid,
            expected: guid.to_owned(),
        });
    }
    let envelope: EnvelopeIn<S> = decode(content).map_err(|e| e.into_format_error(bytes.len()))?;
    check_values(table, &envelope.values)?;
    Ok(DecodedState {
        time: envelope.time,
        machine_state: envelope.machine_state,
        outputs_stale: envelope.outputs_stale,
        values: envelope.values,
        model: envelope.model,
    })
}

/// The variable counts of `values` are the table's, and every Real is finite.
fn check_values(table: &VariableTable, values: &Values) -> Result<(), StateFormatError> {
    let (reals, integers, booleans) = table.slot_counts();
    for (kind, expected, found) in [
        ("Real", reals, values.real.len()),
        ("Integer", integers, values.integer.len()),
        ("Boolean", booleans, values.boolean.len()),
    ] {
        if found != expected {
            return Err(StateFormatError::CountMismatch {
                kind,
                expected,
                found,
            });
        }
    }
    if let Some((slot, &value)) = values.real.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        let variable = table
            .variables()
            .iter()
            .enumerate()
            .find(|(_, v)| v.base_type() == BaseType::Real && v.slot == slot)
            .map_or_else(
                || format!("Real slot {slot}"),
                |(vr, v)| format!("{} (value reference {vr})", v.name),
            );
        return Err(StateFormatError::NonFinite { variable, value });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variable::{Attributes, Causality, Variability};

    /// A model state with a nested array, as the FMU models have.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    struct ModelState {
        filter: Vec<f64>,
        words: [u64; 2],
    }

    fn table() -> VariableTable {
        let mut t = VariableTable::new();
        let a = Attributes::default();
        t.add_real("x", Causality::Input, Variability::Continuous, 0.0, &a);
        t.add_real("y", Causality::Output, Variability::Continuous, 0.0, &a);
        t.add_real("z", Causality::Output, Variability::Continuous, 0.0, &a);
        t.add_integer("n", Causality::Parameter, Variability::Fixed, 1, None, &a);
        t.add_boolean("b", Causality::Parameter, Variability::Fixed, false, &a);
        t
    }

    fn values() -> Values {
        Values {
            real: vec![1.5, -0.0, f64::MIN_POSITIVE / 3.0],
            integer: vec![-7],
            boolean: vec![true],
        }
    }

    fn model() -> ModelState {
        ModelState {
            filter: vec![0.1, 1e300, -2.5e-310],
            words: [u64::MAX, 3],
        }
    }

    fn bytes() -> Vec<u8> {
        let (values, model) = (values(), model());
        let state = StateRef {
            time: 0.25,
            machine_state: MachineState::StepComplete,
            outputs_stale: true,
            values: &values,
            model: &model,
        };
        serialize_state("{g}", &table(), &state).expect("encode")
    }

    fn read(bytes: &[u8]) -> Result<DecodedState<ModelState>, StateFormatError> {
        deserialize_state("{g}", &table(), bytes)
    }

    /// The CBOR content as a generic value, changed by `edit`, re-encoded with a valid CRC.
    fn tampered(edit: impl FnOnce(&mut Vec<(ciborium::Value, ciborium::Value)>)) -> Vec<u8> {
        let bytes = bytes();
        let content = &bytes[..bytes.len() - CHECKSUM_LEN];
        let mut value: ciborium::Value = ciborium::from_reader(content).expect("CBOR");
        edit(value.as_map_mut().expect("a map"));
        let mut out = Vec::new();
        ciborium::into_writer(&value, &mut out).expect("encode");
        let checksum = crc32fast::hash(&out);
        out.extend_from_slice(&checksum.to_le_bytes());
        out
    }

    fn field<'a>(
        map: &'a mut [(ciborium::Value, ciborium::Value)],
        name: &str,
    ) -> &'a mut ciborium::Value {
        &mut map
            .iter_mut()
            .find(|(k, _)| k.as_text() == Some(name))
            .expect("field present")
            .1
    }

    #[test]
    fn round_trips_bit_for_bit() {
        let decoded = read(&bytes()).expect("a valid state");
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&decoded.values.real), bits(&values().real));
        assert_eq!(bits(&decoded.model.filter), bits(&model().filter));
        assert_eq!(decoded.values, values());
        assert_eq!(decoded.model, model());
        assert_eq!(decoded.time, 0.25);
        assert_eq!(decoded.machine_state, MachineState::StepComplete);
        assert!(decoded.outputs_stale);
    }

    /// Every corruption gives its own error; none panics.
    #[test]
    fn each_corruption_is_refused_with_its_own_error() {
        let good = bytes();
        for cut in [0, 1, 4, 5, good.len() / 2, good.len() - 5, good.len() - 1] {
            assert!(
                matches!(read(&good[..cut]), Err(StateFormatError::Truncated { .. })),
                "cut at {cut}: {:?}",
                read(&good[..cut])
            );
        }
        for position in 0..good.len() {
            let mut flipped = good.clone();
            flipped[position] ^= 0x10;
            let error = read(&flipped).expect_err("a flipped byte");
            assert!(
                matches!(
                    error,
                    StateFormatError::ChecksumMismatch { .. } | StateFormatError::Truncated { .. }
                ),
                "flip at {position}: {error}"
            );
        }
        let mut appended = good.clone();
        appended.push(0);
        assert!(matches!(
            read(&appended),
            Err(StateFormatError::ChecksumMismatch { .. })
        ));
        let mut version_1 = VERSION_1_MAGIC.to_vec();
        version_1.extend_from_slice(&1u32.to_le_bytes());
        assert_eq!(read(&version_1), Err(StateFormatError::Version1));

        let version = tampered(|m| *field(m, "version") = 3.into());
        assert_eq!(read(&version), Err(StateFormatError::UnsupportedVersion(3)));
        let format = tampered(|m| *field(m, "format") = "other".into());
        assert!(matches!(
            read(&format),
            Err(StateFormatError::ForeignFormat(_))
        ));
        assert!(matches!(
            deserialize_state::<ModelState>("{h}", &table(), &good),
            Err(StateFormatError::ForeignGuid { .. })
        ));
        let machine = tampered(|m| *field(m, "machine_state") = "Stepping".into());
        let error = read(&machine).expect_err("unknown machine state");
        assert!(
            error
                .to_string()
                .contains("unknown machine state \"Stepping\""),
            "{error}"
        );
        let short = tampered(|m| {
            let values = field(m, "values").as_map_mut().expect("values");
            field(values, "real").as_array_mut().expect("reals").pop();
        });
        assert_eq!(
            read(&short),
            Err(StateFormatError::CountMismatch {
                kind: "Real",
                expected: 3,
                found: 2
            })
        );
        let nan = tampered(|m| {
            let values = field(m, "values").as_map_mut().expect("values");
            field(values, "real").as_array_mut().expect("reals")[1] = f64::NAN.into();
        });
        let error = read(&nan).expect_err("a NaN Real");
        assert!(
            error
                .to_string()
                .contains("y (value reference 1) is not finite"),
            "{error}"
        );
        let wrong_type = tampered(|m| *field(m, "time") = "noon".into());
        assert!(matches!(
            read(&wrong_type),
            Err(StateFormatError::Malformed(_))
        ));
        let missing = tampered(|m| m.retain(|(k, _)| k.as_text() != Some("model")));
        let error = read(&missing).expect_err("no model state");
        assert!(
            error.to_string().contains("missing field `model`"),
            "{error}"
        );
        let model_array = tampered(|m| {
            let model = field(m, "model").as_map_mut().expect("model");
            field(model, "words").as_array_mut().expect("words").pop();
        });
        assert!(matches!(
            read(&model_array),
            Err(StateFormatError::Malformed(_))
        ));
    }
}
