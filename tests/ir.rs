//! The IR of the bundled example specs, printed in its stable form (SI values with full
//! precision and their source text), pinned by insta snapshots.

use std::path::Path;

fn ir_of(spec: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let path = root.join("spec").join(spec);
    let src = std::fs::read_to_string(&path).unwrap();
    // Name the file relative to the workspace so the snapshot does not depend on the checkout.
    let checked = sagnac_compiler::compile_str(&format!("spec/{spec}"), &src, &root.join("spec"))
        .unwrap_or_else(|d| panic!("{spec} must check:\n{}", d.render_plain()));
    let mut text = checked.ir.to_string();
    // CSV paths are joined to the (absolute) base dir; make them relative for the snapshot.
    text = text.replace(&format!("{}/", root.join("spec").display()), "spec/");
    if !checked.warnings.is_empty() {
        text.push_str("\nwarnings:\n");
        text.push_str(&checked.warnings.render_plain());
    }
    text
}

#[test]
fn vg910q() {
    insta::assert_snapshot!(ir_of("vg910q.yaml"));
}

#[test]
fn minimal() {
    insta::assert_snapshot!(ir_of("minimal.yaml"));
}

#[test]
fn full() {
    insta::assert_snapshot!(ir_of("full.yaml"));
}
