sagnac::gyro!("../../../../facade/tests/ui/specs/unknown_key.yaml");

fn main() {
    let _ = unknown_key::Compensator::new(1e-3);
}
