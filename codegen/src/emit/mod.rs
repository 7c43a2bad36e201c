//! Emission: optimised programs → Rust tokens (quote / proc-macro2) → a syntax tree (syn) →
//! pretty-printed source (prettyplease).
//!
//! Every instruction becomes one `let`; an instruction is a flat sum, a flat product, a negation
//! or an integer power of operands that are names or literals, so no operator precedence is ever
//! guessed. Constants are checked to be finite before they become literals (proc-macro2 panics on
//! non-finite floats); negative literals are parenthesised.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::error::CodegenError;
use crate::ir::symbols::DOF;
use crate::ir::{FunctionIr, Inputs, Layout};
use crate::optimize::{Op, OpCount, Operand, Program};

pub mod runtime;

pub use runtime::{camel, index_source, model_items};

/// Name of parameter `i` of [`crate::ir::symbols::Symbols::parameters`]: s1..s6, c1..c6,
/// a1..a6, r1..r6, then s0, c0, r0 of the stance foot.
fn param_name(i: usize) -> Ident {
    if i >= 4 * DOF {
        return format_ident!("{}0", ["s", "c", "r"][(i - 4 * DOF).min(2)]);
    }
    let (kind, k) = (i / DOF, i % DOF + 1);
    let prefix = ["s", "c", "a", "r"][kind];
    format_ident!("{}{}", prefix, k)
}

