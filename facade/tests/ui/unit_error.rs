sagnac::gyro!("../../../../facade/tests/ui/specs/unit_error.yaml", name = bad_unit);

fn main() {
    // The stub module keeps this line from adding a second error.
    let mut sim = bad_unit::Simulator::new(1, 1e-3);
    let _ = sim.step(0.0, 298.15);
}
