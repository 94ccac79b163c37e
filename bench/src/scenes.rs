//! The generated simulators (see build.rs) and the tables that list them.
#![allow(clippy::all, dead_code, unused_imports, unused_variables)]

/// One example scene: the spec's model and the planner's pruned model, both generated.
pub struct SceneBench {
    pub spec: &'static str,
    pub scene: &'static str,
    /// Writes `u` of the first samples of a run with `seed`.
    pub generated: fn(u64, &mut [f64]),
    pub pruned: fn(u64, &mut [f64]),
}

/// A 1 kHz static scene of spec/vg910q.yaml for the scaling table.
pub struct ScaleBench {
    pub label: &'static str,
    pub hours: f64,
    /// Streams `u` of `n` samples of a run with `seed` to the sink, in chunks.
    pub generated: fn(u64, u64, &mut dyn FnMut(&[f64])),
    pub pruned: fn(u64, u64, &mut dyn FnMut(&[f64])),
}

include!(concat!(env!("OUT_DIR"), "/registry.rs"));
