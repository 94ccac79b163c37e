//! Simulates the gyro at rest and compensates its output with the matching compensator.

use dsp_1750::{Compensator, GYRO, Simulator};

fn main() {
    let mut sim = Simulator::new(42, 1e-3);
    let mut comp = Compensator::new(1e-3);
    let n = 100_000;
    let mut sum = 0.0;
    for _ in 0..n {
        let out = sim.step(0.0, 298.15);
        let (u_v, temp_k) = (out.u_v, out.temp_gyro_k);
        sum += comp.compensate(u_v, temp_k).rate_rad_s;
    }
    let mean_dph = sum / n as f64 * 180.0 / core::f64::consts::PI * 3600.0;
    println!("{GYRO}: mean compensated rate over {n} samples: {mean_dph:.3} deg/h");
}
