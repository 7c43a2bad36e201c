//! Optimisation: Symbolica's evaluator (Horner schemes and common-subexpression elimination)
//! turns each function's expressions into a flat SSA instruction list, which is converted here
//! into a small, checked, f64-only program that the emitter prints.

use symbolica::atom::{Atom, AtomCore};
use symbolica::domains::float::Complex;
use symbolica::domains::rational::Rational;
use symbolica::evaluate::{Instruction, OptimizationSettings, Slot};

use crate::error::CodegenError;
use crate::ir::{FunctionIr, Quantity};

/// An operand of an instruction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Operand {
    /// Evaluator parameter i (see [`crate::ir::symbols::Symbols::parameters`]).
    Param(usize),
    /// A finite f64 constant.
    Const(f64),
    /// Temporary i.
    Temp(usize),
    /// Output i.
    Out(usize),
}

/// One SSA instruction with a single destination.
#[derive(Debug, Clone, PartialEq)]
pub enum Op {
    /// `dst = a0 + a1 + …`.
    Add(Operand, Vec<Operand>),
    /// `dst = a0 * a1 * …`.
    Mul(Operand, Vec<Operand>),
    /// `dst = -a`.
    Neg(Operand, Operand),
    /// `dst = b^e` for an integer e (e = -1 is a division).
    Pow(Operand, Operand, i64),
    /// `dst = a`.
    Assign(Operand, Operand),
}

/// Operation counts of one program.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub adds: usize,
    /// Multiplications (including those of integer powers) and negations.
    pub muls: usize,
    /// Divisions.
    pub divs: usize,
    /// Calls of sin, cos or other functions.
    pub trig: usize,
}

impl OpCount {
    /// adds + muls + divs + trig.
    pub fn total(&self) -> usize {
        self.adds + self.muls + self.divs + self.trig
    }
}

/// A function's optimised program.
#[derive(Debug, Clone)]
pub struct Program {
    /// The instructions, in order.
    pub ops: Vec<Op>,
    /// The number of outputs.
    pub outputs: usize,
}

impl Program {
    /// Counts the arithmetic operations.
    pub fn count(&self) -> OpCount {
        let mut c = OpCount::default();
        for op in &self.ops {
            match op {
                Op::Add(_, a) => c.adds += a.len().saturating_sub(1),
                Op::Mul(_, a) => c.muls += a.len().saturating_sub(1),
                Op::Neg(..) => c.muls += 1,
                Op::Pow(_, _, e) => {
                    let n = e.unsigned_abs() as usize;
                    c.muls += n.saturating_sub(1);
                    if *e < 0 {
                        c.divs += 1;
                    }
                }
                Op::Assign(..) => {}
            }
        }
        c
    }

    /// Whether any instruction reads parameter `i`.
    pub fn reads_param(&self, i: usize) -> bool {
        let reads = |o: &Operand| *o == Operand::Param(i);
        self.ops.iter().any(|op| match op {
            Op::Add(_, a) | Op::Mul(_, a) => a.iter().any(reads),
            Op::Neg(_, a) | Op::Pow(_, a, _) | Op::Assign(_, a) => reads(a),
        })
    }
}

/// Optimises one function: builds Symbolica's evaluator over `params` and converts its
/// instruction list.
pub fn optimise(
    model: &str,
    function: &FunctionIr,
    params: &[Atom],
    settings: &Settings,
) -> Result<Program, CodegenError> {
    let hot = matches!(
        function.name,
        Quantity::TickTerms | Quantity::MassMatrix | Quantity::Forces
    );
    let iterations = if hot {
        settings.hot_horner_iterations
    } else {
        settings.horner_iterations
    };
    let evaluator = Atom::evaluator_multiple(&function.outputs, params)
        .optimization_settings(
            OptimizationSettings::default()
                .horner_iterations(iterations)
                .cpe_iterations(settings.cpe_iterations)
                .cores(1),
        )
        .build()
        .map_err(|e| CodegenError::Evaluator {
            model: model.into(),
            function: format!("{:?}", function.name),
            message: e.to_string(),
        })?;
    let exported = evaluator.export_instructions();
    let err = |what: String| CodegenError::Emit {
        model: model.into(),
        function: format!("{:?}", function.name),
        what,
    };
    let constants: Vec<f64> = exported
        .constants
        .iter()
        .map(|c| constant(c).map_err(&err))
        .collect::<Result<_, _>>()?;
    let operand = |s: &Slot| -> Operand {
        match *s {
            Slot::Param(i) => Operand::Param(i),
            Slot::Const(i) => Operand::Const(constants[i]),
            Slot::Temp(i) => Operand::Temp(i),
            Slot::Out(i) => Operand::Out(i),
        }
    };
    let mut ops = Vec::with_capacity(exported.instructions.len());
    for instruction in &exported.instructions {
        let op = match instruction {
            Instruction::Add(o, args, _) => Op::Add(operand(o), args.iter().map(operand).collect()),
            Instruction::Mul(o, args, _) => {
                let mut args: Vec<Operand> = args.iter().map(operand).collect();
                // a product with the constant -1 is a negation
                match args.iter().position(|a| *a == Operand::Const(-1.0)) {
                    Some(p) if args.len() == 2 => Op::Neg(operand(o), args[1 - p]),
                    _ => {
                        args.retain(|a| *a != Operand::Const(1.0));
                        Op::Mul(operand(o), args)
                    }
                }
            }
            Instruction::Pow(o, b, e, _) => Op::Pow(operand(o), operand(b), *e),
            Instruction::Assign(o, v) => Op::Assign(operand(o), operand(v)),
            other => return Err(err(format!("the instruction `{other}`"))),
        };
        ops.push(op);
    }
    if !exported.sub_evaluators.is_empty() {
        return Err(err("a sub-evaluator".into()));
    }
    Ok(Program {
        ops,
        outputs: exported.output_count,
    })
}

/// Settings of Symbolica's optimiser.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Horner-scheme iterations.
    pub horner_iterations: usize,
    /// Horner-scheme iterations for the functions on the real-time path (`tick_terms`, and
    /// `mass_matrix`, `forces` of the simulated plant): more search, fewer operations.
    pub hot_horner_iterations: usize,
    /// Common-pair elimination iterations (`None`: until no pair is left).
    pub cpe_iterations: Option<usize>,
}

impl Default for Settings {
    /// 10 Horner iterations, the real-time path 2000 (the paper model's `tick_terms`: 536
    /// operations at 100, 456 at 1000, 445 at 2000 and 5000; benches/README.md).
    fn default() -> Self {
        Settings {
            horner_iterations: 10,
            hot_horner_iterations: 2000,
            cpe_iterations: None,
        }
    }
}

/// Converts an exact constant to a finite f64, refusing complex and non-finite values.
fn constant(c: &Complex<Rational>) -> Result<f64, String> {
    if !c.im.is_zero() {
        return Err(format!("the complex constant {c}"));
    }
    let v = c.re.to_f64();
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("the non-finite constant {} (as f64: {v})", c.re))
    }
}
