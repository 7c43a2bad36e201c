//! The contract between the generated code and the runtime crate (`controller`, module
//! `model`): every Rust name the generated code uses — the module path, `Trig` and its fields,
//! the function names (the `BipedModel` trait's methods), the returned structs and their
//! fields, `ModelParameters` — lives here and nowhere else. The derivation (`ir/`) names what
//! it computes with [`Quantity`], [`Record`] and [`Field`]; this file maps them to Rust.
//!
//! [`check_layout`] verifies a function's layout against the runtime structs' fields, so that a
//! derivation that would not compile against the runtime is an error of the generator with a
//! message, not a compile error inside OUT_DIR. When the runtime's structs change, change
//! [`record_fields`] with them.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::literal;
use crate::ir::{Field, FunctionIr, Inputs, Layout, Quantity, Record};
use crate::model::Model;

/// The runtime module holding the types below, as a path from the generated code.
const MODULE: &str = "crate::model";

/// The fields of the runtime's `Trig`, in the order of the parameter kinds of
/// [`crate::ir::symbols::Symbols::parameters`] (sines, cosines, angles).
pub const TRIG_FIELDS: [&str; 3] = ["sin", "cos", "angle"];

fn module() -> TokenStream {
    MODULE.parse().expect("a valid path")
}

fn path(name: &str) -> TokenStream {
    let module = module();
    let ty = format_ident!("{}", name);
    quote!(#module::#ty)
}

/// The path of the runtime's `Trig`.
pub fn trig_path() -> TokenStream {
    path("Trig")
}

/// The Rust name of a generated function (= the `BipedModel` method).
pub fn function_name(q: Quantity) -> &'static str {
    match q {
        Quantity::TaskCoordinates => "task_coordinates",
        Quantity::TaskJacobian => "task_jacobian",
        Quantity::TaskBias => "task_bias",
        Quantity::MassMatrix => "mass_matrix",
        Quantity::Forces => "forces",
        Quantity::AbsoluteMassMatrix => "absolute_mass_matrix",
        Quantity::AbsoluteForces => "absolute_forces",
        Quantity::AbsoluteVerticalReaction => "absolute_vertical_reaction",
        Quantity::ZmpCoefficients => "zmp_coefficients",
        Quantity::CentreOfMass => "centre_of_mass",
        Quantity::Energy => "energy",
        Quantity::BodyPoints => "body_points",
        Quantity::TickTerms => "tick_terms",
        Quantity::FloatingMassMatrix => "floating_mass_matrix",
        Quantity::FloatingForces => "floating_forces",
        Quantity::FloatingContactPoints => "floating_contact_points",
    }
}

/// The runtime struct a record is returned as.
pub fn record_name(r: Record) -> &'static str {
    match r {
        Record::TickTerms => "TickTerms",
        Record::ZmpCoefficients => "ZmpCoefficients",
        Record::VerticalReaction => "VerticalReaction",
        Record::CentreOfMass => "CentreOfMass",
        Record::Energy => "Energy",
    }
}

/// The path of a record's runtime struct.
pub fn record_path(r: Record) -> TokenStream {
    path(record_name(r))
}

/// The Rust name of a record member.
pub fn field_name(f: Field) -> &'static str {
    match f {
        Field::Task => "task",
        Field::Jacobian => "jacobian",
        Field::TaskBias => "task_bias",
        Field::Mass => "mass",
        Field::Forces => "forces",
        Field::Zmp => "zmp",
        Field::Moment => "moment",
        Field::Moment0 => "moment0",
        Field::Vertical => "vertical",
        Field::Vertical0 => "vertical0",
        Field::Horizontal => "horizontal",
        Field::Horizontal0 => "horizontal0",
        Field::Position => "position",
        Field::Velocity => "velocity",
        Field::Kinetic => "kinetic",
        Field::Potential => "potential",
    }
}

