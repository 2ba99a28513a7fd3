//! The compiled form of a set of .cal definitions: a symbol table (variables and functions
//! share one name space, as in calcomp), an arena of expression nodes whose references are
//! resolved to symbol indices, output channel assignments (`$1 = ...`), and the context
//! qualification of names (`name`ctx`) that the renderer uses per function file.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::builtins::Builtin;
use crate::error::ExprError;
use crate::parse::Parser;

/// Index of a symbol (variable or function name) in a [`Program`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct VarId(pub(crate) u32);

/// Index of a function symbol in a [`Program`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FuncId(pub(crate) u32);

/// An external value the caller sets per evaluation (`Dx`, `Px`, `recno` ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Slot(pub(crate) u32);

/// A standalone compiled expression (not a definition), e.g. one of rcalc's `-o` fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ExprId(pub(crate) u32);

/// Who a call node calls: a named symbol, or the function passed as parameter `n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Callee {
    Sym(u32),
    Param(u32),
}

/// One expression node. Children are indices into [`Program::nodes`]; call arguments are a
/// range of [`Program::call_args`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Node {
    Num(f64),
    Var(u32),
    /// The 1-based parameter of the function being defined.
    Param(u32),
    /// `$n`: input channel n of the current record.
    Chan(u32),
    Neg(u32),
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Pow(u32, u32),
    Call {
        callee: Callee,
        first_arg: u32,
        nargs: u32,
    },
}

/// The current definition of a symbol.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Def {
    None,
    /// `x = e;` (or `x : e;` when `constant`); `cache` indexes the evaluator's value cache.
    Var {
        body: u32,
        constant: bool,
        cache: u32,
    },
    /// `f(a, b) = e;` (or `f(a) : e;` when `constant`)
    Func {
        nparams: u32,
        body: u32,
        constant: bool,
    },
    /// A value the caller sets per evaluation.
    External(u32),
}

#[derive(Debug, Clone)]
pub(crate) struct Symbol {
    pub name: String,
    pub def: Def,
    pub lib: Option<Builtin>,
    /// Where the current definition was read: "origin:line:column".
    pub loc: Option<std::sync::Arc<str>>,
}

/// Compiled definitions; `Send + Sync`, share one across threads and give each thread an
/// [`crate::Evaluator`].
#[derive(Debug, Clone)]
pub struct Program {
    pub(crate) syms: Vec<Symbol>,
    pub(crate) by_name: HashMap<String, u32>,
    pub(crate) nodes: Vec<Node>,
    pub(crate) call_args: Vec<u32>,
    /// `$n = e` statements, sorted by channel (rcalc output columns).
    pub(crate) outputs: Vec<(u32, u32)>,
    pub(crate) exprs: Vec<u32>,
    pub(crate) ncache: u32,
    pub(crate) nexternals: u32,
    pub(crate) external_names: Vec<String>,
    /// The context path, "" (global) or "`ctx`outer", as calcomp's setcontext keeps it.
    pub(crate) context: String,
    /// Whether `$n = e;` statements are accepted (rcalc yes, the renderer's files no).
    pub(crate) allow_outputs: bool,
    /// calcomp's E_RCONST: reduce constant subexpressions while parsing (rcalc, rtrace).
    pub(crate) fold_constants: bool,
    /// Whether warnings met while folding constants are printed (rcalc -w turns them off).
    pub(crate) parse_warnings: crate::Warnings,
    pub(crate) library: HashMap<String, Builtin>,
    /// Names of the host functions, by [`Builtin::Host`] index.
    pub(crate) host_names: Vec<String>,
    /// calcomp's E_REDEFW (the renderer's function files, not rcalc): warn when a name is
    /// defined again with a different expression.
    pub(crate) redefine_warnings: bool,
    /// How many such warnings were printed.
    pub(crate) redefinitions: usize,
    /// The compiled code, made when the first [`crate::Evaluator`] needs it and dropped by
    /// every change of the program.
    pub(crate) code: std::sync::OnceLock<crate::compile::Code>,
}

