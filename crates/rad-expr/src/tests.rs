//! Unit tests of parsing and evaluation; expected values are the reference rcalc's output
//! (Radiance 6, `rcalc -n -e ...`, where -n turns constant folding off) unless derived by
//! hand as stated; the folding tests cite `rcalc -e ... file` (record mode).

use crate::{ErrorKind, Evaluator, Program};

fn eval1(defs: &str, var: &str) -> Result<f64, crate::ExprError> {
    let mut p = Program::for_rcalc();
    p.set_fold_constants(false);
    p.load_str(defs, "test")?;
    let mut ev = Evaluator::new(&p);
    ev.set_warnings(crate::Warnings::Count);
    ev.eval_var_named(var)
}

fn v(defs: &str) -> f64 {
    match eval1(defs, "r") {
        Ok(x) => x,
        Err(e) => panic!("{defs}: {e}"),
    }
}

// Exact comparisons: these are exactly representable results or the same libm call.
#[test]
fn precedence_matches_calcomp() {
    assert_eq!(v("r = -2^2"), 4.0); // rcalc prints 4
    assert_eq!(v("r = 2^3^2"), 512.0); // right associative
    assert_eq!(v("r = 2^-1"), 0.5);
    assert_eq!(v("r = +3"), 3.0);
    assert_eq!(v("r = 1+2*3-4/2"), 5.0);
    assert_eq!(v("r = -(-(3))"), 3.0);
    assert_eq!(v("r = 2*-3"), -6.0);
}

#[test]
fn library_functions() {
    assert_eq!(v("r = if(1,2,3)"), 2.0);
    assert_eq!(v("r = if(0,2,3)"), 3.0);
    assert_eq!(v("r = if(1,2)"), 2.0); // lazy: the missing else is never asked for
    assert_eq!(v("r = select(0,5,6,7)"), 3.0);
    assert_eq!(v("r = select(3,5,6,7)"), 7.0);
    assert_eq!(v("r = select(4,5,6,7)"), 0.0); // domain error warning, then 0
    assert_eq!(v("r = max(1,5,3)"), 5.0);
    assert_eq!(v("r = min(4,-5,3)"), -5.0);
    assert_eq!(v("r = floor(2.5)+ceil(2.5)"), 5.0);
    assert_eq!(v("r = atan2(1,2)"), 1f64.atan2(2.0));
    // rcalc prints 0.318359184 for rand(3); hand-check of the formula to 1e-9 (print precision).
    assert!((v("r = rand(3)") - 0.318359184).abs() < 1e-9);
    assert_eq!(v("r = PI"), std::f64::consts::PI);
}

#[test]
fn division_by_zero_gives_zero_and_domain_errors_nan() {
    assert_eq!(v("r = 1/0"), 0.0);
    assert_eq!(v("r = x/(1-1); x = 1"), 0.0);
    assert!(v("r = sqrt(-1)").is_nan());
    assert!(v("r = (-8)^(1/3)").is_nan());
    assert_eq!(v("r = log(0)"), f64::NEG_INFINITY);
    assert_eq!(v("r = 0^-1"), f64::INFINITY);
}

#[test]
fn definitions_forward_references_and_redefinition() {
    assert_eq!(v("r = x; x : y; y = 3"), 3.0);
    assert_eq!(v("a : 2; r = a*3; a : 5"), 15.0); // latest definition wins (rcalc: 15)
    assert_eq!(v("f(x) = x*2; r = f(3); f(x) = x*3"), 9.0);
    assert_eq!(v("r = h(k,1); h(g,x) = g(x); k(y) = y*2"), 2.0); // function parameter
    assert_eq!(v("r = h(sin,1); h(g,x) = g(x)"), 1f64.sin());
    assert_eq!(v("r = 1 {comment {nested}} + 2"), 3.0);
    assert_eq!(v("r = x`; x = 3"), 3.0);
    assert_eq!(v("r = `x; x = 3"), 3.0);
    assert_eq!(v("r = x`a; x`a = 4"), 4.0);
    assert_eq!(v("r = 3;;"), 3.0);
}