pub(crate) fn literal(v: f64) -> TokenStream {
    // `v` is finite: checked by `optimize::constant`.
    let lit = Literal::f64_suffixed(v.abs());
    if v.is_sign_negative() {
        quote!((-#lit))
    } else {
        quote!(#lit)
    }
}

fn operand(o: &Operand) -> TokenStream {
    match *o {
        Operand::Param(i) => {
            let n = param_name(i);
            quote!(#n)
        }
        Operand::Const(v) => literal(v),
        Operand::Temp(i) => {
            let n = format_ident!("t{}", i);
            quote!(#n)
        }
        Operand::Out(i) => {
            let n = format_ident!("o{}", i);
            quote!(#n)
        }
    }
}

fn destination(o: &Operand) -> Result<Ident, String> {
    match *o {
        Operand::Temp(i) => Ok(format_ident!("t{}", i)),
        Operand::Out(i) => Ok(format_ident!("o{}", i)),
        other => Err(format!("an instruction writing to {other:?}")),
    }
}

fn statement(op: &Op) -> Result<TokenStream, String> {
    Ok(match op {
        Op::Add(d, args) => {
            let d = destination(d)?;
            let sum = join(args.iter().map(operand), quote!(+));
            quote!(let #d = #sum;)
        }
        Op::Mul(d, args) => {
            let d = destination(d)?;
            if args.is_empty() {
                quote!(let #d = 1.0f64;)
            } else {
                let product = join(args.iter().map(operand), quote!(*));
                quote!(let #d = #product;)
            }
        }
        Op::Neg(d, a) => {
            let d = destination(d)?;
            let a = operand(a);
            quote!(let #d = -#a;)
        }
        Op::Pow(d, b, e) => {
            let d = destination(d)?;
            let b = operand(b);
            let n = e.unsigned_abs() as usize;
            let product = if n == 0 {
                quote!(1.0f64)
            } else {
                join(std::iter::repeat_n(b, n), quote!(*))
            };
            if *e < 0 {
                quote!(let #d = 1.0f64 / (#product);)
            } else {
                quote!(let #d = #product;)
            }
        }
        Op::Assign(d, a) => {
            let d = destination(d)?;
            let a = operand(a);
            quote!(let #d = #a;)
        }
    })
}

/// `a0 op a1 op …`: operands joined by one binary operator (flat, so precedence never matters).
fn join(operands: impl Iterator<Item = TokenStream>, op: TokenStream) -> TokenStream {
    let mut out = TokenStream::new();
    for (i, a) in operands.enumerate() {
        if i > 0 {
            out.extend(op.clone());
        }
        out.extend(a);
    }
    out
}

fn layout_value(layout: &Layout) -> TokenStream {
    match layout {
        Layout::Value(i) => {
            let n = format_ident!("o{}", i);
            quote!(#n)
        }
        Layout::Array(items) => {
            let items = items.iter().map(layout_value);
            quote!([#(#items),*])
        }
        Layout::Struct(record, fields) => {
            let ty = runtime::record_path(*record);
            let fields = fields.iter().map(|(f, l)| {
                let f = format_ident!("{}", runtime::field_name(*f));
                let v = layout_value(l);
                quote!(#f: #v)
            });
            quote!(#ty { #(#fields),* })
        }
    }
}

pub(crate) fn layout_type(layout: &Layout) -> TokenStream {
    match layout {
        Layout::Value(_) => quote!(f64),
        Layout::Array(items) => {
            let n = Literal::usize_unsuffixed(items.len());
            let inner = items.first().map(layout_type).unwrap_or(quote!(f64));
            quote!([#inner; #n])
        }
        Layout::Struct(record, _) => runtime::record_path(*record),
    }
}

/// Statistics of one emitted function.
#[derive(Debug, Clone)]
pub struct FunctionStats {
    /// The function's Rust name.
    pub name: &'static str,
    /// Number of output values.
    pub outputs: usize,
    /// Operation counts, including the prefix sums of the joint rates.
    pub ops: OpCount,
}

/// Emits one function; returns its tokens and statistics.
pub fn function(
    model: &str,
    f: &FunctionIr,
    program: &Program,
) -> Result<(TokenStream, FunctionStats), CodegenError> {
    let rust_name = runtime::function_name(f.name);
    let err = |what: String| CodegenError::Emit {
        model: model.into(),
        function: rust_name.into(),
        what,
    };
    runtime::check_layout(&f.layout).map_err(|what| CodegenError::Contract {
        model: model.into(),
        function: rust_name.into(),
        what,
    })?;
    let name = format_ident!("{}", rust_name);
    let trig_type = runtime::trig_path();
    let mut ops = program.count();

    // Bind the parameters that the program reads.
    let mut prelude = Vec::new();
    for (kind, field) in runtime::TRIG_FIELDS.iter().enumerate() {
        let field = format_ident!("{}", field);
        for k in 0..DOF {
            let i = kind * DOF + k;
            if program.reads_param(i) {
                let n = param_name(i);
                let k = Literal::usize_unsuffixed(k);
                prelude.push(quote!(let #n = trig.#field[#k];));
            }
        }
    }
    match f.inputs {
        Inputs::Joint => {
            // Absolute rates: r_k = ω_1 + … + ω_k, as prefix sums up to the highest one read.
            let highest_rate = (0..DOF).rev().find(|&k| program.reads_param(3 * DOF + k));
            if let Some(top) = highest_rate {
                for k in 0..=top {
                    let n = param_name(3 * DOF + k);
                    if k == 0 {
                        prelude.push(quote!(let #n = w[0];));
                    } else {
                        let prev = param_name(3 * DOF + k - 1);
                        let k = Literal::usize_unsuffixed(k);
                        prelude.push(quote!(let #n = #prev + w[#k];));
                        ops.adds += 1;
                    }
                }
            }
        }
        Inputs::Floating => {
            // the stance foot's sin θ0, cos θ0 and the absolute rates θ̇0..θ̇6 as given
            for (i, value) in [(4 * DOF, quote!(foot[0])), (4 * DOF + 1, quote!(foot[1]))] {
                if program.reads_param(i) {
                    let n = param_name(i);
                    prelude.push(quote!(let #n = #value;));
                }
            }
            for k in 0..=DOF {
                let i = if k == 0 { 4 * DOF + 2 } else { 3 * DOF + k - 1 };
                if program.reads_param(i) {
                    let n = param_name(i);
                    let k = Literal::usize_unsuffixed(k);
                    prelude.push(quote!(let #n = rates[#k];));
                }
            }
        }
    }
    let body = program
        .ops
        .iter()
        .map(statement)
        .collect::<Result<Vec<_>, _>>()
        .map_err(err)?;
    let value = layout_value(&f.layout);
    let ret = layout_type(&f.layout);
    let doc = format!(" {}", f.doc);
    let inputs_doc = match (f.inputs, f.uses_rates) {
        (Inputs::Joint, true) => {
            " Inputs: `trig`, the sines, cosines and values of the absolute angles θ_k = q_1 + … + \
             q_k (k = 1..6, see `Trig`); `w`, the joint rates ω_1..ω_6 in rad/s."
        }
        (Inputs::Joint, false) => {
            " Input: `trig`, the sines, cosines and values of the absolute angles θ_k = q_1 + … + \
             q_k (k = 1..6, see `Trig`)."
        }
        (Inputs::Floating, true) => {
            " Inputs: `trig`, the sines and cosines of the absolute angles θ1..θ6 (see `Trig`); \
             `foot`, sin θ0 and cos θ0 of the stance foot; `rates`, the absolute rates \
             θ̇0..θ̇6 in rad/s (the translation rates do not enter)."
        }
        (Inputs::Floating, false) => {
            " Inputs: `trig`, the sines and cosines of the absolute angles θ1..θ6 (see `Trig`); \
             `foot`, sin θ0 and cos θ0 of the stance foot."
        }
    };
    let counts = format!(
        " Generated: {} additions, {} multiplications, {} divisions, no trigonometric calls.",
        ops.adds, ops.muls, ops.divs
    );
    let signature = match (f.inputs, f.uses_rates) {
        (Inputs::Joint, true) => quote!(pub fn #name(trig: &#trig_type, w: &[f64; 6]) -> #ret),
        (Inputs::Joint, false) => quote!(pub fn #name(trig: &#trig_type) -> #ret),
        (Inputs::Floating, true) => quote!(
            pub fn #name(trig: &#trig_type, foot: &[f64; 2], rates: &[f64; 7]) -> #ret
        ),
        (Inputs::Floating, false) => {
            quote!(pub fn #name(trig: &#trig_type, foot: &[f64; 2]) -> #ret)
        }
    };
    let tokens = quote! {
        #[doc = #doc]
        #[doc = ""]
        #[doc = #inputs_doc]
        #[doc = ""]
        #[doc = #counts]
        #[inline]
        #[must_use]
        #[allow(clippy::all, clippy::pedantic, unused_parens)]
        #signature {
            #(#prelude)*
            #(#body)*
            #value
        }
    };
    Ok((
        tokens,
        FunctionStats {
            name: rust_name,
            outputs: program.outputs,
            ops,
        },
    ))
}

/// Parses emitted tokens with syn and pretty-prints them.
pub fn pretty(model: &str, tokens: TokenStream) -> Result<String, CodegenError> {
    let file: syn::File = syn::parse2(tokens.clone()).map_err(|e| CodegenError::Parse {
        model: model.into(),
        message: format!("{e} (an emitter bug) in: {}", head_of(&tokens)),
    })?;
    Ok(prettyplease::unparse(&file))
}

/// The first 400 characters of `tokens`, for the message of an emitter bug.
fn head_of(tokens: &TokenStream) -> String {
    tokens.to_string().chars().take(400).collect()
}
