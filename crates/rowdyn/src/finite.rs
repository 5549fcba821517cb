//! The last guard before any output: a serializer that walks a result and
//! refuses the first non-finite number, naming its key.
//!
//! `serde_json` writes `NaN` and `±inf` as `null`, indistinguishable from a
//! method that was skipped; an `inf` RMSE printed as `null` "without a
//! reason" is exactly the confident wrong answer rowdyn must never give.
//! Upstream checks (plausibility after parsing, the solvers' status) make
//! this unreachable for data the checks know; this guard makes it
//! unreachable for everything else.

use serde::ser::{self, Serialize};

/// Why a value cannot be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FiniteError {
    /// A non-finite number at a key path such as `boat_accel.m_sys.rmse_mps2`.
    #[error("refusing to write a non-finite number ({value}) at `{path}`: the result is not plausible")]
    NonFinite {
        /// Dotted key path (`[3]` for array elements).
        path: String,
        /// `NaN`, `inf` or `-inf`.
        value: String,
    },
    /// A serializer error of the value itself.
    #[error("{0}")]
    Custom(String),
}

impl ser::Error for FiniteError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        FiniteError::Custom(msg.to_string())
    }
}

/// Checks that `value` serializes with finite numbers only.
///
/// # Errors
///
/// [`FiniteError::NonFinite`] naming the key of the first non-finite number.
pub fn check_finite<T: Serialize + ?Sized>(value: &T) -> Result<(), FiniteError> {
    value.serialize(&mut Checker { path: Vec::new() })
}

struct Checker {
    path: Vec<Part>,
}

/// One step of a key path, written out only for the error (a field's name
/// and an element's index are kept as they are: most values are finite).
enum Part {
    Field(&'static str),
    Index(usize),
    Key(String),
}

impl Checker {
    fn float(&self, v: f64) -> Result<(), FiniteError> {
        if v.is_finite() {
            return Ok(());
        }
        let mut path = String::new();
        for part in &self.path {
            let text = match part {
                Part::Field(name) => (*name).to_owned(),
                Part::Index(i) => format!("[{i}]"),
                Part::Key(key) => key.clone(),
            };
            if !path.is_empty() && !text.starts_with('[') {
                path.push('.');
            }
            path.push_str(&text);
        }
        Err(FiniteError::NonFinite { path: if path.is_empty() { "(top level)".to_owned() } else { path }, value: format!("{v}") })
    }

    fn nested<T: Serialize + ?Sized>(&mut self, key: Part, value: &T) -> Result<(), FiniteError> {
        self.path.push(key);
        let result = value.serialize(&mut *self);
        self.path.pop();
        result
    }
}

/// Sequence, tuple, map and struct visitors share one type.
struct Compound<'a> {
    checker: &'a mut Checker,
    index: usize,
    key: Option<String>,
}

