//! The compiled form of a [`Program`]'s expressions: every definition's body, output
//! statement, standalone expression and lazily evaluated call argument flattened into a
//! short run of operations on an accumulator and a small stack, which
//! [`crate::Evaluator`] runs in a loop instead of walking the node tree (pcomb evaluates
//! its three expressions for every pixel; the tree walk's calls and matches were most of
//! its time).
//!
//! The operations are the tree walker's own, in its order: the same floating point
//! operations on the same operands (sums from 0, `e - c` already turned into `e + (-c)` by
//! the parser), operands computed in calcomp's order (a divisor before the dividend, an
//! exponent before its base), errno cleared and checked where the tree walker clears and
//! checks it. What it does not flatten (calls of defined functions, library functions other
//! than `if` and the host's, a function passed as a parameter, very deep nesting) it leaves
//! to the tree walker through [`Op::Tree`], whose lazily evaluated arguments are roots of
//! their own here.

use crate::builtins::Builtin;
use crate::program::{Callee, Def, Node, Program};

/// The stack a compiled root may use (operands waiting for their right-hand side, host
/// function arguments); a subexpression that would need more is left to the tree walker.
pub(crate) const STACK: usize = 16;

/// Host functions take at most this many arguments (more are an error).
pub(crate) const MAX_HOST_ARGS: usize = 8;

/// Nesting below which the compiler hands a subexpression to the tree walker instead of
/// recursing further (the tree walker guards its own stack).
const MAX_NESTING: u32 = 200;

/// No compiled code for this node: the tree walker evaluates it.
pub(crate) const NO_ENTRY: u32 = u32::MAX;

/// One operation. `acc` is the accumulator, `pop` the value taken off the stack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Op {
    /// acc = value
    Num(f64),
    /// acc = external value
    Ext(u32),
    /// acc = the value of a defined variable (cached per evaluation)
    Var(u32),
    /// acc = argument n of the current activation
    Param(u32),
    /// acc = input channel `$n`
    Chan(u32),
    /// push acc
    Push,
    Neg,
    /// acc = (0 + pop) + acc
    Add,
    /// acc = pop - acc
    Sub,
    /// acc = pop * acc
    Mul,
    /// acc = (0 + acc) + k (the arithmetic ops are eval.rs's sum, difference and product)
    AddK(f64),
    /// acc = acc * k
    MulK(f64),
    /// acc = (0 + k) + acc
    KAdd(f64),
    /// acc = k - acc
    KSub(f64),
    /// acc = acc - k
    SubK(f64),
    /// acc = k * acc
    KMul(f64),
    /// acc is a divisor: if it is zero, "Division by zero", errno, acc stays the result and
    /// execution goes on at the target; otherwise acc is pushed
    DivTest(u32),
    /// acc = acc / pop
    Div,
    /// errno = 0
    ClearErrno,
    /// acc = acc ^ pop, or "Illegal power" and 0 if errno was set since its ClearErrno
    Pow,
    /// jump to the target unless acc > 0
    JumpIfNotPositive(u32),
    Jump(u32),
    /// a library call's end: if errno is set, "name(): ... error" and acc = 0
    LibCheck(Builtin),
    /// acc = host function `index` of the top `nargs` stack values (popped), with the
    /// library call's errno check
    Host {
        index: u16,
        nargs: u16,
    },
    /// acc = host function `index` of one constant argument (errno cleared first)
    Host1K {
        index: u16,
        arg: f64,
    },
    /// acc = the tree walker's value of node n
    Tree(u32),
    Ret,
}

/// Compiled code of a program: `ops`, and where each root node's code starts.
#[derive(Debug, Clone, Default)]
pub(crate) struct Code {
    pub ops: Vec<Op>,
    /// Per node, the index of its first operation, or [`NO_ENTRY`].
    pub entry: Vec<u32>,
}