#[test]
fn redefinition_warnings_as_the_renderer_prints_them() {
    // the reference rtrace 6.0a on a function file of these lines printed 4 warnings:
    // a`t: constant redefined, b`t, c`t and f`t: redefined (g's renamed parameter, and
    // h and m, equal once constants are folded, gave none)
    let mut p = Program::new();
    p.set_fold_constants(true);
    p.load_str("PI : 3.14159265358979323846;", "init").unwrap();
    p.set_redefine_warnings(true);
    p.set_context("t");
    p.load_str(
        "a:1; a=1; b=1; b:1; c=1; c:2; f(x)=x; f(x)=2*x; g(x)=x; g(y)=y; \
         h=PI*2; h=2*PI; k=sin(1); k=sin(1); m=3; m=2+1;",
        "t.cal",
    )
    .unwrap();
    assert_eq!(p.redefinition_warnings(), 4);
    // rcalc leaves them off
    let mut q = Program::new();
    q.load_str("a:1; a:2;", "e").unwrap();
    assert_eq!(q.redefinition_warnings(), 0);
}

#[test]
fn self_reference_reads_previous_value() {
    // rcalc -e '$1=x;x=x+1' prints 1 2 3 on three records.
    let mut p = Program::new();
    p.load_str("x = x + 1;", "t").unwrap();
    let id = p.var_slot("x").unwrap();
    let mut ev = Evaluator::new(&p);
    for want in [1.0, 2.0, 3.0] {
        ev.invalidate();
        assert_eq!(ev.var(id).unwrap(), want);
        assert_eq!(ev.var(id).unwrap(), want); // cached within one evaluation
    }
}

#[test]
fn externals_invalidate_the_cache() {
    let mut p = Program::new();
    p.load_str("y = 2*Px;", "t").unwrap();
    let px = p.define_external("Px");
    let y = p.var_slot("y").unwrap();
    let mut ev = Evaluator::new(&p);
    ev.set(px, 1.0);
    assert_eq!(ev.var(y).unwrap(), 2.0);
    ev.set(px, 5.0);
    assert_eq!(ev.var(y).unwrap(), 10.0);
}

#[test]
fn call_with_values() {
    let mut p = Program::new();
    p.load_str("f(a,b) = a - b; g(x) = x + arg(0);", "t")
        .unwrap();
    p.add_ray_library();
    let f = p.func_id("f").unwrap();
    let mut ev = Evaluator::new(&p);
    assert_eq!(ev.call(f, &[5.0, 3.0]).unwrap(), 2.0);
    let e = ev.call(f, &[5.0]).unwrap_err();
    assert_eq!(e.to_string(), "f(): too few arguments");
    ev.set_real_args(&[1.0, 2.0]);
    assert_eq!(ev.call_named("g", &[1.0]).unwrap(), 3.0);
    assert_eq!(ev.call_named("sqrt", &[16.0]).unwrap(), 4.0);
}

#[test]
fn undefined_symbols_are_named() {
    let e = eval1("r = x", "r").unwrap_err();
    assert_eq!(e.to_string(), "x: undefined variable");
    let e = eval1("r = j0(1)", "r").unwrap_err();
    assert_eq!(e.to_string(), "j0(): undefined function");
    let e = eval1("r = sin", "r").unwrap_err();
    assert_eq!(e.to_string(), "sin: undefined variable");
    let e = eval1("g(x,y) = y; r = g(1)", "r").unwrap_err();
    assert_eq!(e.to_string(), "g(): too few arguments");
}

fn syntax(defs: &str) -> (usize, usize, String) {
    let mut p = Program::new();
    match p.load_str(defs, "t.cal").unwrap_err().kind() {
        ErrorKind::Syntax {
            line,
            column,
            message,
            ..
        } => (*line, *column, message.clone()),
        k => panic!("not a syntax error: {k:?}"),
    }
}

#[test]
fn syntax_errors_have_line_column_and_expectation() {
    // Columns are where the reference rcalc puts its caret.
    assert_eq!(syntax("$1=a b;a b=3"), (1, 6, "';' expected".into()));
    assert_eq!(syntax("$1=ab;a b=3"), (1, 9, "'=' or ':' expected".into()));
    assert_eq!(syntax("$1=1 +"), (1, 6, "unexpected character".into()));
    assert_eq!(syntax("$1=- -3"), (1, 6, "unexpected character".into()));
    assert_eq!(syntax("$1=1,2"), (1, 5, "';' expected".into()));
    assert_eq!(syntax("$1=(1"), (1, 5, "')' expected".into()));
    assert_eq!(syntax("$1=."), (1, 4, "badly formed number".into()));
    assert_eq!(syntax("$1=1.5e"), (1, 7, "missing exponent".into()));
    assert_eq!(syntax("$1=3x"), (1, 5, "';' expected".into()));
    assert_eq!(
        syntax("f(x)=x; $1=f()"),
        (1, 14, "unexpected character".into())
    );
    assert_eq!(
        syntax("a = 1;\n  b = 2 +\n  * 3;\n"),
        (3, 3, "unexpected character".into())
    );
    assert_eq!(syntax("a = 1\n  b = 2;\n"), (2, 3, "';' expected".into()));
    assert_eq!(syntax("a = {open comment"), (1, 5, "'}' expected".into()));
}