/// The fields of each runtime struct (controller/src/model.rs), in declaration order, with
/// the number of f64 values of each (its shape flattened).
pub fn record_fields(r: Record) -> &'static [(Field, usize)] {
    match r {
        Record::TickTerms => &[
            (Field::Task, 6),
            (Field::Jacobian, 36),
            (Field::TaskBias, 6),
            (Field::Mass, 36),
            (Field::Forces, 6),
            (Field::Zmp, 21),
        ],
        Record::ZmpCoefficients => &[
            (Field::Moment, 6),
            (Field::Moment0, 1),
            (Field::Vertical, 6),
            (Field::Vertical0, 1),
            (Field::Horizontal, 6),
            (Field::Horizontal0, 1),
        ],
        Record::VerticalReaction => &[(Field::Vertical, 6), (Field::Vertical0, 1)],
        Record::CentreOfMass => &[(Field::Position, 2), (Field::Velocity, 2)],
        Record::Energy => &[(Field::Kinetic, 1), (Field::Potential, 1)],
    }
}

/// The number of f64 values a layout holds.
fn size(layout: &Layout) -> usize {
    match layout {
        Layout::Value(_) => 1,
        Layout::Array(items) => items.iter().map(size).sum(),
        Layout::Struct(_, fields) => fields.iter().map(|(_, l)| size(l)).sum(),
    }
}

