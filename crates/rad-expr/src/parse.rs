//! Recursive-descent parser of calcomp's grammar into a [`Program`]'s node arena.
//!
//! Grammar and precedence (Radiance calexpr.c / caldefn.c):
//! ```text
//! statement -> ';' | '$' N '=' E1 | NAME '=' E1 | NAME ':' E1 | NAME '(' P, ... ')' ('='|':') E1
//! E1 -> E1 ('+'|'-') E2 | E2
//! E2 -> E2 ('*'|'/') E3 | E3
//! E3 -> E4 '^' E3 | E4            (right associative)
//! E4 -> '-' E5 | ['+'] E5         (so -2^2 is (-2)^2 = 4, and "- -3" is an error)
//! E5 -> '(' E1 ')' | '$' N | NAME | NAME '(' E1, ... ')' | NUMBER
//! ```
//! Blanks and `{ comments {nested} }` separate tokens. Names are letters, digits, `_`, `.`
//! and the context mark `` ` ``, starting with a letter or the mark. White space ends a
//! name or a number (Radiance 6's rcalc rejects `1 2` and `a b`, unlike 5.x which joined
//! them).

use crate::error::{ErrorKind, ExprError};
use crate::program::{Callee, Def, Node, Program};

/// calcomp's RMAXWORD: longer names are cut to this length.
const MAX_WORD: usize = 127;
/// Deepest expression tree the parser accepts; bounds the evaluator's stack use per
/// expression (Radiance has no limit and overflows its stack instead).
const MAX_NESTING: u32 = 1000;

pub(crate) fn is_id_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '.' || c == '`'
}

