//! Each error class of the checker produces its message at the right span.

use std::path::Path;

use crate::diag::Diagnostics;
use crate::ir::Ir;

fn spec_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../spec"))
}

fn run(src: &str) -> (Option<Ir>, Diagnostics) {
    super::check("t.yaml", src, spec_dir())
}

#[test]
fn vg910q_checks_clean() {
    let src = std::fs::read_to_string(spec_dir().join("vg910q.yaml")).unwrap();
    let (ir, d) = run(&src);
    eprintln!("{}", d.render_plain());
    let ir = ir.expect("vg910q must check");
    eprintln!("{ir}");
    assert!(d.is_empty());
}
