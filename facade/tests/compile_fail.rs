//! `gyro!` on a bad spec: one `compile_error!` with `file:line:col` and the spec's source line,
//! spanned on the path literal, and nothing else (the stub module absorbs the uses).
//!
//! The cases are built by trybuild in `target/tests/trybuild/sagnac/`, which is the
//! `CARGO_MANIFEST_DIR` the macro sees, so their spec paths climb back to the workspace from
//! there; with a custom `CARGO_TARGET_DIR` elsewhere the paths do not resolve and the test is
//! skipped with a note (CI uses the default target folder).

#[test]
fn bad_specs_give_one_clear_error() {
    let target = std::env::var_os("CARGO_TARGET_DIR");
    let default = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target");
    if let Some(t) = target
        && std::path::Path::new(&t).canonicalize().ok() != default.canonicalize().ok()
    {
        eprintln!("note: CARGO_TARGET_DIR is not <workspace>/target; compile-fail cases skipped");
        return;
    }
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
