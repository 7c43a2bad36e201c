//! Symbolica's own evaluation of the derived expressions against the optimised programs that
//! are emitted. One #[test] only: without a license key Symbolica allows one thread per user.

use std::collections::HashMap;

use biped_codegen::ir::{derive, symbols::Symbols};
use biped_codegen::optimize::{Op, Operand, Program, Settings, optimise};
use biped_codegen::{Model, generate};
use symbolica::atom::AtomCore as _;

fn interpret(p: &Program, params: &[f64]) -> Vec<f64> {
    let mut temps: HashMap<usize, f64> = HashMap::new();
    let mut outs = vec![f64::NAN; p.outputs];
    let get = |o: &Operand, t: &HashMap<usize, f64>, out: &Vec<f64>| match *o {
        Operand::Param(i) => params[i],
        Operand::Const(v) => v,
        Operand::Temp(i) => t[&i],
        Operand::Out(i) => out[i],
    };
    for op in &p.ops {
        let (d, v) = match op {
            Op::Add(d, a) => (d, a.iter().map(|x| get(x, &temps, &outs)).sum()),
            Op::Mul(d, a) => (d, a.iter().map(|x| get(x, &temps, &outs)).product()),
            Op::Neg(d, a) => (d, -get(a, &temps, &outs)),
            Op::Pow(d, b, e) => (d, get(b, &temps, &outs).powi(*e as i32)),
            Op::Assign(d, a) => (d, get(a, &temps, &outs)),
        };
        match *d {
            Operand::Temp(i) => {
                temps.insert(i, v);
            }
            Operand::Out(i) => outs[i] = v,
            _ => unreachable!(),
        }
    }
    outs
}

#[test]
fn optimised_programs_equal_symbolica_evaluation() {
    biped_codegen::hide_banner();
    for file in ["paper", "heavy"] {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../models/{file}.toml"));
        let model = Model::from_path(&path).unwrap();
        let derivation = derive(&model);
        let params = Symbols::new().parameters();
        let mut seed = 0x9e3779b97f4a7c15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for f in &derivation.functions {
            let program = optimise(&model.name, f, &params, &Settings::default()).unwrap();
            // Symbolica's evaluator without optimisation: the reference
            let mut reference = symbolica::atom::Atom::evaluator_multiple(&f.outputs, &params)
                .horner_iterations(0)
                .build()
                .unwrap()
                .map_coeff(&|c| c.re.to_f64());
            for _ in 0..20 {
                let x: Vec<f64> = (0..params.len()).map(|_| rnd() * 2.0).collect();
                let mut want = vec![0.0; f.outputs.len()];
                reference.evaluate(&x, &mut want);
                let got = interpret(&program, &x);
                for (i, (a, b)) in got.iter().zip(&want).enumerate() {
                    assert!(
                        (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
                        "{}: output {i}: {a} vs {b}",
                        biped_codegen::emit::runtime::function_name(f.name)
                    );
                }
            }
        }
        // and the whole pipeline emits parseable code with the expected size
        let g = generate(&model, &Settings::default()).unwrap();
        let tick = g.functions.iter().find(|s| s.name == "tick_terms").unwrap();
        assert!(
            tick.ops.total() < 1000,
            "tick_terms has {} operations",
            tick.ops.total()
        );
        assert!(g.source.starts_with("// @generated"));
    }
}