/// Whether a definition is a constant (`x : e`, `f(a) : e`).
fn old_constant(d: Def) -> bool {
    matches!(
        d,
        Def::Var { constant: true, .. } | Def::Func { constant: true, .. }
    )
}

/// The context mark of calcomp names (`` ` ``).
pub const CONTEXT_MARK: char = '`';

impl Default for Program {
    fn default() -> Self {
        Program::new()
    }
}

impl Program {
    /// An empty program with calcomp's standard library (if select min max rand floor ceil
    /// sqrt exp log log10 sin cos tan asin acos atan atan2).
    pub fn new() -> Program {
        let mut p = Program {
            syms: Vec::new(),
            by_name: HashMap::new(),
            nodes: Vec::new(),
            call_args: Vec::new(),
            outputs: Vec::new(),
            exprs: Vec::new(),
            ncache: 0,
            nexternals: 0,
            external_names: Vec::new(),
            context: String::new(),
            allow_outputs: true,
            fold_constants: false,
            parse_warnings: crate::Warnings::Print,
            redefine_warnings: false,
            redefinitions: 0,
            library: HashMap::new(),
            host_names: Vec::new(),
            code: std::sync::OnceLock::new(),
        };
        for b in Builtin::STANDARD {
            p.add_builtin(*b);
        }
        p
    }

    /// rcalc's environment: the standard library, `in(n)` and the constant `PI`.
    pub fn for_rcalc() -> Program {
        let mut p = Program::new();
        p.fold_constants = true;
        p.add_builtin(Builtin::In);
        // rcalc: varset("PI", ':', M_PI) before any -e or -f.
        p.define_constant("PI", std::f64::consts::PI);
        p
    }

    /// Add the functions the renderer's function files may call: `arg(n)` (the modifier's
    /// real arguments, see [`crate::Evaluator::set_real_args`]), `erf`, `erfc` (rtrace's
    /// initfunc), and the noise functions of noise3.c (`noise3`, `noise3x` ... `fnoise3`,
    /// `hermite`). Output statements (`$1 = e`) are refused, as in rtrace.
    pub fn add_ray_library(&mut self) {
        self.code.take();
        for b in Builtin::RAY {
            self.add_builtin(*b);
        }
        self.allow_outputs = false;
        // rtrace's initfunc sets E_RCONST
        self.fold_constants = true;
    }

    /// Reduce constant subexpressions while parsing, as calcomp's E_RCONST does (on for
    /// rcalc and the renderer; rcalc's -n turns it off for what follows). Observable: `x*0`
    /// becomes 0 even for a NaN `x`, `e/c` becomes `e*(1/c)`, a constant `a : 2` is
    /// replaced by its value where it is used, and a constant division by zero is a syntax
    /// error ("bad constant expression", "divide by zero constant").
    pub fn set_fold_constants(&mut self, fold: bool) {
        self.code.take();
        self.fold_constants = fold;
    }

    /// Whether warnings met while folding constants at parse time are printed.
    pub fn set_parse_warnings(&mut self, w: crate::Warnings) {
        self.code.take();
        self.parse_warnings = w;
    }

    /// Warn on stderr when a definition replaces a different one, as the renderer's
    /// calcomp does (E_REDEFW): "`name`: constant redefined" when the old one was a
    /// constant (`:`), "`name`: redefined" otherwise. rcalc leaves this off.
    pub fn set_redefine_warnings(&mut self, on: bool) {
        self.code.take();
        self.redefine_warnings = on;
    }

    /// How many redefinition warnings [`Program::set_redefine_warnings`] printed.
    pub fn redefinition_warnings(&self) -> usize {
        self.redefinitions
    }

    /// Make one builtin available (relinks symbols already referenced by that name).
    pub fn add_builtin(&mut self, b: Builtin) {
        self.code.take();
        // Every library function has a symbol, so that func_id finds it without a reference.
        self.library.insert(b.name().to_string(), b);
        let id = self.insert_exact(b.name());
        self.syms[id as usize].lib = Some(b);
    }

