//! Per-thread evaluation of a [`Program`]: external values, input channels, the
//! per-evaluation cache of variable values, lazy function arguments and the recursion guard.
//!
//! Caching follows calcomp's clock (caldefn.c dvalue): a variable `x = e` is computed once
//! per evaluation (until an external changes or [`Evaluator::invalidate`] is called); a
//! constant `x : e` once per evaluator. As in calcomp the cache stamp is set *before* the
//! value is computed, so a self-reference such as `x = x + 1` reads the previous value (0 at
//! first) instead of recursing: rcalc turns it into a record counter, and so do we.

use std::cell::Cell;

use crate::builtins::Builtin;
use crate::compile::{Code, Op, MAX_HOST_ARGS, NO_ENTRY, STACK};
use crate::error::{ErrorKind, ExprError};
use crate::program::{Callee, Def, ExprId, FuncId, Node, Program, Slot, VarId};

/// What to do with calcomp's non-fatal warnings ("Division by zero", "select(): domain error").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Warnings {
    /// Print each on stderr as rcalc does (its `-w` turns them off).
    Print,
    /// Only count them (see [`Evaluator::warning_count`]).
    Count,
    /// Keep them for [`Evaluator::take_warnings`] (a tool that evaluates in parallel and
    /// prints them in its sequential order).
    Collect,
}

/// Functions whose values a host program computes (see [`Program::define_host_function`]).
///
/// `Sync`, so that an [`Evaluator`] holding one stays `Send`.
pub trait HostFunctions: Sync {
    /// The value of host function `index` for these argument values, or a domain error
    /// (calcomp's `errno = EDOM`: the call warns "name(): domain error" and gives 0).
    fn call(&self, index: u16, args: &[f64]) -> Result<f64, DomainError>;
}

/// A host function's domain error (C's `errno = EDOM` in a calcomp library function).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DomainError;

/// Function arguments of an activation: expressions in the caller's activation, or values
/// given by the host.
#[derive(Clone, Copy)]
enum ArgList<'a> {
    Nodes(&'a [u32]),
    Values(&'a [f64]),
}

/// calfunc.c keeps the first 8 computed arguments of an activation (ALISTSIZ).
const SAVED_ARGS: usize = 8;

struct Activation<'a> {
    func: u32,
    args: ArgList<'a>,
    prev: Option<&'a Activation<'a>>,
    saved: [Cell<f64>; SAVED_ARGS],
    known: Cell<u8>,
}

/// Per-thread evaluation state over a shared [`Program`].
pub struct Evaluator<'p> {
    prog: &'p Program,
    /// The program's compiled code (none while folding constants during parsing, when the
    /// program is still growing).
    code: Option<&'p Code>,
    externals: Vec<f64>,
    /// (stamp, value) per variable definition; stamp `u64::MAX` marks a settled constant.
    cache: Vec<(u64, f64)>,
    clock: u64,
    inputs: Vec<f64>,
    inputs_available: bool,
    real_args: Vec<f64>,
    depth: u32,
    stack_base: usize,
    stack_budget: usize,
    warnings: Warnings,
    warning_count: u64,
    /// C's errno as calcomp uses it: set by a division by zero (ERANGE), select() out of range
    /// and the C library (EDOM); see [`Evaluator::builtin`].
    errno: Errno,
    /// Evaluating for constant folding (see [`Evaluator::fold_node`]).
    folding: bool,
    host: Option<&'p dyn HostFunctions>,
    collected: Vec<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Errno {
    None,
    Domain,
    Range,
}

/// Deepest nesting of variable and function evaluations before an error.
const MAX_DEPTH: u32 = 100_000;

/// `==` as Radiance 6's -ffast-math build evaluates it: a NaN compares equal to anything
/// (ucomisd sets ZF for an unordered result, and only ZF is tested).
pub(crate) fn fast_math_eq(a: f64, b: f64) -> bool {
    a == b || a.is_nan() || b.is_nan()
}

/// A NaN as x86's arithmetic passes it on: quieted.
#[inline(always)]
fn quiet(a: f64) -> f64 {
    f64::from_bits(a.to_bits() | 1 << 51)
}

