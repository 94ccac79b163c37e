//! Generates the VG910Q module through the build.rs API, so `three_ways` can compare it with
//! the macro's and the committed generated/ crate's.
fn main() {
    sagnac_build::Builder::new()
        .spec("../spec/vg910q.yaml")
        .module_name("vg910q_build")
        .runtime_path("::sagnac_runtime")
        .compile_or_exit();
}
