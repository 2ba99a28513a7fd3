//! Fuzz the round trip of identifiers and strings that need quotes: scene text with names
//! made of any characters (spaces, `#`, `!`, both quote kinds) -> oconv's scene writer ->
//! the scene reader again must give the same modifiers, names and string arguments (the
//! path by which "porsche #1" once lost its "#1"); nothing may panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    // a tab in an identifier is refused by the reader (as readobj), a NUL ends a C string
    let words: Vec<&str> = text.split('\u{0}').take(4).collect();
    if words.iter().any(|w| w.contains('\t')) {
        return;
    }
    let w = |i: usize| words.get(i).copied().unwrap_or("x");
    let q = rad_parse::quote::scene_word;
    let scene = format!(
        "void plastic {m}\n0\n0\n5 .5 .5 .5 0 0\n{m} sphere {n}\n0\n0\n4 0 0 0 1\n\
         void brightfunc {b}\n3 {s} . -s\n0\n0\n{m} alias {a} {m}\n",
        m = q(w(0)),
        n = q(w(1)),
        b = q(w(2)),
        s = q(w(3)),
        a = q(w(1)),
    );
    let Ok(first) = rtrace_rs::scene_input::parse_str(&scene, "fuzz") else {
        return;
    };
    assert_eq!(first[0].name, w(0));
    assert_eq!(first[1].name, w(1));
    assert_eq!(first[2].sargs[0], w(3));
    let mut out = Vec::new();
    rtrace_rs::oconv::write_primitives(&mut out, &first).unwrap();
    let again = rtrace_rs::scene_input::parse_str(&String::from_utf8_lossy(&out), "again")
        .expect("what oconv writes reads back");
    assert_eq!(first.len(), again.len());
    for (a, b) in first.iter().zip(&again) {
        assert_eq!(
            (&a.modifier, &a.kind, &a.name, &a.sargs),
            (&b.modifier, &b.kind, &b.name, &b.sargs)
        );
    }
});