/// `a + b` as calcomp sums, from 0 (observable only as -0 + -0 giving 0, which rcalc prints
/// for '$1=x+w;x=-0;w=-0'). When both are NaN the result is `a`'s, as in Radiance 6's
/// binaries, whose additions keep the left operand in the destination register (rcalc -n
/// -e '$1=x+y;x=-sqrt(-1);y=sqrt(-1)' prints nan, 'y+x' -nan); Rust leaves the order to
/// the compiler, so it is made explicit here.
#[inline(always)]
pub(crate) fn sum(a: f64, b: f64) -> f64 {
    let r = (0.0 + a) + b;
    if r.is_nan() && a.is_nan() {
        quiet(a)
    } else {
        r
    }
}

/// `a - b`, with `a`'s NaN when both are NaN (see [`sum`]).
#[inline(always)]
pub(crate) fn difference(a: f64, b: f64) -> f64 {
    let r = a - b;
    if r.is_nan() && a.is_nan() {
        quiet(a)
    } else {
        r
    }
}

/// `a * b`, with `a`'s NaN when both are NaN (see [`sum`]).
#[inline(always)]
pub(crate) fn product(a: f64, b: f64) -> f64 {
    let r = a * b;
    if r.is_nan() && a.is_nan() {
        quiet(a)
    } else {
        r
    }
}

/// C's `(int)x` on x86-64: truncation, and INT_MIN for NaN or out-of-range values.
pub(crate) fn c_int(x: f64) -> i64 {
    if x.is_nan() || x >= 2147483648.0 || x <= -2147483649.0 {
        i64::from(i32::MIN)
    } else {
        x as i64
    }
}

#[inline(always)]
fn stack_address() -> usize {
    let marker = 0u8;
    std::hint::black_box(&marker) as *const u8 as usize
}

impl<'p> Evaluator<'p> {
    pub fn new(prog: &'p Program) -> Self {
        let mut ev = Evaluator::new_uncompiled(prog);
        ev.code = Some(prog.code());
        ev
    }

    /// An evaluator that walks the node tree only (the compiled code's tests compare the two).
    #[cfg(test)]
    pub(crate) fn tree_walker(prog: &'p Program, host: &'p dyn HostFunctions) -> Self {
        let mut ev = Evaluator::new_uncompiled(prog);
        ev.host = Some(host);
        ev
    }

    fn new_uncompiled(prog: &'p Program) -> Self {
        Evaluator {
            prog,
            code: None,
            externals: vec![0.0; prog.nexternals as usize],
            cache: vec![(0, 0.0); prog.ncache as usize],
            clock: 1,
            inputs: Vec::new(),
            inputs_available: false,
            real_args: Vec::new(),
            depth: 0,
            stack_base: 0,
            stack_budget: 512 * 1024,
            warnings: Warnings::Print,
            warning_count: 0,
            errno: Errno::None,
            folding: false,
            host: None,
            collected: Vec::new(),
        }
    }

    /// An evaluator for constant folding while parsing: the tree walker only (the program
    /// is not complete, so it is not compiled).
    pub(crate) fn for_folding(prog: &'p Program) -> Self {
        let mut ev = Evaluator::new_uncompiled(prog);
        ev.folding = true;
        ev
    }

    /// An evaluator whose host functions are computed by `host`.
    pub fn with_host(prog: &'p Program, host: &'p dyn HostFunctions) -> Self {
        let mut ev = Evaluator::new(prog);
        ev.host = Some(host);
        ev
    }