macro_rules! ok_scalars {
    ($($name:ident: $ty:ty),*) => {
        $(fn $name(self, _v: $ty) -> Result<(), FiniteError> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut Checker {
    type Ok = ();
    type Error = FiniteError;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ok_scalars!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_char: char, serialize_str: &str,
        serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> Result<(), FiniteError> {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), FiniteError> {
        self.float(v)
    }
    fn serialize_none(self) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), FiniteError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_unit_variant(self, _name: &'static str, _index: u32, _variant: &'static str) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _name: &'static str, value: &T) -> Result<(), FiniteError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), FiniteError> {
        self.nested(Part::Field(variant), value)
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Compound<'a>, FiniteError> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_tuple(self, _len: usize) -> Result<Compound<'a>, FiniteError> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_tuple_struct(self, _name: &'static str, _len: usize) -> Result<Compound<'a>, FiniteError> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'a>, FiniteError> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Compound<'a>, FiniteError> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_struct(self, _name: &'static str, _len: usize) -> Result<Compound<'a>, FiniteError> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'a>, FiniteError> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
        let key = Part::Index(self.index);
        self.index += 1;
        self.checker.nested(key, value)
    }
}

/// The sequence-like visitors: each element is checked under its index.
macro_rules! indexed {
    ($($kind:ident :: $method:ident),*) => {
        $(impl ser::$kind for Compound<'_> {
            type Ok = ();
            type Error = FiniteError;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
                self.element(value)
            }
            fn end(self) -> Result<(), FiniteError> {
                Ok(())
            }
        })*
    };
}

indexed!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

/// Map keys are read as text through a tiny serializer of their own.
struct KeyText;

macro_rules! as_text {
    ($($name:ident: $ty:ty),*) => {
        $(fn $name(self, v: $ty) -> Result<String, FiniteError> { Ok(v.to_string()) })*
    };
}

impl ser::Serializer for KeyText {
    type Ok = String;
    type Error = FiniteError;
    type SerializeSeq = ser::Impossible<String, FiniteError>;
    type SerializeTuple = ser::Impossible<String, FiniteError>;
    type SerializeTupleStruct = ser::Impossible<String, FiniteError>;
    type SerializeTupleVariant = ser::Impossible<String, FiniteError>;
    type SerializeMap = ser::Impossible<String, FiniteError>;
    type SerializeStruct = ser::Impossible<String, FiniteError>;
    type SerializeStructVariant = ser::Impossible<String, FiniteError>;
    as_text!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_f32: f32, serialize_f64: f64,
        serialize_char: char, serialize_str: &str);
    fn serialize_bytes(self, _v: &[u8]) -> Result<String, FiniteError> {
        Ok("(bytes)".to_owned())
    }
    fn serialize_none(self) -> Result<String, FiniteError> {
        Ok("null".to_owned())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<String, FiniteError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<String, FiniteError> {
        Ok("()".to_owned())
    }
    fn serialize_unit_struct(self, name: &'static str) -> Result<String, FiniteError> {
        Ok(name.to_owned())
    }
    fn serialize_unit_variant(self, _name: &'static str, _index: u32, variant: &'static str) -> Result<String, FiniteError> {
        Ok(variant.to_owned())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _name: &'static str, value: &T) -> Result<String, FiniteError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        _value: &T,
    ) -> Result<String, FiniteError> {
        Ok(variant.to_owned())
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Self::SerializeSeq, FiniteError> {
        Err(FiniteError::Custom("a map key that is a sequence".to_owned()))
    }
    fn serialize_tuple(self, _len: usize) -> Result<Self::SerializeTuple, FiniteError> {
        Err(FiniteError::Custom("a map key that is a tuple".to_owned()))
    }
    fn serialize_tuple_struct(self, _name: &'static str, _len: usize) -> Result<Self::SerializeTupleStruct, FiniteError> {
        Err(FiniteError::Custom("a map key that is a tuple".to_owned()))
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleVariant, FiniteError> {
        Err(FiniteError::Custom("a map key that is a tuple".to_owned()))
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, FiniteError> {
        Err(FiniteError::Custom("a map key that is a map".to_owned()))
    }
    fn serialize_struct(self, _name: &'static str, _len: usize) -> Result<Self::SerializeStruct, FiniteError> {
        Err(FiniteError::Custom("a map key that is a struct".to_owned()))
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStructVariant, FiniteError> {
        Err(FiniteError::Custom("a map key that is a struct".to_owned()))
    }
}

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = FiniteError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), FiniteError> {
        self.key = Some(key.serialize(KeyText).unwrap_or_else(|_| "?".to_owned()));
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
        let key = self.key.take().unwrap_or_default();
        self.checker.nested(Part::Key(key), value)
    }
    fn end(self) -> Result<(), FiniteError> {
        Ok(())
    }
}

/// The struct visitors: each field is checked under its name.
macro_rules! named {
    ($($kind:ident),*) => {
        $(impl ser::$kind for Compound<'_> {
            type Ok = ();
            type Error = FiniteError;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), FiniteError> {
                self.checker.nested(Part::Field(key), value)
            }
            fn end(self) -> Result<(), FiniteError> {
                Ok(())
            }
        })*
    };
}

named!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(serde::Serialize)]
    struct Inner {
        rmse_mps2: Option<f64>,
    }

    #[derive(serde::Serialize)]
    struct Outer {
        name: String,
        methods: BTreeMap<String, Inner>,
        values: Vec<f64>,
    }

    #[test]
    fn finite_values_pass_and_the_first_non_finite_is_named() {
        let mut methods = BTreeMap::new();
        methods.insert("m_sys".to_owned(), Inner { rmse_mps2: Some(0.7) });
        methods.insert("skipped".to_owned(), Inner { rmse_mps2: None });
        let mut v = Outer { name: "x".to_owned(), methods, values: vec![1.0, 2.0] };
        assert!(check_finite(&v).is_ok());
        v.values[1] = f64::INFINITY;
        let err = check_finite(&v).expect_err("inf");
        assert_eq!(err.to_string(), "refusing to write a non-finite number (inf) at `values[1]`: the result is not plausible");
        v.values[1] = 0.0;
        v.methods.insert("f_foots".to_owned(), Inner { rmse_mps2: Some(f64::NAN) });
        assert!(check_finite(&v).expect_err("NaN").to_string().contains("`methods.f_foots.rmse_mps2`"));
    }
}