#[test]
fn endless_recursion_is_an_error_in_a_small_stack() {
    // Runs in a thread with a 2 MiB stack, the Rust default for spawned threads (rayon).
    let h = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(|| {
            let e = eval1("f(x) = f(x+1); r = f(1)", "r").unwrap_err();
            assert!(matches!(e.kind(), ErrorKind::Recursion { .. }), "{e}");
            // it names the definition that recurses: test:1:1 is "f(x) = ..."
            assert!(e.to_string().starts_with("test:1:1: f: recursion"), "{e}");
            let e = eval1(
                "x = y; y = z + 1; z = q; q = 2*fx(1); fx(a) = if(a, fx(a+1), 0); r = x",
                "r",
            )
            .unwrap_err();
            assert!(matches!(e.kind(), ErrorKind::Recursion { .. }), "{e}");
            // A legitimately deep recursion still works: 200 levels.
            assert_eq!(
                eval1("cnt(n) = if(n-.5, 1 + cnt(n-1), 0); r = cnt(200)", "r").unwrap(),
                200.0
            );
        })
        .unwrap();
    h.join().unwrap();
}

#[test]
fn deep_nesting_is_refused_not_overflowed() {
    let deep = format!("r = {}1{};", "(".repeat(5000), ")".repeat(5000));
    assert!(Program::new().load_str(&deep, "t").is_err());
    // A long flat sum deepens the tree as much; refused too rather than risking the stack.
    let long = format!("r = 1{};", "+x".repeat(20000));
    assert!(Program::new().load_str(&long, "t").is_err());
    // 500 terms are fine: 500 * 1 = 500.
    let sum = format!("r = 0{}; x = 1;", "+x".repeat(500));
    assert_eq!(v(&sum), 500.0);
}

#[test]
fn contexts_qualify_and_fall_back() {
    let mut p = Program::new();
    p.load_str("g = 1; both = 10;", "global").unwrap();
    p.set_context("file");
    p.load_str("both = 20; local = g + both;", "file.cal")
        .unwrap();
    let mut ev = Evaluator::new(&p);
    assert_eq!(ev.eval_var_named("local").unwrap(), 21.0);
    p.set_context("");
    let mut ev = Evaluator::new(&p);
    assert_eq!(ev.eval_var_named("both").unwrap(), 10.0);
    assert_eq!(ev.eval_var_named("local`file").unwrap(), 21.0);
}

#[test]
fn program_is_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Program>();
}

fn folded(defs: &str) -> Result<f64, crate::ExprError> {
    let mut p = Program::for_rcalc();
    p.set_parse_warnings(crate::Warnings::Count);
    p.load_str(defs, "test")?;
    Evaluator::new(&p).eval_var_named("r")
}

#[test]
fn constant_folding_as_rcalc_record_mode() {
    // rcalc -e 'a:2;$1=a*3;a:5' file prints 6 (the constant is folded where it is used)
    assert_eq!(folded("a:2; r=a*3; a:5").unwrap(), 6.0);
    assert_eq!(folded("f(x):x*2; r=f(3); f(x):x*3").unwrap(), 6.0);
    // x*0 -> 0 and x^0 -> 1 even for a NaN x (rcalc prints 0 and 1)
    assert_eq!(folded("r = x*0; x = sqrt(-1)").unwrap(), 0.0);
    assert_eq!(folded("r = x^0 + 0^x; x = sqrt(-1)").unwrap(), 1.0);
    // e/c becomes e*(1/c): 3*0.1, not 3/10 (rcalc -od prints 0.30000000000000004)
    assert_eq!(folded("r = x/10; x = 3").unwrap(), 3.0 * 0.1);
    let msg = |d: &str| match folded(d).unwrap_err().kind() {
        ErrorKind::Syntax { message, .. } => message.clone(),
        k => format!("{k:?}"),
    };
    assert_eq!(msg("r = 1/0"), "bad constant expression");
    assert_eq!(msg("r = select(5,1)"), "bad constant expression");
    assert_eq!(msg("r = x/0; x = 1"), "divide by zero constant");
    // a constant referring to an undefined variable fails while folding, located where
    // the constant is used (rcalc: "y: undefined variable")
    let e = folded("x:y; r=x; y=3").unwrap_err();
    assert_eq!(msg("x:y; r=x; y=3"), "y: undefined variable", "{e}");
}
