//! Firmware example: the VG910Q compensator generated in f32, in a `#![no_std]` crate.
//!
//! `cargo tree -p sagnac-example-nostd -e normal,no-proc-macro` lists only this crate,
//! `sagnac`, `sagnac-runtime` and `libm` (checked by `tests/nostd.rs`).
#![no_std]
#![deny(warnings)]

sagnac::gyro!("../../spec/vg910q.yaml", float = f32);

/// What a firmware loop would call per sample: output voltage and measured temperature in,
/// rate (rad/s) out, or `None` when the sample is not to be trusted (saturated input, or the
/// scale-factor guard tripped). Out-of-range temperatures are clamped and still returned.
pub fn rate_or_none(comp: &mut vg910q::Compensator, u_v: f32, temp_k: f32) -> Option<f32> {
    let est = comp.compensate(u_v, temp_k);
    let untrusted =
        est.flags.contains(vg910q::Flags::SATURATED) || est.flags.contains(vg910q::Flags::SF_GUARD);
    (!untrusted).then_some(est.rate_rad_s)
}