    /// A library function named `name` whose value the host computes (calcomp's funset
    /// with a C function, as pcomb's `ri`, `li`, `Dx` ...): calls give what
    /// [`crate::HostFunctions::call`] of the evaluator's host returns for this index, with
    /// every argument computed first. A definition of `name` in a loaded file overrides it,
    /// as in calcomp.
    pub fn define_host_function(&mut self, name: &str) -> u16 {
        self.code.take();
        let index = match self.host_names.iter().position(|n| n == name) {
            Some(i) => i as u16,
            None => {
                self.host_names.push(name.to_string());
                (self.host_names.len() - 1) as u16
            }
        };
        let b = Builtin::Host(index);
        self.library.insert(name.to_string(), b);
        let id = self.insert_exact(name);
        self.syms[id as usize].lib = Some(b);
        index
    }

    /// The name a library function is called by (a host function's own name).
    pub(crate) fn builtin_name(&self, b: Builtin) -> &str {
        match b {
            Builtin::Host(i) => &self.host_names[i as usize],
            _ => b.name(),
        }
    }

    /// Whether `$n = e;` output statements are accepted.
    pub fn set_allow_outputs(&mut self, allow: bool) {
        self.code.take();
        self.allow_outputs = allow;
    }

    /// Load definitions from a file found on the search path (see [`search_path`]).
    pub fn load_file(&mut self, name: &str) -> Result<(), ExprError> {
        self.code.take();
        let path =
            find_file(name).ok_or_else(|| ExprError::file(name, "cannot find file on RAYPATH"))?;
        let text = std::fs::read(&path).map_err(|e| ExprError::file(name, e))?;
        let text = String::from_utf8_lossy(&text);
        let origin = path.to_string_lossy().into_owned();
        self.load_str(&text, &origin)
    }

    /// Compile `x = e;` statements; `origin` names the text in error messages.
    pub fn load_str(&mut self, text: &str, origin: &str) -> Result<(), ExprError> {
        self.code.take();
        let mut p = Parser::new(self, text, origin);
        p.statements()
    }

    /// Compile a standalone expression (an rcalc `-o` field, a material's expression
    /// argument) in the current context.
    pub fn compile_expr(&mut self, text: &str, origin: &str) -> Result<ExprId, ExprError> {
        self.code.take();
        let mut p = Parser::new(self, text, origin);
        let node = p.whole_expression()?;
        self.exprs.push(node);
        Ok(ExprId(self.exprs.len() as u32 - 1))
    }

    /// A variable the caller sets per evaluation. It replaces any definition of `name`;
    /// a later definition in a loaded file replaces it in turn (calcomp's varset).
    pub fn define_external(&mut self, name: &str) -> Slot {
        self.code.take();
        let q = self.qualify(name);
        let id = self.insert_exact(&q);
        if let Def::External(s) = self.syms[id as usize].def {
            return Slot(s);
        }
        let s = self.nexternals;
        self.nexternals += 1;
        self.external_names.push(q);
        self.syms[id as usize].def = Def::External(s);
        Slot(s)
    }

    /// Define `name : value` (calcomp's varset with ':').
    pub fn define_constant(&mut self, name: &str, value: f64) {
        self.code.take();
        let body = self.push_node(Node::Num(value));
        let cache = self.new_cache();
        let q = self.qualify(name);
        let id = self.insert_exact(&q);
        self.syms[id as usize].def = Def::Var {
            body,
            constant: true,
            cache,
        };
    }

    /// The symbol a variable name resolves to in the current context, if it is defined.
    pub fn var_slot(&self, name: &str) -> Option<VarId> {
        let id = self.lookup(name)?;
        match self.syms[id as usize].def {
            Def::Var { .. } | Def::External(_) => Some(VarId(id)),
            _ => None,
        }
    }

