//! (5) OADEV at octave τ on a .npy file: sagnac's timings and values as JSON, for
//! bench/allantools/compare.py to set against allantools on the same file.

use std::fmt::Write as _;
use std::io::BufReader;

use sagnac_runtime::analysis::{
    AllanOptions, Kind, TauSet, Theta, allan, ci_factors, deviations, deviations_strided, edf,
    edf_strided, lag1_alpha, resolve_taus,
};

use crate::timing::{median_s, median_wall_s};

const STRIDE_PER_TAU: usize = 8;

fn read_npy(path: &str) -> Result<Vec<f64>, String> {
    let f = std::fs::File::open(path).map_err(|e| format!("{path}: {e}"))?;
    let npy = npyz::NpyFile::new(BufReader::with_capacity(1 << 20, f))
        .map_err(|e| format!("{path}: {e}"))?;
    npy.into_vec::<f64>().map_err(|e| format!("{path}: {e}"))
}

/// `oadev FILE.npy DT OUT.json`.
pub fn run(args: &[String]) -> Result<(), String> {
    let [file, dt, out] = args else {
        return Err("usage: sagnac-bench oadev FILE.npy DT OUT.json".into());
    };
    let dt: f64 = dt.parse().map_err(|e| format!("DT: {e}"))?;
    let y = read_npy(file)?;
    let n = y.len();
    let err = |e: sagnac_runtime::analysis::AnalysisError| e.to_string();
    let ms = resolve_taus(&TauSet::Octave, n, dt, Kind::Oadev).map_err(err)?;

    let t_theta = median_s(|| {
        std::hint::black_box(Theta::from_rate(&y, dt).unwrap());
    });
    let timed = |threads: usize| {
        median_s(|| {
            let th = Theta::from_rate(&y, dt).unwrap();
            std::hint::black_box(deviations(&th, Kind::Oadev, &ms, threads).unwrap());
        })
    };
    // CPU time of this thread (1 thread); the 2-thread and CI runs are wall time.
    let t1 = timed(1);
    let t1_wall = median_wall_s(|| {
        let th = Theta::from_rate(&y, dt).unwrap();
        std::hint::black_box(deviations(&th, Kind::Oadev, &ms, 1).unwrap());
    });
    let t2 = median_wall_s(|| {
        let th = Theta::from_rate(&y, dt).unwrap();
        std::hint::black_box(deviations(&th, Kind::Oadev, &ms, 2).unwrap());
    });
    let opts = AllanOptions {
        threads: 2,
        ..AllanOptions::default()
    };
    let t_allan = median_wall_s(|| {
        let th = Theta::from_rate(&y, dt).unwrap();
        std::hint::black_box(allan(&th, &opts).unwrap());
    });
    let t_strided = median_wall_s(|| {
        let th = Theta::from_rate(&y, dt).unwrap();
        std::hint::black_box(deviations_strided(&th, Kind::Oadev, &ms, 2, STRIDE_PER_TAU).unwrap());
    });

    let theta = Theta::from_rate(&y, dt).map_err(err)?;
    let full = deviations(&theta, Kind::Oadev, &ms, 2).map_err(err)?;
    let strided = deviations_strided(&theta, Kind::Oadev, &ms, 2, STRIDE_PER_TAU).map_err(err)?;
    // CI width (1σ, relative to the deviation) with the identified noise type at each τ.
    let p = 1.0 - sagnac_runtime::analysis::ONE_SIGMA;
    let mut last_alpha = 0;
    let mut rows = String::new();
    for (i, (f, s)) in full.iter().zip(&strided).enumerate() {
        let alpha = lag1_alpha(&theta, f.m).unwrap_or(last_alpha);
        last_alpha = alpha;
        let w = |nu: f64| {
            let (lo, hi) = ci_factors(nu, p);
            hi - lo
        };
        let nu_f = edf(Kind::Oadev, alpha, f.m, n);
        let nu_s = edf_strided(Kind::Oadev, alpha, f.m, n, STRIDE_PER_TAU);
        let sep = if i == 0 { "" } else { "," };
        write!(
            rows,
            "{sep}\n  {{\"m\": {}, \"tau\": {:e}, \"dev\": {:e}, \"dev_strided\": {:e}, \"ci_width\": {:e}, \"ci_width_strided\": {:e}}}",
            f.m,
            f.tau,
            f.var.max(0.0).sqrt(),
            s.var.max(0.0).sqrt(),
            w(nu_f),
            w(nu_s)
        )
        .unwrap();
    }
    let json = format!(
        "{{\"n\": {n}, \"taus\": {}, \"theta_cpu_s\": {t_theta:e}, \"oadev_1thread_cpu_s\": {t1:e}, \"oadev_1thread_wall_s\": {t1_wall:e}, \
         \"oadev_2threads_wall_s\": {t2:e}, \"allan_with_ci_2threads_wall_s\": {t_allan:e}, \
         \"strided_2threads_wall_s\": {t_strided:e}, \"stride_per_tau\": {STRIDE_PER_TAU}, \
         \"points\": [{rows}\n]}}\n",
        ms.len()
    );
    std::fs::write(out, json).map_err(|e| format!("{out}: {e}"))
}