impl Code {
    /// Compile every root of `prog`: variable and function bodies, output statements and
    /// standalone expressions, and the arguments of the calls left to the tree walker.
    pub(crate) fn compile(prog: &Program) -> Code {
        let mut c = Compiler {
            prog,
            ops: Vec::new(),
            entry: vec![NO_ENTRY; prog.nodes.len()],
            roots: Vec::new(),
            depth: 0,
        };
        for s in &prog.syms {
            if let Def::Var { body, .. } | Def::Func { body, .. } = s.def {
                c.roots.push(body);
            }
        }
        c.roots.extend(prog.outputs.iter().map(|&(_, body)| body));
        c.roots.extend(prog.exprs.iter().copied());
        while let Some(r) = c.roots.pop() {
            c.root(r);
        }
        Code {
            ops: c.ops,
            entry: c.entry,
        }
    }
}

#[derive(Clone, Copy)]
enum Arith {
    Add,
    Sub,
    Mul,
}

struct Compiler<'a> {
    prog: &'a Program,
    ops: Vec<Op>,
    entry: Vec<u32>,
    roots: Vec<u32>,
    /// Stack values pending at this point of the root being compiled.
    depth: usize,
}

impl Compiler<'_> {
    fn root(&mut self, node: u32) {
        if self.entry[node as usize] != NO_ENTRY {
            return;
        }
        self.entry[node as usize] = self.ops.len() as u32;
        self.depth = 0;
        self.expr(node, 0);
        self.ops.push(Op::Ret);
    }

    fn emit(&mut self, op: Op) -> usize {
        self.ops.push(op);
        self.ops.len() - 1
    }

    /// Point the jump at `at` to the next operation.
    fn patch(&mut self, at: usize) {
        let target = self.ops.len() as u32;
        match &mut self.ops[at] {
            Op::DivTest(t) | Op::JumpIfNotPositive(t) | Op::Jump(t) => *t = target,
            _ => unreachable!("patch of a non-jump"),
        }
    }

    /// The value of an operand that is a number, or a variable defined as one (as the tree
    /// walker's var_value gives it, without evaluating anything).
    fn constant(&self, n: u32) -> Option<f64> {
        match self.prog.nodes[n as usize] {
            Node::Num(v) => Some(v),
            Node::Var(s) => match self.prog.syms[s as usize].def {
                Def::Var { body, .. } => match self.prog.nodes[body as usize] {
                    Node::Num(v) => Some(v),
                    _ => None,
                },
                _ => None,
            },
            _ => None,
        }
    }

    fn push(&mut self) {
        self.emit(Op::Push);
        self.depth += 1;
    }

    /// Code that leaves node n's value in acc, with the stack as it found it.
    fn expr(&mut self, n: u32, level: u32) {
        if level > MAX_NESTING || self.depth + 1 >= STACK {
            self.tree(n);
            return;
        }
        let level = level + 1;
        match self.prog.nodes[n as usize] {
            Node::Num(v) => {
                self.emit(Op::Num(v));
            }
            Node::Var(s) => {
                let op = match self.prog.syms[s as usize].def {
                    Def::External(slot) => Op::Ext(slot),
                    _ => match self.constant(n) {
                        Some(v) => Op::Num(v),
                        None => Op::Var(s),
                    },
                };
                self.emit(op);
            }
            Node::Param(i) => {
                self.emit(Op::Param(i));
            }
            Node::Chan(c) => {
                self.emit(Op::Chan(c));
            }
            Node::Neg(a) => {
                self.expr(a, level);
                self.emit(Op::Neg);
            }
            Node::Add(a, b) => self.binary(Arith::Add, a, b, level),
            Node::Sub(a, b) => self.binary(Arith::Sub, a, b, level),
            Node::Mul(a, b) => self.binary(Arith::Mul, a, b, level),
            Node::Div(a, b) => {
                // the divisor first (calexpr.c edivi)
                self.expr(b, level);
                let test = self.emit(Op::DivTest(0));
                self.depth += 1;
                self.expr(a, level);
                self.depth -= 1;
                self.emit(Op::Div);
                self.patch(test);
            }
            Node::Pow(a, b) => {
                // errno cleared before the operands, the exponent before the base (epow)
                self.emit(Op::ClearErrno);
                self.expr(b, level);
                self.push();
                self.expr(a, level);
                self.depth -= 1;
                self.emit(Op::Pow);
            }
            Node::Call {
                callee,
                first_arg,
                nargs,
            } => {
                let args = &self.prog.call_args[first_arg as usize..(first_arg + nargs) as usize];
                let lib = match callee {
                    Callee::Sym(s) => {
                        let sym = &self.prog.syms[s as usize];
                        match sym.def {
                            Def::None => sym.lib,
                            _ => None,
                        }
                    }
                    Callee::Param(_) => None,
                };
                match lib {
                    Some(Builtin::If) if args.len() == 3 => {
                        let (c, a, b) = (args[0], args[1], args[2]);
                        self.emit(Op::ClearErrno);
                        self.expr(c, level);
                        let else_jump = self.emit(Op::JumpIfNotPositive(0));
                        self.expr(a, level);
                        let end_jump = self.emit(Op::Jump(0));
                        self.patch(else_jump);
                        self.expr(b, level);
                        self.patch(end_jump);
                        self.emit(Op::LibCheck(Builtin::If));
                    }
                    Some(Builtin::Host(index))
                        if args.len() <= MAX_HOST_ARGS && self.depth + args.len() < STACK =>
                    {
                        let args = args.to_vec();
                        match (
                            args.len(),
                            self.constant(args.first().copied().unwrap_or(0)),
                        ) {
                            (1, Some(arg)) => {
                                self.emit(Op::Host1K { index, arg });
                            }
                            _ => {
                                self.emit(Op::ClearErrno);
                                for &arg in &args {
                                    self.expr(arg, level);
                                    self.push();
                                }
                                self.depth -= args.len();
                                self.emit(Op::Host {
                                    index,
                                    nargs: args.len() as u16,
                                });
                            }
                        }
                    }
                    _ => self.tree(n),
                }
            }
        }
    }

    /// A sum, difference or product; with a constant right or left operand (whose
    /// evaluation has no effects, so the other operand may be computed first) in one
    /// operation.
    fn binary(&mut self, arith: Arith, a: u32, b: u32, level: u32) {
        if let Some(k) = self.constant(b) {
            self.expr(a, level);
            self.emit(match arith {
                Arith::Add => Op::AddK(k),
                Arith::Sub => Op::SubK(k),
                Arith::Mul => Op::MulK(k),
            });
        } else if let Some(k) = self.constant(a) {
            self.expr(b, level);
            self.emit(match arith {
                Arith::Add => Op::KAdd(k),
                Arith::Sub => Op::KSub(k),
                Arith::Mul => Op::KMul(k),
            });
        } else {
            self.expr(a, level);
            self.push();
            self.expr(b, level);
            self.depth -= 1;
            self.emit(match arith {
                Arith::Add => Op::Add,
                Arith::Sub => Op::Sub,
                Arith::Mul => Op::Mul,
            });
        }
    }

    /// Leave node n to the tree walker; the lazily evaluated arguments of a call in it
    /// become roots of their own.
    fn tree(&mut self, n: u32) {
        if let Node::Call {
            first_arg, nargs, ..
        } = self.prog.nodes[n as usize]
        {
            let args = &self.prog.call_args[first_arg as usize..(first_arg + nargs) as usize];
            self.roots.extend_from_slice(args);
        }
        self.emit(Op::Tree(n));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threshold_expression_compiles_to_a_flat_run_without_tree_calls() {
        let mut p = Program::new();
        p.set_fold_constants(true);
        let li = p.define_host_function("li");
        p.define_constant("WE", 179.0);
        p.load_str("ro = if(li(1)*WE-30000, li(1), 0);", "-e")
            .unwrap();
        let code = Code::compile(&p);
        let body = match p.syms[p.lookup("ro").unwrap() as usize].def {
            Def::Var { body, .. } => body,
            _ => panic!("ro is not a variable"),
        };
        let start = code.entry[body as usize] as usize;
        let end = start
            + code.ops[start..]
                .iter()
                .position(|o| *o == Op::Ret)
                .unwrap();
        assert_eq!(
            &code.ops[start..end],
            &[
                Op::ClearErrno,
                Op::Host1K {
                    index: li,
                    arg: 1.0
                },
                Op::MulK(179.0),
                Op::AddK(-30000.0),
                Op::JumpIfNotPositive(start as u32 + 7),
                Op::Host1K {
                    index: li,
                    arg: 1.0
                },
                Op::Jump(start as u32 + 8),
                Op::Num(0.0),
                Op::LibCheck(Builtin::If),
            ]
        );
    }

    /// A host function for the tests: the sum of its arguments times 1.5, a domain error
    /// for a negative first argument.
    struct TestHost;

    impl crate::HostFunctions for TestHost {
        fn call(&self, _index: u16, args: &[f64]) -> Result<f64, crate::DomainError> {
            match args.first() {
                Some(&a) if a < 0.0 => Err(crate::DomainError),
                _ => Ok(args.iter().sum::<f64>() * 1.5),
            }
        }
    }

    /// A small deterministic generator (the test must not depend on a seed source).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self, n: u64) -> u64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 33) % n
        }
    }

    fn random_expr(g: &mut Lcg, depth: u32) -> String {
        const ATOMS: &[&str] = &[
            "0", "1", "2.5", "-3", "1e300", "0.1", "x", "y", "a", "b", "$1", "$2", "PI",
        ];
        if depth == 0 || g.next(4) == 0 {
            return ATOMS[g.next(ATOMS.len() as u64) as usize].to_string();
        }
        let mut e = || random_expr(g, depth - 1);
        let (l, r) = (e(), e());
        let (c, d) = (e(), e());
        match g.next(16) {
            0 => format!("({l})+({r})"),
            1 => format!("({l})-({r})"),
            2 => format!("({l})*({r})"),
            3 => format!("({l})/({r})"),
            4 => format!("({l})^({r})"),
            5 => format!("-({l})"),
            6 => format!("if({l},{r},{c})"),
            7 => format!("select({l},{r},{c},{d})"),
            8 => format!("sin({l})+sqrt({r})"),
            9 => format!("max({l},{r},{c})-min({r},{d})"),
            10 => format!("sq({l})+f2({r},{c})"),
            11 => format!("h({l})*h({r},{c},{d})"),
            12 => format!("h(1)+h(-1)+{l}"),
            13 => format!("rand({l})+floor({r})"),
            14 => format!("if({l},{r})"),
            _ => format!("{l}*{r}+{c}-{d}"),
        }
    }

    /// The compiled code against the tree walk on random expressions: the same bits, the
    /// same warnings and the same errors (what the compiler promises; no tolerance).
    #[test]
    fn compiled_code_gives_the_tree_walks_values_warnings_and_errors() {
        let mut g = Lcg(17);
        let values = [
            0.0,
            -0.0,
            1.0,
            -2.0,
            0.5,
            f64::NAN,
            f64::INFINITY,
            1e-310,
            3e8,
        ];
        let mut compared = 0;
        for case in 0..600 {
            let mut p = Program::for_rcalc();
            p.set_fold_constants(case % 2 == 0);
            p.define_host_function("h");
            let (x, y) = (p.define_external("x"), p.define_external("y"));
            let text = format!(
                "sq(t)=t*t; f2(u,v)=u/v+sq(v); a={}; b={}; r={};",
                random_expr(&mut g, 2),
                random_expr(&mut g, 2),
                random_expr(&mut g, 4)
            );
            if p.load_str(&text, "random").is_err() {
                continue;
            }
            let r = p.var_slot("r").unwrap();
            let host = TestHost;
            let mut compiled = crate::Evaluator::with_host(&p, &host);
            let mut tree = crate::Evaluator::tree_walker(&p, &host);
            for ev in [&mut compiled, &mut tree] {
                ev.set_warnings(crate::Warnings::Collect);
            }
            for k in 0..6 {
                let vals = [
                    values[g.next(values.len() as u64) as usize],
                    values[g.next(values.len() as u64) as usize],
                ];
                for ev in [&mut compiled, &mut tree] {
                    ev.set(x, vals[0]);
                    ev.set(y, vals[1]);
                    ev.set_inputs(&[vals[1], k as f64]);
                }
                let a = compiled.var(r).map(f64::to_bits).map_err(|e| e.to_string());
                let b = tree.var(r).map(f64::to_bits).map_err(|e| e.to_string());
                assert_eq!(a, b, "{text} with x={} y={}", vals[0], vals[1]);
                assert_eq!(compiled.take_warnings(), tree.take_warnings(), "{text}");
                compared += 1;
            }
        }
        // most random programs parse (a constant division by zero does not, with folding)
        assert!(compared > 2000, "only {compared} evaluations compared");
    }
}