/// Checks that every record in `layout` has exactly its runtime struct's fields, in order and
/// of the right sizes; the message names the record and the difference.
pub fn check_layout(layout: &Layout) -> Result<(), String> {
    match layout {
        Layout::Value(_) => Ok(()),
        Layout::Array(items) => items.iter().try_for_each(check_layout),
        Layout::Struct(record, fields) => {
            let want = record_fields(*record);
            let got: Vec<(Field, usize)> = fields.iter().map(|(f, l)| (*f, size(l))).collect();
            if got != want {
                let show = |v: &[(Field, usize)]| {
                    v.iter()
                        .map(|(f, n)| format!("{} ({n})", field_name(*f)))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                return Err(format!(
                    "the runtime's `{}` has the fields [{}] (values each), the derivation gives [{}]",
                    record_name(*record),
                    show(want),
                    show(&got)
                ));
            }
            fields.iter().try_for_each(|(_, l)| check_layout(l))
        }
    }
}

/// Emits the model's parameter constant and its type implementing the runtime's `BipedModel`.
pub fn model_items(model: &Model, functions: &[&FunctionIr]) -> TokenStream {
    let runtime = module();
    let type_name = format_ident!("{}", camel(&model.name));
    let name = &model.name;
    let f = literal;
    let segment = |s: &crate::model::Segment| {
        let (m, l, c, i) = (f(s.mass), f(s.length), f(s.com), f(s.inertia));
        quote!(#runtime::SegmentParameters { mass: #m, length: #l, com: #c, inertia: #i })
    };
    let (shank, thigh, trunk) = (
        segment(&model.shank),
        segment(&model.thigh),
        segment(&model.trunk),
    );
    let (fm, fx, fy, fi) = (
        f(model.foot.mass),
        f(model.foot.com_x),
        f(model.foot.com_y),
        f(model.foot.inertia),
    );
    let (g, xmin, xmax, total) = (
        f(model.gravity),
        f(model.footprint_min),
        f(model.footprint_max),
        f(model.total_mass()),
    );
    let joint = |j: &crate::model::JointLimit| {
        let (lo, hi, t) = (f(j.angle[0]), f(j.angle[1]), f(j.torque));
        quote!(#runtime::JointLimit { angle: [#lo, #hi], torque: #t })
    };
    let (ankle, knee, hip) = (
        joint(&model.limits.ankle),
        joint(&model.limits.knee),
        joint(&model.limits.hip),
    );
    let source = model
        .source
        .as_ref()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let hash = &model.source_hash;
    let trig = trig_path();
    let methods = functions.iter().map(|func| {
        let n = format_ident!("{}", function_name(func.name));
        let ret = super::layout_type(&func.layout);
        match (func.inputs, func.uses_rates) {
            (Inputs::Joint, true) => {
                quote!(fn #n(&self, trig: &#trig, w: &[f64; 6]) -> #ret { #n(trig, w) })
            }
            (Inputs::Joint, false) => quote!(fn #n(&self, trig: &#trig) -> #ret { #n(trig) }),
            (Inputs::Floating, true) => quote!(
                fn #n(&self, trig: &#trig, foot: &[f64; 2], rates: &[f64; 7]) -> #ret {
                    #n(trig, foot, rates)
                }
            ),
            (Inputs::Floating, false) => {
                quote!(fn #n(&self, trig: &#trig, foot: &[f64; 2]) -> #ret { #n(trig, foot) })
            }
        }
    });
    let type_doc = format!(
        " The `{name}` biped of `models/{source}`, as a `BipedModel`: every method calls the \
         generated function of the same name in this module."
    );
    quote! {
        /// The body parameters this module was generated from (SI units).
        pub const PARAMETERS: #runtime::ModelParameters = #runtime::ModelParameters {
            name: #name,
            source: #source,
            source_sha256: #hash,
            gravity: #g,
            shank: #shank,
            thigh: #thigh,
            trunk: #trunk,
            foot: #runtime::FootParameters { mass: #fm, com_x: #fx, com_y: #fy, inertia: #fi },
            footprint_min: #xmin,
            footprint_max: #xmax,
            limits: #runtime::JointLimits { ankle: #ankle, knee: #knee, hip: #hip },
            total_mass: #total,
        };

        #[doc = #type_doc]
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
        pub struct #type_name;

        impl #runtime::BipedModel for #type_name {
            fn parameters(&self) -> &'static #runtime::ModelParameters { &PARAMETERS }
            #(#methods)*
        }
    }
}

/// The index module that a build script writes next to the model modules.
pub fn index_source(names: &[String]) -> String {
    let mut s = String::from(
        "// @generated by biped-codegen: one module per file of models/. Do not edit.\n\n",
    );
    for n in names {
        s += &format!(
            "#[doc = \"The `{n}` model (models/{n}.toml).\"]\npub mod {n} {{\n    include!(concat!(env!(\"OUT_DIR\"), \"/{n}.rs\"));\n\n    /// The generated source of this module, as written to OUT_DIR.\n    pub const SOURCE: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/{n}.rs\"));\n}}\n\n"
        );
    }
    s += "/// The source of this index, as written to OUT_DIR.\n";
    s += "pub const INDEX_SOURCE: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/models.rs\"));\n\n";
    s += "/// The generated source of every model, by name, in the order of their file names.\n";
    s += "pub static SOURCES: &[(&str, &str)] = &[";
    for n in names {
        s += &format!("(\"{n}\", {n}::SOURCE), ");
    }
    s += "];\n\n";
    s += "/// Every generated model, in the order of their file names.\n";
    s += &format!("pub static ALL: &[&dyn {MODULE}::BipedModel] = &[");
    for n in names {
        s += &format!("&{n}::{}, ", camel(n));
    }
    s += "];\n";
    s
}

/// `paper_v2` → `PaperV2`.
pub fn camel(name: &str) -> String {
    name.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(n: usize, from: usize) -> Layout {
        Layout::Array((from..from + n).map(Layout::Value).collect())
    }

    #[test]
    fn a_layout_matching_the_runtime_struct_passes() {
        let energy = Layout::Struct(
            Record::Energy,
            vec![
                (Field::Kinetic, Layout::Value(0)),
                (Field::Potential, Layout::Value(1)),
            ],
        );
        assert_eq!(check_layout(&energy), Ok(()));
    }

    /// Regression guard: a missing or misnamed field is the generator's error, naming the
    /// struct, not a compile error in OUT_DIR.
    #[test]
    fn a_layout_with_a_wrong_field_is_an_error_naming_the_struct() {
        let com = Layout::Struct(
            Record::CentreOfMass,
            vec![
                (Field::Position, values(2, 0)),
                (Field::Kinetic, values(2, 2)),
            ],
        );
        let e = check_layout(&com).unwrap_err();
        assert!(e.contains("`CentreOfMass`") && e.contains("kinetic"), "{e}");
        let short = Layout::Struct(
            Record::VerticalReaction,
            vec![(Field::Vertical, values(5, 0))],
        );
        assert!(
            check_layout(&short)
                .unwrap_err()
                .contains("VerticalReaction")
        );
    }
}