    /// The program this evaluator runs.
    pub fn program(&self) -> &'p Program {
        self.prog
    }

    /// Set an external value; cached variables are recomputed on their next use.
    #[inline]
    pub fn set(&mut self, slot: Slot, value: f64) {
        self.externals[slot.0 as usize] = value;
        self.clock += 1;
    }

    /// Start a new evaluation: forget cached variable values (not constants).
    #[inline]
    pub fn invalidate(&mut self) {
        self.clock += 1;
    }

    /// The input record's channels `$1 $2 ...` (and `in(n)`); invalidates the cache.
    pub fn set_inputs(&mut self, values: &[f64]) {
        self.inputs.clear();
        self.inputs.extend_from_slice(values);
        self.inputs_available = true;
        self.clock += 1;
    }

    /// Mutable access to the input channels for filling in place (then call
    /// [`Evaluator::invalidate`]); makes channels available.
    pub fn inputs_mut(&mut self) -> &mut Vec<f64> {
        self.inputs_available = true;
        &mut self.inputs
    }

    /// Declare that there is no input record (rcalc -n): `$n` is then an error.
    pub fn clear_inputs(&mut self) {
        self.inputs.clear();
        self.inputs_available = false;
        self.clock += 1;
    }

    /// The modifier's real arguments that `arg(n)` returns (renderer); invalidates the cache.
    pub fn set_real_args(&mut self, args: &[f64]) {
        self.real_args.clear();
        self.real_args.extend_from_slice(args);
        self.clock += 1;
    }

    pub fn set_warnings(&mut self, w: Warnings) {
        self.warnings = w;
    }

    /// How many non-fatal warnings evaluation has met so far.
    pub fn warning_count(&self) -> u64 {
        self.warning_count
    }

    /// The stack (bytes) evaluation may use below its entry point before it reports endless
    /// recursion; 512 KiB by default, safe in threads with the usual 2 MiB stacks.
    pub fn set_stack_budget(&mut self, bytes: usize) {
        self.stack_budget = bytes;
    }

    /// The value of a variable.
    #[inline]
    pub fn var(&mut self, id: VarId) -> Result<f64, ExprError> {
        self.enter();
        let r = self.var_value(id.0);
        self.leave();
        r
    }

    /// Call a function (user-defined or library) with argument values.
    pub fn call(&mut self, id: FuncId, args: &[f64]) -> Result<f64, ExprError> {
        self.enter();
        let r = self.call_sym(id.0, ArgList::Values(args), None);
        self.leave();
        r
    }

    /// The value of a variable by name, resolved in the program's current context.
    pub fn eval_var_named(&mut self, name: &str) -> Result<f64, ExprError> {
        match self.prog.lookup(name) {
            Some(id) => self.var(VarId(id)),
            None => Err(ExprError::new(ErrorKind::UndefinedVariable(
                name.to_string(),
            ))),
        }
    }

    /// Call a function by name.
    pub fn call_named(&mut self, name: &str, args: &[f64]) -> Result<f64, ExprError> {
        match self.prog.func_id(name) {
            Some(id) => self.call(id, args),
            None => Err(ExprError::new(ErrorKind::UndefinedFunction(
                name.to_string(),
            ))),
        }
    }

    /// The value of a standalone expression compiled with [`Program::compile_expr`].
    pub fn eval_expr(&mut self, id: ExprId) -> Result<f64, ExprError> {
        self.enter();
        let r = self.eval_root(self.prog.exprs[id.0 as usize], None);
        self.leave();
        r
    }

    /// Evaluate every `$n = e` output statement in channel order (calcomp chanout).
    pub fn for_each_output(&mut self, mut sink: impl FnMut(u32, f64)) -> Result<(), ExprError> {
        let prog = self.prog;
        self.enter();
        for &(chan, body) in &prog.outputs {
            match self.eval_root(body, None) {
                Ok(v) => sink(chan, v),
                Err(e) => {
                    self.leave();
                    return Err(e);
                }
            }
        }
        self.leave();
        Ok(())
    }

    /// Evaluate one node outside any function (constant folding at parse time).
    /// Evaluate one node for constant folding at parse time: as in rcalc, input channels
    /// read from an empty record (0), and externals are refused (rtrace: "ray parameter
    /// used in constant expression").
    pub(crate) fn fold_node(&mut self, node: u32) -> Result<f64, ExprError> {
        self.folding = true;
        self.inputs.clear();
        self.inputs_available = true;
        self.enter();
        let r = self.eval(node, None);
        self.leave();
        r
    }

    /// The constants (`x : e`) this evaluator has computed, as (cache index, value).
    pub(crate) fn settled_constants(&self) -> impl Iterator<Item = (u32, f64)> + '_ {
        self.cache
            .iter()
            .enumerate()
            .filter(|(_, c)| c.0 == u64::MAX)
            .map(|(i, c)| (i as u32, c.1))
    }

    #[inline]
    fn enter(&mut self) {
        if self.depth == 0 {
            self.stack_base = stack_address();
        }
    }

    #[inline]
    fn leave(&mut self) {
        if self.depth == 0 {
            self.stack_base = 0;
        }
    }

    fn warn(&mut self, msg: &str) {
        self.warning_count += 1;
        match self.warnings {
            Warnings::Print => eprintln!("{msg}"),
            Warnings::Collect => self.collected.push(msg.to_string()),
            Warnings::Count => {}
        }
    }

    /// The warnings kept since the last call (with [`Warnings::Collect`]).
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.collected)
    }

    /// Account for one more level of variable or function evaluation.
    #[inline]
    fn descend(&mut self, sym: u32) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH || stack_address().abs_diff(self.stack_base) > self.stack_budget {
            let depth = self.depth;
            self.depth -= 1;
            return Err(ExprError::new(ErrorKind::Recursion {
                name: self.prog.sym_name(sym).to_string(),
                depth,
                at: self.prog.sym_loc(sym).unwrap_or_default().to_string(),
            }));
        }
        Ok(())
    }

    fn var_value(&mut self, sym: u32) -> Result<f64, ExprError> {
        let prog = self.prog;
        match prog.syms[sym as usize].def {
            Def::Var {
                body,
                constant,
                cache,
            } => {
                if let Node::Num(v) = prog.nodes[body as usize] {
                    return Ok(v);
                }
                let c = cache as usize;
                let (stamp, value) = self.cache[c];
                // While folding, calcomp's clock is still 0, which marks a value as never
                // computed: a variable is recomputed at every use, and one that refers to
                // itself recurses without end (Radiance crashes; we report the recursion).
                if stamp == u64::MAX || (stamp == self.clock && !self.folding) {
                    return Ok(value);
                }
                self.cache[c].0 = if constant { u64::MAX } else { self.clock };
                self.descend(sym)?;
                let r = self.eval_root(body, None);
                self.depth -= 1;
                let v = r?;
                self.cache[c].1 = v;
                Ok(v)
            }
            Def::External(_) if self.folding => Err(ExprError::new(ErrorKind::ExternalInConstant(
                prog.sym_name(sym).to_string(),
            ))),
            Def::External(s) => Ok(self.externals[s as usize]),
            _ => Err(ExprError::new(ErrorKind::UndefinedVariable(
                prog.sym_name(sym).to_string(),
            ))),
        }
    }

    fn channel(&self, n: i64) -> Result<f64, ExprError> {
        if !self.inputs_available {
            return Err(ExprError::new(ErrorKind::NoColumnInput));
        }
        if n < 1 {
            return Err(ExprError::new(ErrorKind::IllegalChannel(n)));
        }
        // rcalc: a column past the end of the record reads as 0 (atof of "").
        Ok(self.inputs.get(n as usize - 1).copied().unwrap_or(0.0))
    }

    /// [`Evaluator::eval`] of an operand, with a number's value taken in place (most
    /// operands of pcomb's per-pixel expressions are numbers; a call costs more than it).
    #[inline(always)]
    fn operand(&mut self, n: u32, act: Option<&Activation<'_>>) -> Result<f64, ExprError> {
        match self.prog.nodes[n as usize] {
            Node::Num(v) => Ok(v),
            Node::Var(s) => self.var_value(s),
            _ => self.eval(n, act),
        }
    }

    /// The value of a root node (a definition's body, an output statement, a call
    /// argument): its compiled code if it has some, else the tree walk.
    #[inline]
    fn eval_root(&mut self, node: u32, act: Option<&Activation<'_>>) -> Result<f64, ExprError> {
        if let Some(code) = self.code {
            let entry = code.entry[node as usize];
            if entry != NO_ENTRY {
                return self.run(code, entry as usize, act);
            }
        }
        self.eval(node, act)
    }

    /// Run compiled code from `pc` to its `Ret` (see [`crate::compile`]): each operation
    /// does what [`Evaluator::eval`] does for the node it came from.
    fn run(
        &mut self,
        code: &'p Code,
        mut pc: usize,
        act: Option<&Activation<'_>>,
    ) -> Result<f64, ExprError> {
        let ops = &code.ops[..];
        let mut stack = [0.0f64; STACK];
        let mut sp = 0usize;
        let mut acc = 0.0f64;
        loop {
            match ops[pc] {
                Op::Num(v) => acc = v,
                Op::Ext(s) => acc = self.externals[s as usize],
                Op::Var(s) => acc = self.var_value(s)?,
                Op::Param(i) => acc = self.argument(act, i as usize)?,
                Op::Chan(c) => acc = self.channel(i64::from(c))?,
                Op::Push => {
                    stack[sp] = acc;
                    sp += 1;
                }
                Op::Neg => acc = -acc,
                Op::Add => {
                    sp -= 1;
                    acc = sum(stack[sp], acc);
                }
                Op::Sub => {
                    sp -= 1;
                    acc = difference(stack[sp], acc);
                }
                Op::Mul => {
                    sp -= 1;
                    acc = product(stack[sp], acc);
                }
                Op::AddK(k) => acc = sum(acc, k),
                Op::SubK(k) => acc = difference(acc, k),
                Op::MulK(k) => acc = product(acc, k),
                Op::KAdd(k) => acc = sum(k, acc),
                Op::KSub(k) => acc = difference(k, acc),
                Op::KMul(k) => acc = product(k, acc),
                Op::DivTest(end) => {
                    if fast_math_eq(acc, 0.0) {
                        self.warn("Division by zero");
                        self.errno = Errno::Range;
                        pc = end as usize;
                        continue;
                    }
                    stack[sp] = acc;
                    sp += 1;
                }
                Op::Div => {
                    sp -= 1;
                    acc /= stack[sp];
                }
                Op::ClearErrno => self.errno = Errno::None,
                Op::Pow => {
                    sp -= 1;
                    if self.errno != Errno::None {
                        self.warn("Illegal power");
                        acc = 0.0;
                    } else {
                        acc = acc.powf(stack[sp]);
                    }
                }
                Op::JumpIfNotPositive(target) => {
                    // a NaN condition takes the else branch, as `c > 0` is false for it
                    if acc.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                        pc = target as usize;
                        continue;
                    }
                }
                Op::Jump(target) => {
                    pc = target as usize;
                    continue;
                }
                Op::LibCheck(b) => {
                    if self.errno != Errno::None {
                        self.library_warning(b);
                        acc = 0.0;
                    }
                }
                Op::Host { index, nargs } => {
                    sp -= nargs as usize;
                    acc = self.host_value(index, &stack[sp..sp + nargs as usize])?;
                }
                Op::Host1K { index, arg } => {
                    self.errno = Errno::None;
                    acc = self.host_value(index, &[arg])?;
                }
                Op::Tree(n) => acc = self.eval(n, act)?,
                Op::Ret => return Ok(acc),
            }
            pc += 1;
        }
    }

    /// A library call's warning when errno is set ("f(): domain error", "range error").
    #[cold]
    fn library_warning(&mut self, b: Builtin) {
        let what = if self.errno == Errno::Domain {
            "domain"
        } else {
            "range"
        };
        let msg = format!("{}(): {what} error", self.prog.builtin_name(b));
        self.warn(&msg);
    }

    /// Host function `index` of computed arguments, with the library call's errno check
    /// (errno was cleared before the arguments were computed).
    #[inline]
    fn host_value(&mut self, index: u16, args: &[f64]) -> Result<f64, ExprError> {
        let Some(host) = self.host else {
            return Err(ExprError::new(ErrorKind::UndefinedFunction(
                self.prog.builtin_name(Builtin::Host(index)).to_string(),
            )));
        };
        let v = match host.call(index, args) {
            Ok(v) => v,
            Err(DomainError) => {
                self.errno = Errno::Domain;
                0.0
            }
        };
        if self.errno != Errno::None {
            self.library_warning(Builtin::Host(index));
            return Ok(0.0);
        }
        Ok(v)
    }

    fn eval(&mut self, n: u32, act: Option<&Activation<'_>>) -> Result<f64, ExprError> {
        let prog = self.prog;
        Ok(match prog.nodes[n as usize] {
            Node::Num(v) => v,
            Node::Var(s) => self.var_value(s)?,
            Node::Param(i) => self.argument(act, i as usize)?,
            Node::Chan(c) => self.channel(i64::from(c))?,
            Node::Neg(a) => -self.operand(a, act)?,
            Node::Add(a, b) => {
                let x = self.operand(a, act)?;
                sum(x, self.operand(b, act)?)
            }
            Node::Sub(a, b) => {
                let x = self.operand(a, act)?;
                difference(x, self.operand(b, act)?)
            }
            Node::Mul(a, b) => {
                let x = self.operand(a, act)?;
                product(x, self.operand(b, act)?)
            }
            Node::Div(a, b) => {
                // calexpr.c edivi: the divisor first; zero warns, sets errno and gives the
                // divisor itself (Radiance 6, built with -ffast-math, returns d, so 1/-0 is
                // -0, and a NaN divisor compares equal to zero: "Division by zero", -nan).
                let d = self.operand(b, act)?;
                if fast_math_eq(d, 0.0) {
                    self.warn("Division by zero");
                    self.errno = Errno::Range;
                    return Ok(d);
                }
                self.operand(a, act)? / d
            }
            Node::Pow(a, b) => {
                // calexpr.c epow: errno is cleared before the operands are computed; if they
                // set it, "Illegal power" and 0 (pow itself sets none in the -ffast-math
                // build, so (-8)^(1/3) is -nan and 0^-1 inf).
                // The exponent is computed before the base (gcc's order for pow's arguments,
                // observable when a library call in one clears errno set by the other).
                self.errno = Errno::None;
                let y = self.operand(b, act)?;
                let x = self.operand(a, act)?;
                if self.errno != Errno::None {
                    self.warn("Illegal power");
                    return Ok(0.0);
                }
                x.powf(y)
            }
            Node::Call {
                callee,
                first_arg,
                nargs,
            } => {
                let sym = match callee {
                    Callee::Sym(s) => s,
                    Callee::Param(i) => self.function_argument(act, i as usize)?,
                };
                let args = &prog.call_args[first_arg as usize..(first_arg + nargs) as usize];
                let s = &prog.syms[sym as usize];
                match (s.def, s.lib) {
                    (Def::None, Some(Builtin::Host(index))) => {
                        return self.host_call(index, args, act)
                    }
                    (Def::None, Some(Builtin::If)) if args.len() == 3 => {
                        return self.if_call(args, act)
                    }
                    _ => {}
                }
                self.call_sym(sym, ArgList::Nodes(args), act)?
            }
        })
    }

    /// `if(c, a, b)` called from an expression with three arguments: the library call of
    /// [`Evaluator::builtin`] without its activation record (same errno handling).
    fn if_call(&mut self, args: &[u32], act: Option<&Activation<'_>>) -> Result<f64, ExprError> {
        self.errno = Errno::None;
        let v = if self.operand(args[0], act)? > 0.0 {
            self.operand(args[1], act)?
        } else {
            self.operand(args[2], act)?
        };
        if self.errno != Errno::None {
            self.library_warning(Builtin::If);
            return Ok(0.0);
        }
        Ok(v)
    }

    /// A host function called from an expression: its arguments computed in order in the
    /// caller's activation, then the host's value, with calcomp's errno handling of
    /// library calls (see [`Evaluator::library_call`]). A shortcut past the activation
    /// record that defined functions need (pcomb calls `ri(1)` for every pixel).
    fn host_call(
        &mut self,
        index: u16,
        args: &[u32],
        act: Option<&Activation<'_>>,
    ) -> Result<f64, ExprError> {
        if args.len() > MAX_HOST_ARGS {
            return Err(ExprError::new(ErrorKind::TooManyArguments(
                self.prog.builtin_name(Builtin::Host(index)).to_string(),
            )));
        }
        self.errno = Errno::None;
        let mut vals = [0.0; MAX_HOST_ARGS];
        for (v, &node) in vals.iter_mut().zip(args) {
            *v = self.operand(node, act)?;
        }
        self.host_value(index, &vals[..args.len()])
    }

    fn call_sym(
        &mut self,
        sym: u32,
        args: ArgList<'_>,
        caller: Option<&Activation<'_>>,
    ) -> Result<f64, ExprError> {
        let prog = self.prog;
        let s = &prog.syms[sym as usize];
        let act = Activation {
            func: sym,
            args,
            prev: caller,
            saved: Default::default(),
            known: Cell::new(0),
        };
        if let Def::Func { body, .. } = s.def {
            self.descend(sym)?;
            let r = self.eval_root(body, Some(&act));
            self.depth -= 1;
            return r;
        }
        match s.lib {
            Some(b) => self.library_call(b, &act),
            None => Err(ExprError::new(ErrorKind::UndefinedFunction(s.name.clone()))),
        }
    }

    fn nargs(act: &Activation<'_>) -> usize {
        match act.args {
            ArgList::Nodes(n) => n.len(),
            ArgList::Values(v) => v.len(),
        }
    }

    fn too_few(&self, act: &Activation<'_>) -> ExprError {
        ExprError::new(ErrorKind::TooFewArguments(
            self.prog.sym_name(act.func).to_string(),
        ))
    }

    /// Argument `i` (1-based) of an activation, computed in the caller's activation the first
    /// time it is needed (calfunc.c argument()).
    fn argument(&mut self, act: Option<&Activation<'_>>, i: usize) -> Result<f64, ExprError> {
        let Some(act) = act else {
            return Err(ExprError::new(ErrorKind::TooFewArguments(String::new())));
        };
        if i == 0 {
            return Ok(Self::nargs(act) as f64);
        }
        let bit = if i <= SAVED_ARGS { 1u8 << (i - 1) } else { 0 };
        if act.known.get() & bit != 0 {
            return Ok(act.saved[i - 1].get());
        }
        let v = match act.args {
            ArgList::Values(v) => *v.get(i - 1).ok_or_else(|| self.too_few(act))?,
            ArgList::Nodes(n) => {
                let node = *n.get(i - 1).ok_or_else(|| self.too_few(act))?;
                self.eval_root(node, act.prev)?
            }
        };
        if bit != 0 {
            act.saved[i - 1].set(v);
            act.known.set(act.known.get() | bit);
        }
        Ok(v)
    }

    /// The function passed as parameter `i`, followed back through the activations when it
    /// was itself passed down as a parameter (calfunc.c argf()).
    fn function_argument(&self, act: Option<&Activation<'_>>, i: usize) -> Result<u32, ExprError> {
        let mut cur = act;
        let mut i = i;
        while let Some(a) = cur {
            let name = || self.prog.sym_name(a.func).to_string();
            let ArgList::Nodes(nodes) = a.args else {
                return Err(ExprError::new(ErrorKind::NotAFunction(name())));
            };
            let node = *nodes.get(i - 1).ok_or_else(|| self.too_few(a))?;
            match self.prog.nodes[node as usize] {
                Node::Var(s) => return Ok(s),
                Node::Param(j) => {
                    i = j as usize;
                    cur = a.prev;
                }
                _ => return Err(ExprError::new(ErrorKind::NotAFunction(name()))),
            }
        }
        Err(ExprError::new(ErrorKind::NotAFunction(String::new())))
    }

    /// calfunc.c libfunc(): errno is cleared before a library call; if anything during it
    /// (a division by zero or select() out of range in its arguments, however deep) set
    /// errno, the call warns "f(): domain error" / "range error" and gives 0, and errno stays
    /// set, so the enclosing library calls give 0 as well, unless a library call in between
    /// succeeds and so clears it (Radiance 6 does not restore the caller's errno):
    /// rcalc -e '$1=if(1,1/0+5,3)' prints 0, not 5; '$1=sin(select(5,1))+2' prints 2;
    /// '$1=if(x/x,1,select(2,.5,3,.5));x=0' prints 3.
    fn library_call(&mut self, b: Builtin, act: &Activation<'_>) -> Result<f64, ExprError> {
        self.errno = Errno::None;
        let v = self.builtin(b, act)?;
        if self.errno != Errno::None {
            self.library_warning(b);
            return Ok(0.0);
        }
        Ok(v)
    }

    /// Whether errno was set (constant folding: "bad constant expression").
    pub(crate) fn errno_set(&self) -> bool {
        self.errno != Errno::None
    }

    fn builtin(&mut self, b: Builtin, act: &Activation<'_>) -> Result<f64, ExprError> {
        let a = Some(act);
        Ok(match b {
            Builtin::If => {
                if self.argument(a, 1)? > 0.0 {
                    self.argument(a, 2)?
                } else {
                    self.argument(a, 3)?
                }
            }
            Builtin::Atan2 => {
                // the reference's l_atan2 computes its second argument first (observable
                // through errno: a library call in the first one clears it)
                let x = self.argument(a, 2)?;
                let y = self.argument(a, 1)?;
                y.atan2(x)
            }
            Builtin::Select => {
                let narg = Self::nargs(act) as i64;
                let a1 = self.argument(a, 1)?;
                let n = c_int(a1 + 0.5);
                if a1.is_nan() || a1 < -0.5 || n >= narg {
                    self.errno = Errno::Domain;
                    return Ok(0.0);
                }
                if n == 0 {
                    (narg - 1) as f64
                } else if n < 0 {
                    // an index beyond int: C's conversion gives INT_MIN, and calcomp's
                    // argument() quits with "Bad call to argument!" (rcalc select(3e9,1))
                    return Err(ExprError::new(ErrorKind::BadArgumentCall));
                } else {
                    self.argument(a, n as usize + 1)?
                }
            }
            Builtin::Max | Builtin::Min => {
                let mut n = Self::nargs(act);
                let mut v = self.argument(a, 1)?;
                while n > 1 {
                    let x = self.argument(a, n)?;
                    n -= 1;
                    // Radiance 6 is built with -ffast-math: its comparison compiles to
                    // maxsd/minsd, which keep the running value only when it is strictly
                    // larger (smaller) and otherwise take the new one, so ties of 0 and -0
                    // and NaNs resolve to the later-examined argument (rcalc: max(-0,0) is 0,
                    // max(0,-0) is -0, max(1,nan) is nan, max(nan,1) is 1).
                    let keep = if b == Builtin::Max { v > x } else { v < x };
                    if !keep {
                        v = x;
                    }
                }
                v
            }
            Builtin::In => {
                let n = c_int(self.argument(a, 1)? + 0.5);
                if n != 0 {
                    self.channel(n)?
                } else if self.inputs_available {
                    self.inputs.len() as f64
                } else {
                    0.0
                }
            }
            Builtin::Noise3
            | Builtin::Noise3x
            | Builtin::Noise3y
            | Builtin::Noise3z
            | Builtin::Fnoise3 => {
                let p = [
                    self.argument(a, 1)?,
                    self.argument(a, 2)?,
                    self.argument(a, 3)?,
                ];
                match b {
                    Builtin::Fnoise3 => crate::noise::fnoise3(p),
                    Builtin::Noise3x => crate::noise::noise3(p, 0),
                    Builtin::Noise3y => crate::noise::noise3(p, 1),
                    Builtin::Noise3z => crate::noise::noise3(p, 2),
                    _ => crate::noise::noise3(p, 3),
                }
            }
            Builtin::Host(index) => {
                let n = Self::nargs(act);
                if n > MAX_HOST_ARGS {
                    return Err(ExprError::new(ErrorKind::TooManyArguments(
                        self.prog.builtin_name(b).to_string(),
                    )));
                }
                let mut vals = [0.0; MAX_HOST_ARGS];
                for (i, v) in vals.iter_mut().enumerate().take(n) {
                    *v = self.argument(a, i + 1)?;
                }
                let Some(host) = self.host else {
                    // folding, or an evaluator made without a host: no value yet
                    return Err(ExprError::new(ErrorKind::UndefinedFunction(
                        self.prog.builtin_name(b).to_string(),
                    )));
                };
                match host.call(index, &vals[..n]) {
                    Ok(v) => v,
                    Err(DomainError) => {
                        self.errno = Errno::Domain;
                        0.0
                    }
                }
            }
            Builtin::Arg => {
                let n = c_int(self.argument(a, 1)? + 0.5);
                if n < 1 {
                    self.real_args.len() as f64
                } else {
                    *self
                        .real_args
                        .get(n as usize - 1)
                        .ok_or_else(|| ExprError::new(ErrorKind::MissingRealArgument(n)))?
                }
            }
            _ => match b.unary() {
                // the C library sets no errno the reference notices (sin(1e400) prints -nan)
                Some(f) => f(self.argument(a, 1)?),
                None => 0.0,
            },
        })
    }
}