    /// The symbol a function name resolves to (a definition or a library function).
    pub fn func_id(&self, name: &str) -> Option<FuncId> {
        if let Some(id) = self.lookup(name) {
            let s = &self.syms[id as usize];
            if matches!(s.def, Def::Func { .. }) || s.lib.is_some() {
                return Some(FuncId(id));
            }
        }
        None
    }

    /// Whether `name` has a variable definition (calcomp's vardefined; rcalc's `cond`).
    pub fn is_var_defined(&self, name: &str) -> bool {
        self.var_slot(name).is_some()
    }

    /// Whether `name` has been referenced or defined at all (calcomp's varlookup != NULL;
    /// rcalc sets `recno` and `outno` only when they are).
    pub fn is_referenced(&self, name: &str) -> bool {
        self.lookup(name).is_some()
    }

    /// The number of output channel statements (`$n = e`).
    pub fn outputs(&self) -> impl Iterator<Item = u32> + '_ {
        self.outputs.iter().map(|&(c, _)| c)
    }

    /// The largest input channel `$n` any expression reads (0 if none).
    pub fn max_input_channel(&self) -> u32 {
        self.nodes
            .iter()
            .filter_map(|n| match n {
                Node::Chan(c) => Some(*c),
                _ => None,
            })
            .max()
            .unwrap_or(0)
    }

    /// Whether any call resolves to the builtin `b` (rcalc reads every input column when
    /// `in(n)` is called).
    pub fn uses_builtin(&self, b: Builtin) -> bool {
        self.nodes.iter().any(|n| match n {
            Node::Call {
                callee: Callee::Sym(s),
                ..
            } => self.syms[*s as usize].lib == Some(b),
            _ => false,
        })
    }

    /// Number of externals defined (the size of the evaluator's external table).
    pub fn external_count(&self) -> usize {
        self.nexternals as usize
    }

    /// Set the context path as calcomp's setcontext does: `ctx` becomes "`ctx"; "" clears.
    /// Names defined afterwards are qualified with it; lookups fall back to outer contexts.
    pub fn set_context(&mut self, ctx: &str) {
        self.code.take();
        let ctx = ctx.trim_start_matches(CONTEXT_MARK);
        if ctx.is_empty() {
            self.context.clear();
            return;
        }
        let mut c = String::with_capacity(ctx.len() + 1);
        c.push(CONTEXT_MARK);
        for ch in ctx.chars() {
            c.push(if crate::parse::is_id_char(ch) {
                ch
            } else {
                '_'
            });
        }
        while c.ends_with(CONTEXT_MARK) {
            c.pop();
        }
        self.context = c;
    }

    /// Push a context in front of the current one (calcomp's pushcontext).
    pub fn push_context(&mut self, ctx: &str) {
        self.code.take();
        let old = std::mem::take(&mut self.context);
        self.set_context(ctx);
        self.context.push_str(&old);
    }

    /// Drop the innermost context (calcomp's popcontext).
    pub fn pop_context(&mut self) {
        self.code.take();
        if self.context.is_empty() {
            return;
        }
        match self.context[1..].find(CONTEXT_MARK) {
            Some(i) => self.context = self.context[i + 1..].to_string(),
            None => self.context.clear(),
        }
    }

    /// The current context path ("" when global).
    pub fn context(&self) -> &str {
        &self.context
    }

    // ---- internals shared with the parser ----

    /// The compiled code of the program as it is now.
    pub(crate) fn code(&self) -> &crate::compile::Code {
        self.code
            .get_or_init(|| crate::compile::Code::compile(self))
    }

    pub(crate) fn push_node(&mut self, n: Node) -> u32 {
        self.nodes.push(n);
        self.nodes.len() as u32 - 1
    }

    pub(crate) fn new_cache(&mut self) -> u32 {
        self.ncache += 1;
        self.ncache - 1
    }

    /// calcomp's qualname(name, level): `None` past the global level.
    fn qualname(&self, name: &str, level: usize) -> Option<String> {
        let mut nam = name;
        if let Some(rest) = nam.strip_prefix(CONTEXT_MARK) {
            // explicit local: only the current context
            if level > 0 {
                return None;
            }
            nam = rest;
        }
        if let Some(base) = nam.strip_suffix(CONTEXT_MARK) {
            // explicit global
            if level > 0 {
                return None;
            }
            return Some(base.to_string());
        }
        let mut ctx = self.context.as_str();
        for _ in 0..level {
            if ctx.is_empty() {
                return None;
            }
            ctx = match ctx[1..].find(CONTEXT_MARK) {
                Some(i) => &ctx[i + 1..],
                None => "",
            };
        }
        let mut q = String::with_capacity(nam.len() + ctx.len());
        q.push_str(nam);
        q.push_str(ctx);
        Some(q)
    }

    fn qualify(&self, name: &str) -> String {
        self.qualname(name, 0).unwrap_or_default()
    }

    /// calcomp's varlookup: the most qualified existing symbol.
    pub(crate) fn lookup(&self, name: &str) -> Option<u32> {
        let mut level = 0;
        while let Some(q) = self.qualname(name, level) {
            if let Some(&id) = self.by_name.get(&q) {
                return Some(id);
            }
            level += 1;
        }
        None
    }

    /// calcomp's varinsert: link a reference to a symbol, creating it (qualified with the
    /// current context unless it names a library function) if no match exists yet.
    pub(crate) fn reference(&mut self, name: &str) -> u32 {
        if let Some(id) = self.lookup(name) {
            return id;
        }
        let lib = self.library.get(name).copied();
        let q = if lib.is_some() {
            name.to_string()
        } else {
            self.qualify(name)
        };
        self.insert_new(q, lib)
    }

    /// The symbol of an already qualified name (a definition's target).
    pub(crate) fn insert_exact(&mut self, qname: &str) -> u32 {
        if let Some(&id) = self.by_name.get(qname) {
            return id;
        }
        let lib = self.library.get(qname).copied();
        self.insert_new(qname.to_string(), lib)
    }

    fn insert_new(&mut self, name: String, lib: Option<Builtin>) -> u32 {
        let id = self.syms.len() as u32;
        self.by_name.insert(name.clone(), id);
        self.syms.push(Symbol {
            name,
            def: Def::None,
            lib,
            loc: None,
        });
        id
    }

    pub(crate) fn define(&mut self, name: &str, def: Def, loc: Option<std::sync::Arc<str>>) {
        let q = self.qualify(name);
        let id = self.insert_exact(&q);
        if self.redefine_warnings {
            let old = self.syms[id as usize].def;
            // calcomp epcmp: the definition type (= or :) and the folded expression
            let differ = match (old, def) {
                (Def::Var { .. } | Def::Func { .. }, _)
                    if old_constant(old) != old_constant(def) =>
                {
                    true
                }
                (Def::Var { body: a, .. }, Def::Var { body: b, .. }) => !self.same_expr(a, b),
                (Def::Func { body: a, .. }, Def::Func { body: b, .. }) => !self.same_expr(a, b),
                (Def::Var { .. }, Def::Func { .. }) | (Def::Func { .. }, Def::Var { .. }) => true,
                _ => false,
            };
            if differ {
                let what = if old_constant(old) {
                    "constant redefined"
                } else {
                    "redefined"
                };
                eprintln!("{}: {q}: {what}", rad_cli::progname());
                self.redefinitions += 1;
            }
        }
        self.syms[id as usize].def = def;
        self.syms[id as usize].loc = loc;
    }

    /// calcomp epcmp, negated: two expression trees alike (numbers within 1e-12
    /// relatively, references to the same symbol, parameter or channel).
    fn same_expr(&self, a: u32, b: u32) -> bool {
        let (na, nb) = (self.nodes[a as usize], self.nodes[b as usize]);
        match (na, nb) {
            (Node::Num(x), Node::Num(y)) => {
                if y == 0.0 {
                    x == 0.0
                } else {
                    let d = x / y;
                    (0.999999999999..=1.000000000001).contains(&d)
                }
            }
            (Node::Var(x), Node::Var(y)) => x == y,
            (Node::Param(x), Node::Param(y)) | (Node::Chan(x), Node::Chan(y)) => x == y,
            (Node::Neg(x), Node::Neg(y)) => self.same_expr(x, y),
            (Node::Add(a1, a2), Node::Add(b1, b2))
            | (Node::Sub(a1, a2), Node::Sub(b1, b2))
            | (Node::Mul(a1, a2), Node::Mul(b1, b2))
            | (Node::Div(a1, a2), Node::Div(b1, b2))
            | (Node::Pow(a1, a2), Node::Pow(b1, b2)) => {
                self.same_expr(a1, b1) && self.same_expr(a2, b2)
            }
            (
                Node::Call {
                    callee: ca,
                    first_arg: fa,
                    nargs: n,
                },
                Node::Call {
                    callee: cb,
                    first_arg: fb,
                    nargs: m,
                },
            ) => {
                ca == cb
                    && n == m
                    && (0..n).all(|k| {
                        self.same_expr(
                            self.call_args[(fa + k) as usize],
                            self.call_args[(fb + k) as usize],
                        )
                    })
            }
            _ => false,
        }
    }

    pub(crate) fn sym_loc(&self, id: u32) -> Option<&str> {
        self.syms[id as usize].loc.as_deref()
    }

    pub(crate) fn set_output(&mut self, chan: u32, body: u32) {
        match self.outputs.binary_search_by_key(&chan, |&(c, _)| c) {
            Ok(i) => self.outputs[i].1 = body,
            Err(i) => self.outputs.insert(i, (chan, body)),
        }
    }

    pub(crate) fn sym_name(&self, id: u32) -> &str {
        &self.syms[id as usize].name
    }
}

