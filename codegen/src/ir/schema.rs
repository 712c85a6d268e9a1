//! The output structs of a generated module, described once: name, doc and fields with their
//! shapes. The Rust printer renders them as `#[repr(C)]` structs, the C printer as typedefs with
//! the same fields in the same order (so the same layout), and the model fills them by name
//! ([`Schema::value`]), so no field list is written twice. The same data can drive a manifest
//! of entry points (struct and field names and shapes are all here).

use std::borrow::Cow;

use super::Output;

/// The shape of one field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One number.
    Scalar,
    /// An array of this many numbers.
    Array(usize),
    /// A struct of the same schema, by name.
    Struct(&'static str),
    /// This many numbers per base parameter of the model: a length that depends on the robot,
    /// resolved to an [`Shape::Array`] by [`Schema::resolved`] before any printer sees it.
    PerBaseParameter(usize),
}

/// One field of an output struct.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FieldSchema {
    /// Field name (an identifier of every printed language).
    pub name: &'static str,
    /// Doc, one or more lines, in rustdoc markdown (`\[rad\]`); the C printer makes it plain.
    pub doc: &'static str,
    /// Its shape.
    pub shape: Shape,
}

/// One output struct.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StructSchema {
    /// Type name (the C printer prefixes it).
    pub name: &'static str,
    /// Doc, one or more lines, as [`FieldSchema::doc`].
    pub doc: &'static str,
    /// Fields, in order (the layout order of both languages).
    pub fields: Cow<'static, [FieldSchema]>,
}

/// The output structs of a module, in the order they are printed (a struct after those it
/// contains). Static for the structs every model has ([`crate::OUTPUT_SCHEMA`]), extended per
/// model where a shape depends on the robot (the base regressor's number of columns).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Schema {
    /// The structs.
    pub structs: Cow<'static, [StructSchema]>,
}

impl Schema {
    /// This schema with every [`Shape::PerBaseParameter`] made an array for a model of `base`
    /// base parameters.
    pub fn resolved(&self, base: usize) -> Schema {
        let structs = self
            .structs
            .iter()
            .map(|s| StructSchema {
                fields: s
                    .fields
                    .iter()
                    .map(|f| FieldSchema {
                        shape: match f.shape {
                            Shape::PerBaseParameter(n) => Shape::Array(n * base),
                            shape => shape,
                        },
                        ..*f
                    })
                    .collect(),
                ..s.clone()
            })
            .collect();
        Schema { structs }
    }

    /// The struct named `name`.
    pub fn get(&self, name: &str) -> Option<&StructSchema> {
        self.structs.iter().find(|s| s.name == name)
    }

    /// The output of struct `name` with `values` for its fields, in the schema's order.
    ///
    /// # Panics
    /// If the schema has no struct `name`, or `values` do not match its fields in number or
    /// shape: the model that calls this is built by this crate, so that is a bug of the
    /// generator, which every generation finds.
    pub fn value(&self, name: &str, values: Vec<Output>) -> Output {
        let Some(s) = self.get(name) else {
            panic!("output schema: no struct `{name}`")
        };
        assert_eq!(
            s.fields.len(),
            values.len(),
            "output schema: struct `{name}` has {} fields, given {} values",
            s.fields.len(),
            values.len()
        );
        let fields = s
            .fields
            .iter()
            .zip(values)
            .map(|(field, value)| {
                let fits = match (field.shape, &value) {
                    (Shape::Scalar, Output::Scalar(_)) => true,
                    (Shape::Array(n), Output::Array(ids)) => ids.len() == n,
                    (Shape::Struct(t), Output::Struct { type_name, .. }) => type_name == t,
                    _ => false,
                };
                assert!(
                    fits,
                    "output schema: field `{name}.{}` is {:?}, given {value:?}",
                    field.name, field.shape
                );
                (field.name.to_owned(), value)
            })
            .collect();
        Output::Struct {
            type_name: name.to_owned(),
            fields,
        }
    }
}
