//! How a row of the variable table maps its stored value to a field of `control::Params`
//! / `Inputs` / `Outputs`: each row names a [`Codec`] ([`Plain`], [`Limit`] or
//! [`Enumerated`]) and `variable_table!` (in [`crate::controller_variables`]) generates
//! `read_params`, `read_inputs`, `write_outputs` (and their inverses) and every start
//! value from it; allocation-free.

use crate::controller_variables::{law_index, null_projector_index, reference_index, task_index};
use control::{Law, NullProjector, ReferenceKind, TaskKind};
/// An FMU limit as a `control::Params` limit (`NO_LIMIT` becomes infinity), from the runtime.
pub use fmu::limit_from_fmu;
use fmu::{limit_to_fmu, read_real_array, write_real_array, ModelError, SlotRange, Values};
use std::convert::Infallible;

/// A value as held in [`Values`]: a Real, Integer or Boolean slot, or a run of slots.
pub trait Stored: Copy {
    /// Where the value lives: one slot or a [`SlotRange`].
    type Slot: Copy;
    /// The stored value (NaN, 0 or false for a slot outside the storage).
    fn load(values: &Values, slot: Self::Slot) -> Self;
    /// Stores the value (slots outside the storage are ignored).
    fn store(self, values: &mut Values, slot: Self::Slot);
}

impl Stored for f64 {
    type Slot = usize;
    fn load(values: &Values, slot: usize) -> Self {
        values.real.get(slot).copied().unwrap_or(f64::NAN)
    }
    fn store(self, values: &mut Values, slot: usize) {
        if let Some(stored) = values.real.get_mut(slot) {
            *stored = self;
        }
    }
}

impl<const N: usize> Stored for [f64; N] {
    type Slot = SlotRange;
    fn load(values: &Values, slots: SlotRange) -> Self {
        read_real_array(values, slots)
    }
    fn store(self, values: &mut Values, slots: SlotRange) {
        write_real_array(values, slots, &self);
    }
}

impl Stored for i32 {
    type Slot = usize;
    fn load(values: &Values, slot: usize) -> Self {
        values.integer.get(slot).copied().unwrap_or(0)
    }
    fn store(self, values: &mut Values, slot: usize) {
        if let Some(stored) = values.integer.get_mut(slot) {
            *stored = self;
        }
    }
}

impl Stored for bool {
    type Slot = usize;
    fn load(values: &Values, slot: usize) -> Self {
        values.boolean.get(slot).copied().unwrap_or(false)
    }
    fn store(self, values: &mut Values, slot: usize) {
        if let Some(stored) = values.boolean.get_mut(slot) {
            *stored = self;
        }
    }
}

impl<const N: usize> Stored for [bool; N] {
    type Slot = SlotRange;
    fn load(values: &Values, slots: SlotRange) -> Self {
        let mut out = [false; N];
        for (i, element) in out.iter_mut().enumerate() {
            *element = bool::load(values, slots.start + i);
        }
        out
    }
    fn store(self, values: &mut Values, slots: SlotRange) {
        for (i, element) in self.iter().take(slots.len).enumerate() {
            element.store(values, slots.start + i);
        }
    }
}

/// A stored integer that names no value of the enumeration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotEnumerated(pub i32);

/// A decoding error as the [`ModelError`] of the variable `name`.
pub trait DecodeError {
    /// The error of variable `name`.
    fn for_variable(self, name: &str) -> ModelError;
}

impl DecodeError for Infallible {
    fn for_variable(self, _: &str) -> ModelError {
        match self {}
    }
}

impl DecodeError for NotEnumerated {
    fn for_variable(self, name: &str) -> ModelError {
        ModelError::InvalidParameter {
            name: name.to_owned(),
            reason: format!("{} is not one of the enumerated values", self.0),
        }
    }
}

