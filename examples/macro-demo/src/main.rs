//! Simulates the VG910Q at rest for 100 s at 1 kHz (ambient 25 °C), compensates the output with
//! the compensator generated from the same spec, and prints the residual rate error.

fog::gyro!("../../spec/vg910q.yaml");

fn main() {
    let dt = 1e-3;
    let n = 100_000;
    let ambient_k = 298.15;
    let mut sim = vg910q::Simulator::new(42, dt);
    let mut comp = vg910q::Compensator::new(dt);
    let mut sum = 0.0;
    for _ in 0..n {
        let out = sim.step(0.0, ambient_k);
        let est = comp.compensate(out.u_v, out.temp_gyro_k);
        sum += est.rate_rad_s;
    }
    let mean_dph = sum / n as f64 * 180.0 / core::f64::consts::PI * 3600.0;
    println!(
        "VG910Q at rest, 100 s: mean compensated rate {mean_dph:.3} deg/h (turn-on bias draw included)"
    );
}