/// The directories searched for a relative file name, in order: the entries of `RAYPATH`
/// (colon-separated; an empty entry is the current directory; Radiance's default
/// `.:/usr/local/lib/ray` when unset), then `$RADIANCE_RS_LIB`, then this workspace's
/// `lib/` folder found relative to the executable (`<exe_dir>/../../lib`, i.e. the repository
/// root when running from `target/<profile>/`), `<exe_dir>/../lib` (an installed tree), and
/// last the source tree's `lib/` recorded at build time.
pub fn search_path() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = match std::env::var("RAYPATH") {
        Ok(p) => p.split(':').map(PathBuf::from).collect(),
        Err(_) => vec![PathBuf::from("."), PathBuf::from("/usr/local/lib/ray")],
    };
    if let Ok(p) = std::env::var("RADIANCE_RS_LIB") {
        dirs.extend(p.split(':').map(PathBuf::from));
    }
    if let Ok(exe) = std::env::current_exe() {
        if let Some(dir) = exe.parent() {
            dirs.push(dir.join("../../lib"));
            // An installed tree: <prefix>/bin next to <prefix>/lib.
            dirs.push(dir.join("../lib"));
        }
    }
    // The source tree's lib/ as it was when this binary was built, so that binaries built
    // into any CARGO_TARGET_DIR still find skybright.cal without RAYPATH.
    dirs.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../lib"));
    dirs
}

/// Find a file as Radiance's getpath does: absolute names and names starting with `.` are
/// taken as they are; others are tried in each directory of [`search_path`].
pub fn find_file(name: &str) -> Option<PathBuf> {
    let p = Path::new(name);
    if p.is_absolute() || name.starts_with('.') || name.starts_with('~') {
        let p = if let Some(rest) = name.strip_prefix("~/") {
            PathBuf::from(std::env::var("HOME").ok()?).join(rest)
        } else {
            p.to_path_buf()
        };
        return p.is_file().then_some(p);
    }
    for d in search_path() {
        let cand = if d.as_os_str().is_empty() {
            PathBuf::from(name)
        } else {
            d.join(name)
        };
        if cand.is_file() {
            return Some(cand);
        }
    }
    None
}
