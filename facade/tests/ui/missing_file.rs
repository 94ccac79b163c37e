sagnac::gyro!("../../../../facade/tests/ui/specs/no_such_spec.yaml");

fn main() {
    let _ = no_such_spec::Compensator::new(1e-3);
}