fn is_id_byte(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_' || c == b'.' || c == b'`'
}

pub(crate) struct Parser<'a> {
    prog: &'a mut Program,
    text: &'a [u8],
    origin: &'a str,
    /// Index of the lookahead character (`text.len()` at the end).
    at: usize,
    /// Parameter names of the function being defined (calcomp's curfunc).
    params: Vec<String>,
    nesting: u32,
    /// A forward-moving cursor for line numbers: (position, line, start of that line).
    line_cursor: (usize, usize, usize),
    /// With constant folding: the uncombined terms (factors) of each sum (product) built,
    /// keyed by its node and kind (true for sums), so an enclosing sum (product) merges
    /// them and combines all their constants itself, as the reference does.
    raw_terms: std::collections::HashMap<(u32, bool), Vec<u32>>,
}

impl<'a> Parser<'a> {
    pub(crate) fn new(prog: &'a mut Program, text: &'a str, origin: &'a str) -> Self {
        Parser {
            prog,
            text: text.as_bytes(),
            origin,
            at: 0,
            params: Vec::new(),
            nesting: 0,
            line_cursor: (0, 1, 0),
            raw_terms: std::collections::HashMap::new(),
        }
    }

    fn nextc(&self) -> Option<u8> {
        self.text.get(self.at).copied()
    }

    /// Skip blanks and comments from `self.at` to the next significant character.
    fn skip_blank(&mut self) -> Result<(), ExprError> {
        loop {
            match self.nextc() {
                Some(c) if c.is_ascii_whitespace() => self.at += 1,
                Some(b'{') => {
                    let start = self.at;
                    let mut depth = 0usize;
                    loop {
                        match self.nextc() {
                            None => {
                                self.at = start;
                                return Err(self.error("'}' expected"));
                            }
                            Some(b'{') => depth += 1,
                            Some(b'}') => {
                                depth -= 1;
                                if depth == 0 {
                                    self.at += 1;
                                    break;
                                }
                            }
                            _ => {}
                        }
                        self.at += 1;
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    /// Consume the lookahead character and move to the next significant one (calcomp scan).
    fn scan(&mut self) -> Result<(), ExprError> {
        if self.at < self.text.len() {
            self.at += 1;
        }
        self.skip_blank()
    }

    fn error(&self, message: &str) -> ExprError {
        // The position of the lookahead; at the end, the last character (as calcomp's caret).
        let mut pos = self.at.min(self.text.len());
        if pos == self.text.len() {
            while pos > 0 && self.text[pos - 1].is_ascii_whitespace() {
                pos -= 1;
            }
            pos = pos.saturating_sub(1);
        }
        let line_start = self.text[..pos]
            .iter()
            .rposition(|&c| c == b'\n')
            .map_or(0, |i| i + 1);
        let line = 1 + self.text[..line_start]
            .iter()
            .filter(|&&c| c == b'\n')
            .count();
        let line_end = self.text[line_start..]
            .iter()
            .position(|&c| c == b'\n')
            .map_or(self.text.len(), |i| line_start + i);
        let source_line = String::from_utf8_lossy(&self.text[line_start..line_end]).into_owned();
        let column = String::from_utf8_lossy(&self.text[line_start..pos])
            .chars()
            .count()
            + 1;
        ExprError::new(ErrorKind::Syntax {
            origin: self.origin.to_string(),
            line,
            column,
            message: message.to_string(),
            source_line,
        })
    }

    /// "origin:line:column" of a position at or after the previous one asked for.
    fn location(&mut self, pos: usize) -> std::sync::Arc<str> {
        let (mut p, mut line, mut start) = self.line_cursor;
        if pos < p {
            (p, line, start) = (0, 1, 0);
        }
        for (i, &c) in self.text[p..pos].iter().enumerate() {
            if c == b'\n' {
                line += 1;
                start = p + i + 1;
            }
        }
        self.line_cursor = (pos, line, start);
        let column = String::from_utf8_lossy(&self.text[start..pos])
            .chars()
            .count()
            + 1;
        format!("{}:{line}:{column}", self.origin).into()
    }

    /// All statements up to the end of the text (calcomp scompile/fcompile).
    pub(crate) fn statements(&mut self) -> Result<(), ExprError> {
        self.skip_blank()?;
        while self.nextc().is_some() {
            self.statement()?;
            if self.nextc().is_some() {
                if self.nextc() != Some(b';') {
                    return Err(self.error("';' expected"));
                }
                self.scan()?;
            }
        }
        Ok(())
    }

    /// One expression that must use the whole text (calcomp eparse).
    pub(crate) fn whole_expression(&mut self) -> Result<u32, ExprError> {
        self.skip_blank()?;
        let e = self.e1()?;
        if self.nextc().is_some() {
            return Err(self.error("unexpected character"));
        }
        Ok(e)
    }

    fn statement(&mut self) -> Result<(), ExprError> {
        match self.nextc() {
            Some(b';') => return Ok(()),
            Some(b'$') if self.prog.allow_outputs => {
                self.scan_raw();
                let chan = self.integer();
                self.skip_blank()?;
                if self.nextc() != Some(b'=') {
                    return Err(self.error("'=' expected"));
                }
                self.scan()?;
                let body = self.e1()?;
                self.prog.set_output(chan, body);
                return Ok(());
            }
            _ => {}
        }
        self.definition()
    }

    fn definition(&mut self) -> Result<(), ExprError> {
        match self.nextc() {
            Some(c) if c.is_ascii_alphabetic() || c == b'`' => {}
            _ => return Err(self.error("illegal variable name")),
        }
        let loc = self.location(self.at);
        let name = self.name()?;
        let mut is_func = false;
        if self.nextc() == Some(b'(') {
            is_func = true;
            loop {
                self.scan()?;
                match self.nextc() {
                    Some(c) if c.is_ascii_alphabetic() => {}
                    _ => return Err(self.error("illegal parameter name")),
                }
                let p = self.name()?;
                if p.contains('`') {
                    return Err(self.error("illegal parameter name"));
                }
                self.params.push(p);
                if self.nextc() != Some(b',') {
                    break;
                }
            }
            if self.nextc() != Some(b')') {
                self.params.clear();
                return Err(self.error("')' expected"));
            }
            self.scan()?;
        }
        let constant = match self.nextc() {
            Some(b'=') => false,
            Some(b':') => true,
            _ => {
                self.params.clear();
                return Err(self.error("'=' or ':' expected"));
            }
        };
        self.scan()?;
        let body = self.e1();
        let nparams = self.params.len() as u32;
        self.params.clear();
        let body = body?;
        let def = if is_func {
            Def::Func {
                nparams,
                body,
                constant,
            }
        } else {
            Def::Var {
                body,
                constant,
                cache: self.prog.new_cache(),
            }
        };
        self.prog.define(&name, def, Some(loc));
        Ok(())
    }

    /// Step over the lookahead without skipping blanks (inside a token).
    fn scan_raw(&mut self) {
        if self.at < self.text.len() {
            self.at += 1;
        }
    }

    /// Digits of a channel number (calcomp getinum), read raw.
    fn integer(&mut self) -> u32 {
        let mut n: u32 = 0;
        while let Some(c) = self.nextc().filter(u8::is_ascii_digit) {
            n = n.saturating_mul(10).saturating_add(u32::from(c - b'0'));
            self.at += 1;
        }
        n
    }

    fn name(&mut self) -> Result<String, ExprError> {
        let start = self.at;
        while self.nextc().is_some_and(is_id_byte) {
            self.at += 1;
        }
        let end = self.at.min(start + MAX_WORD);
        let name = String::from_utf8_lossy(&self.text[start..end]).into_owned();
        self.skip_blank()?;
        Ok(name)
    }

    fn number(&mut self) -> Result<f64, ExprError> {
        let start = self.at;
        let digits = |p: &mut Self| {
            let s = p.at;
            while p.nextc().is_some_and(|c| c.is_ascii_digit()) {
                p.at += 1;
            }
            p.at - s
        };
        let int_digits = digits(self);
        if self.nextc() == Some(b'.') {
            self.at += 1;
            let frac = digits(self);
            if int_digits == 0 && frac == 0 {
                return Err(self.error("badly formed number"));
            }
        }
        if matches!(self.nextc(), Some(b'e' | b'E')) {
            self.at += 1;
            if matches!(self.nextc(), Some(b'+' | b'-')) {
                self.at += 1;
            }
            if digits(self) == 0 {
                return Err(self.error("missing exponent"));
            }
        }
        let text = std::str::from_utf8(&self.text[start..self.at]).unwrap_or("0");
        let v = text.parse::<f64>().unwrap_or(0.0);
        self.skip_blank()?;
        Ok(v)
    }

    fn nest(&mut self) -> Result<(), ExprError> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return Err(self.error("expression nested too deeply"));
        }
        Ok(())
    }

    fn e1(&mut self) -> Result<u32, ExprError> {
        let base = self.nesting;
        self.nest()?;
        let mut left = self.e2()?;
        if self.prog.fold_constants {
            let r = self.folded_sum(left);
            self.nesting = base;
            return r;
        }
        while let Some(op @ (b'+' | b'-')) = self.nextc() {
            self.scan()?;
            // each operator of a chain deepens the (left-leaning) tree
            self.nest()?;
            let right = self.e2()?;
            left = self.binary(op, left, right)?;
        }
        self.nesting = base;
        Ok(left)
    }

    fn e2(&mut self) -> Result<u32, ExprError> {
        let base = self.nesting;
        let mut left = self.e3()?;
        if self.prog.fold_constants {
            let r = self.folded_product(left);
            self.nesting = base;
            return r;
        }
        while let Some(op @ (b'*' | b'/')) = self.nextc() {
            self.scan()?;
            self.nest()?;
            let right = self.e3()?;
            left = self.binary(op, left, right)?;
        }
        self.nesting = base;
        Ok(left)
    }

    /// Add a term (factor) to a list, merging the uncombined terms of a sum (product) built
    /// before, e.g. in parentheses.
    fn push_flattened(&self, list: &mut Vec<u32>, node: u32, sum: bool) {
        match self.raw_terms.get(&(node, sum)) {
            Some(terms) => list.extend_from_slice(terms),
            None => list.push(node),
        }
    }

    /// Build a sum (product) from its terms and remember them for an enclosing one.
    fn finish_chain(&mut self, list: Vec<u32>, sum: bool) -> u32 {
        let node = self.build_chain(list.clone(), sum);
        if list.len() > 1 {
            self.raw_terms.insert((node, sum), list);
        }
        node
    }

    /// Radiance 6 with constant folding keeps a chain of additions as one list of terms:
    /// parenthesised sums are merged into it, `- c` adds `-c`, a constant left side meeting
    /// a constant is reduced at once, and when the outermost sum is complete all its
    /// constant terms are added, in order, into the first one, in place; a subtraction of
    /// anything else ends the list (the list so far becomes its left operand). Checked bit
    /// for bit against rcalc -od: `x+(y+z)` is (x+y)+z, `x+1+z+2` is (x+3)+z,
    /// `0.1+(x+0.2+0.3)` is ((0.1+0.2)+0.3)+x but `0.1+(0.2+0.3+x)` is (0.1+0.5)+x.
    fn folded_sum(&mut self, first: u32) -> Result<u32, ExprError> {
        let mut terms = Vec::new();
        self.push_flattened(&mut terms, first, true);
        while let Some(op @ (b'+' | b'-')) = self.nextc() {
            self.scan()?;
            self.nest()?;
            let t = self.e2()?;
            // calcomp's rule while parsing: a constant left side and a constant right side
            // are reduced at once (0.2+0.3 becomes 0.5 before anything else sees it)
            if let ([only], Node::Num(v)) = (terms.as_slice(), self.prog.nodes[t as usize]) {
                if let Node::Num(c) = self.prog.nodes[*only as usize] {
                    let folded = if op == b'+' { c + v } else { c - v };
                    terms[0] = self.prog.push_node(Node::Num(folded));
                    continue;
                }
            }
            if op == b'+' {
                self.push_flattened(&mut terms, t, true);
            } else if let Node::Num(v) = self.prog.nodes[t as usize] {
                self.prog.nodes[t as usize] = Node::Num(-v);
                terms.push(t);
            } else {
                let left = self.finish_chain(std::mem::take(&mut terms), true);
                terms.push(self.prog.push_node(Node::Sub(left, t)));
            }
        }
        Ok(self.finish_chain(terms, true))
    }

    /// The same for products: parenthesised products are merged, a constant left side
    /// meeting a constant is reduced at once (49/49 is 1), `/ c` multiplies by `1/c` (a zero
    /// or NaN `c` is "divide by zero constant"), calcomp's zero rules act when the zero
    /// arrives (`e*0` is that 0, `0*e` and `0/e` stay 0; with -ffast-math a NaN counts as
    /// 0), the remaining constants are multiplied in order into the first one when the
    /// outermost product is complete, and a division by anything else ends the list.
    /// `x*49/49` is x*(49*(1/49)) and `-2*x*0` is +0, as in rcalc -od.
    fn folded_product(&mut self, first: u32) -> Result<u32, ExprError> {
        use crate::eval::fast_math_eq as eq;
        let mut factors = Vec::new();
        self.push_flattened(&mut factors, first, false);
        while let Some(op @ (b'*' | b'/')) = self.nextc() {
            self.scan()?;
            self.nest()?;
            let f = self.e3()?;
            let lone_constant = match factors.as_slice() {
                [only] => match self.prog.nodes[*only as usize] {
                    Node::Num(c) => Some(c),
                    _ => None,
                },
                _ => None,
            };
            let fv = match self.prog.nodes[f as usize] {
                Node::Num(v) => Some(v),
                _ => None,
            };
            match (op, lone_constant, fv) {
                (b'*', Some(c), Some(v)) => {
                    factors[0] = self.prog.push_node(Node::Num(c * v));
                }
                (b'/', Some(_), Some(_)) => {
                    // a constant quotient is computed as one (calcomp rconst)
                    let left = factors[0];
                    factors[0] = self.binary(b'/', left, f)?;
                }
                (b'*', _, Some(v)) if eq(v, 0.0) => factors = vec![f],
                (_, Some(c), None) if eq(c, 0.0) => {}
                (b'/', _, Some(v)) => {
                    if eq(v, 0.0) {
                        return Err(self.error("divide by zero constant"));
                    }
                    factors.push(self.prog.push_node(Node::Num(1.0 / v)));
                }
                (b'*', _, _) => self.push_flattened(&mut factors, f, false),
                _ => {
                    let left = self.finish_chain(std::mem::take(&mut factors), false);
                    factors.push(self.prog.push_node(Node::Div(left, f)));
                }
            }
        }
        Ok(self.finish_chain(factors, false))
    }

    /// Combine the constants of a term (factor) list into the first constant and chain the
    /// rest from the left.
    fn build_chain(&mut self, mut list: Vec<u32>, sum: bool) -> u32 {
        // the terms' own nodes stay as they are (an enclosing chain may merge them again):
        // the combined constant is a new node in the first constant's place
        let mut first_num: Option<(usize, f64)> = None;
        let mut k = 0;
        while k < list.len() {
            if let Node::Num(v) = self.prog.nodes[list[k] as usize] {
                match first_num {
                    None => {
                        first_num = Some((k, v));
                        k += 1;
                    }
                    Some((f, c)) => {
                        let c = if sum { c + v } else { c * v };
                        first_num = Some((f, c));
                        list.remove(k);
                    }
                }
            } else {
                k += 1;
            }
        }
        let first_num = first_num.map(|(f, c)| {
            list[f] = self.prog.push_node(Node::Num(c));
            f
        });
        let _ = first_num;
        let mut it = list.into_iter();
        let mut acc = it.next().unwrap_or(0);
        for t in it {
            acc = self.prog.push_node(if sum {
                Node::Add(acc, t)
            } else {
                Node::Mul(acc, t)
            });
        }
        acc
    }

    fn e3(&mut self) -> Result<u32, ExprError> {
        let base = self.e4()?;
        if self.nextc() != Some(b'^') {
            return Ok(base);
        }
        self.scan()?;
        self.nest()?;
        let exp = self.e3()?;
        self.nesting -= 1;
        self.binary(b'^', base, exp)
    }

    fn e4(&mut self) -> Result<u32, ExprError> {
        match self.nextc() {
            Some(b'-') => {
                self.scan()?;
                let e = self.e5()?;
                Ok(match self.prog.nodes[e as usize] {
                    Node::Num(v) => {
                        self.prog.nodes[e as usize] = Node::Num(-v);
                        e
                    }
                    // calcomp does not build -(-E5)
                    Node::Neg(inner) => inner,
                    _ => self.prog.push_node(Node::Neg(e)),
                })
            }
            Some(b'+') => {
                self.scan()?;
                self.e5()
            }
            _ => self.e5(),
        }
    }

    fn e5(&mut self) -> Result<u32, ExprError> {
        match self.nextc() {
            Some(b'(') => {
                self.scan()?;
                let e = self.e1()?;
                if self.nextc() != Some(b')') {
                    return Err(self.error("')' expected"));
                }
                self.scan()?;
                Ok(e)
            }
            Some(b'$') => {
                self.scan_raw();
                let chan = self.integer();
                self.skip_blank()?;
                Ok(self.prog.push_node(Node::Chan(chan)))
            }
            Some(c) if c.is_ascii_alphabetic() || c == b'`' => {
                let name = self.name()?;
                let param = self
                    .params
                    .iter()
                    .position(|p| *p == name)
                    .map(|i| i as u32 + 1);
                if self.nextc() == Some(b'(') {
                    let callee = match param {
                        Some(i) => Callee::Param(i),
                        None => Callee::Sym(self.prog.reference(&name)),
                    };
                    let mut args = Vec::new();
                    loop {
                        self.scan()?;
                        args.push(self.e1()?);
                        if self.nextc() != Some(b',') {
                            break;
                        }
                    }
                    if self.nextc() != Some(b')') {
                        return Err(self.error("')' expected"));
                    }
                    self.scan()?;
                    let constant = self.prog.fold_constants
                        && matches!(callee, Callee::Sym(s) if self.is_const_function(s))
                        && args.iter().all(|&a| match self.prog.nodes[a as usize] {
                            Node::Num(_) => true,
                            Node::Var(s) => self.is_const_function(s),
                            _ => false,
                        });
                    let first_arg = self.prog.call_args.len() as u32;
                    let nargs = args.len() as u32;
                    self.prog.call_args.extend(args);
                    let call = self.prog.push_node(Node::Call {
                        callee,
                        first_arg,
                        nargs,
                    });
                    if constant {
                        self.reduce(call)?;
                    }
                    return Ok(call);
                }
                Ok(match param {
                    Some(i) => self.prog.push_node(Node::Param(i)),
                    None => {
                        let id = self.prog.reference(&name);
                        let var = self.prog.push_node(Node::Var(id));
                        let constant = matches!(
                            self.prog.syms[id as usize].def,
                            Def::Var { constant: true, .. }
                        );
                        if self.prog.fold_constants && constant {
                            self.reduce(var)?;
                        }
                        var
                    }
                })
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                let v = self.number()?;
                Ok(self.prog.push_node(Node::Num(v)))
            }
            _ => Err(self.error("unexpected character")),
        }
    }

    /// calcomp's isconstfun: a function defined with ':' or, when not redefined, a library
    /// function of constant value (not `in`, not `arg`).
    fn is_const_function(&self, sym: u32) -> bool {
        let s = &self.prog.syms[sym as usize];
        match s.def {
            Def::Func { constant, .. } => constant,
            Def::None => s.lib.is_some_and(|b| b.is_constant()),
            _ => false,
        }
    }

    /// calcomp's rconst: evaluate a constant subexpression now and keep its value. Warnings
    /// while doing so (a division by zero, select() out of range) make it an error, as
    /// calcomp's errno check does.
    fn reduce(&mut self, node: u32) -> Result<(), ExprError> {
        let prog: &Program = self.prog;
        let mut ev = crate::Evaluator::for_folding(prog);
        ev.set_warnings(prog.parse_warnings);
        let v = match ev.fold_node(node) {
            Ok(v) => v,
            Err(e) => {
                // an evaluation error while folding is reported where the parser stands
                return Err(match e.kind() {
                    ErrorKind::ExternalInConstant(_) => {
                        self.error("ray parameter used in constant expression")
                    }
                    _ => self.error(&e.to_string()),
                });
            }
        };
        if ev.errno_set() {
            return Err(self.error("bad constant expression"));
        }
        // calcomp caches a constant's value in its definition the first time it is computed,
        // so later uses, even ones parsed before, see the value computed now (with an empty
        // input record in rcalc).
        let settled: Vec<(u32, f64)> = ev.settled_constants().collect();
        drop(ev);
        if !settled.is_empty() {
            for id in 0..self.prog.syms.len() {
                if let Def::Var {
                    constant: true,
                    cache,
                    ..
                } = self.prog.syms[id].def
                {
                    if let Ok(k) = settled.binary_search_by_key(&cache, |&(c, _)| c) {
                        let body = self.prog.push_node(Node::Num(settled[k].1));
                        self.prog.syms[id].def = Def::Var {
                            body,
                            constant: true,
                            cache,
                        };
                    }
                }
            }
        }
        self.prog.nodes[node as usize] = Node::Num(v);
        Ok(())
    }

    /// Build a binary node. With constant folding (E_RCONST) two numbers are combined now,
    /// and calcomp's algebra applies: `e/c` -> `e*(1/c)`, `e*0`, `0*e`, `0/e` -> 0, `0^e` -> 0,
    /// `e^0`, `1^e` -> 1, `e^1` -> e, where a NaN constant counts as equal to 0 and to 1 (the
    /// -ffast-math comparison, see [`crate::eval::fast_math_eq`]). Without folding the tree
    /// is kept as written: even `2^2` is computed at evaluation time, where it clears errno.
    #[allow(clippy::redundant_guards)] // guards read as calcomp's rules
    fn binary(&mut self, op: u8, l: u32, r: u32) -> Result<u32, ExprError> {
        use crate::eval::fast_math_eq as eq;
        let ln = self.prog.nodes[l as usize];
        let rn = self.prog.nodes[r as usize];
        let n = match op {
            b'+' => Node::Add(l, r),
            b'-' => Node::Sub(l, r),
            b'*' => Node::Mul(l, r),
            b'/' => Node::Div(l, r),
            _ => Node::Pow(l, r),
        };
        if !self.prog.fold_constants {
            return Ok(self.prog.push_node(n));
        }
        if let (Node::Num(_), Node::Num(_)) = (ln, rn) {
            let node = self.prog.push_node(n);
            self.reduce(node)?;
            return Ok(node);
        }
        match (op, ln, rn) {
            // Radiance 6's rcalc turns e - c into e + (-c): with e = -0 and c = 0 it prints
            // 0 (its sums start from 0) where subtraction gives -0 (rcalc -e '$1=x-0;x=-0'
            // file, while -n, without folding, prints -0).
            (b'-', _, Node::Num(c)) => {
                self.prog.nodes[r as usize] = Node::Num(-c);
                return Ok(self.prog.push_node(Node::Add(l, r)));
            }
            (b'/', _, Node::Num(c)) => {
                if eq(c, 0.0) {
                    return Err(self.error("divide by zero constant"));
                }
                self.prog.nodes[r as usize] = Node::Num(1.0 / c);
                return Ok(self.prog.push_node(Node::Mul(l, r)));
            }
            (b'*', _, Node::Num(c)) if eq(c, 0.0) => return Ok(r),
            (b'*' | b'/', Node::Num(c), _) if eq(c, 0.0) => return Ok(l),
            (b'^', Node::Num(c), _) if eq(c, 0.0) => return Ok(l),
            (b'^', _, Node::Num(c)) if eq(c, 0.0) => {
                return Ok(self.prog.push_node(Node::Num(1.0)))
            }
            (b'^', Node::Num(c), _) if eq(c, 1.0) => {
                return Ok(self.prog.push_node(Node::Num(1.0)))
            }
            (b'^', _, Node::Num(c)) if eq(c, 1.0) => return Ok(l),
            _ => {}
        }
        Ok(self.prog.push_node(n))
    }
}
