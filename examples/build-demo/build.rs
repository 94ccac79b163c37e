fn main() {
    sagnac_build::Builder::new()
        .spec("../../spec/vg910q.yaml")
        .compile_or_exit();
}