/// How a field of type `T` is stored: `encode` gives the stored value (also the start
/// value of the row), `decode` its inverse.
pub trait Codec<T> {
    /// The stored form.
    type Fmu: Stored;
    /// Why a stored value may not decode ([`Infallible`] when every value does).
    type Error: DecodeError;
    /// The stored value of `value`.
    fn encode(value: &T) -> Self::Fmu;
    /// The field value of `stored`.
    fn decode(stored: Self::Fmu) -> Result<T, Self::Error>;
}

/// The field is stored as it is (Reals, Booleans, Integers and arrays of them).
pub struct Plain;

impl<T: Stored> Codec<T> for Plain {
    type Fmu = T;
    type Error = Infallible;
    fn encode(value: &T) -> T {
        *value
    }
    fn decode(stored: T) -> Result<T, Infallible> {
        Ok(stored)
    }
}

/// A limit (scalar or per element): infinity is stored as [`fmu::NO_LIMIT`]
/// ([`limit_to_fmu`], [`limit_from_fmu`]).
pub struct Limit;

impl Codec<f64> for Limit {
    type Fmu = f64;
    type Error = Infallible;
    fn encode(value: &f64) -> f64 {
        limit_to_fmu(*value)
    }
    fn decode(stored: f64) -> Result<f64, Infallible> {
        Ok(limit_from_fmu(stored))
    }
}

impl<const N: usize> Codec<[f64; N]> for Limit {
    type Fmu = [f64; N];
    type Error = Infallible;
    fn encode(value: &[f64; N]) -> [f64; N] {
        value.map(limit_to_fmu)
    }
    fn decode(stored: [f64; N]) -> Result<[f64; N], Infallible> {
        Ok(stored.map(limit_from_fmu))
    }
}

/// An enumeration stored as its FMU integer.
pub trait FmuEnum: Sized {
    /// The value of an FMU integer; `None` when out of range.
    fn from_index(index: i32) -> Option<Self>;
    /// The FMU integer (inverse of `from_index`).
    fn index(&self) -> i32;
}

/// Implements [`FmuEnum`] from the enumeration's `from_index` and an index function.
macro_rules! fmu_enum {
    ($($enumeration:ty => $index:path;)*) => {$(
        impl FmuEnum for $enumeration {
            fn from_index(index: i32) -> Option<Self> {
                <$enumeration>::from_index(index)
            }
            fn index(&self) -> i32 {
                $index(*self)
            }
        }
    )*};
}

fmu_enum! {
    Law => law_index;
    TaskKind => task_index;
    ReferenceKind => reference_index;
    NullProjector => null_projector_index;
}

/// The field is an [`FmuEnum`] stored as an Integer; other integers are [`NotEnumerated`].
pub struct Enumerated;

impl<E: FmuEnum> Codec<E> for Enumerated {
    type Fmu = i32;
    type Error = NotEnumerated;
    fn encode(value: &E) -> i32 {
        value.index()
    }
    fn decode(stored: i32) -> Result<E, NotEnumerated> {
        E::from_index(stored).ok_or(NotEnumerated(stored))
    }
}

/// The field of variable `name` stored at `slot` (decoding errors name the variable).
pub fn read_field<T, C: Codec<T>>(
    values: &Values,
    slot: <C::Fmu as Stored>::Slot,
    name: &str,
) -> Result<T, ModelError> {
    C::decode(C::Fmu::load(values, slot)).map_err(|error| error.for_variable(name))
}

/// The field stored at `slot` by a codec that decodes every stored value.
pub fn read_total<T, C: Codec<T, Error = Infallible>>(
    values: &Values,
    slot: <C::Fmu as Stored>::Slot,
) -> T {
    match C::decode(C::Fmu::load(values, slot)) {
        Ok(value) => value,
        Err(never) => match never {},
    }
}

/// Stores `value` at `slot`.
pub fn write_field<T, C: Codec<T>>(values: &mut Values, slot: <C::Fmu as Stored>::Slot, value: &T) {
    C::encode(value).store(values, slot);
}
