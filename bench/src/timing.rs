//! Medians of CPU and wall-clock time, and the machine line every table states.
//!
//! Single-thread kernels are timed in the calling thread's CPU time (Linux
//! `/proc/thread-self/schedstat`, ns): on a shared, overloaded machine wall time mostly
//! measures the other processes, CPU time what the code costs (cache and memory-bandwidth
//! contention still show). Multi-threaded runs use wall time.

use std::time::Instant;

/// Runs per timing; the report shows the median.
pub const REPS: usize = 5;

/// CPU time of the calling thread, s; falls back to wall time where schedstat is missing.
pub fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn clock() -> f64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    thread_cpu_s().unwrap_or_else(|| START.get_or_init(Instant::now).elapsed().as_secs_f64())
}

/// Median CPU time of `REPS` runs of `f` in this thread, s (one untimed warm-up run first, so
/// page faults and lazy initialisation are not measured).
pub fn median_s(mut f: impl FnMut()) -> f64 {
    f();
    let mut t: Vec<f64> = (0..REPS)
        .map(|_| {
            let s = clock();
            f();
            clock() - s
        })
        .collect();
    median(&mut t)
}

/// Median wall time of `REPS` runs of `f`, s (after one warm-up run).
pub fn median_wall_s(mut f: impl FnMut()) -> f64 {
    f();
    let mut t: Vec<f64> = (0..REPS)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    median(&mut t)
}

pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// CPU model, core count and load average.
pub fn machine_line() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default();
    format!("{cpu}, {cores} cores; load average {load} when the table was measured")
}

pub fn machine() -> Result<(), String> {
    println!("{}", machine_line());
    Ok(())
}

/// Three significant digits.
pub fn g3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if (-3..4).contains(&e) {
        let d = (2 - e).max(0) as usize;
        format!("{x:.d$}")
    } else {
        format!("{x:.2e}")
    }
}
