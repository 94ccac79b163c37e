use sagnac_runtime::analysis::*;
fn main() {
    let dir = "/work/shared/reference-data/avar_allan_curves";
    let args: Vec<String> = std::env::args().collect();
    let files: Vec<String> = if args.len() > 1 { args[1..].to_vec() } else {
        let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path().display().to_string()).filter(|p| p.ends_with(".csv")).collect(); v.sort(); v };
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let mut pts = vec![]; let mut iv = vec![];
        for l in text.lines().skip(2) {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            pts.push(FitPoint { tau: c[0], var: c[1], edf: 1.0 / (2.0 * c[3] * c[3]) });
            iv.push((c[2], c[4], c[5]));
        }
        let t0 = std::time::Instant::now();
        let fit = identify(&pts, Kind::Oadev).unwrap();
        let el = t0.elapsed();
        let mut inside = 0; let mut ss = 0.0;
        for (p, (d, lo, hi)) in pts.iter().zip(&iv) {
            let m = fit.avar(p.tau).sqrt();
            if m >= *lo && m <= *hi { inside += 1; }
            ss += (m / d).ln().powi(2);
        }
        let rms = (ss / pts.len() as f64).sqrt();
        let comps: Vec<String> = fit.components().iter().map(|(c, a)| format!("{:?}={:.3e}", c, a.sqrt())).collect();
        println!("{} inside {}/{} rms {:.3} chi2r {:.2} p {:.3} {:?} [{}] {:?}", f.rsplit('/').next().unwrap(), inside, pts.len(), rms, fit.chi2_red, fit.p_value, el, comps.join(" "), fit.poor_fit);
        println!("   status q{:?} n{:?} b{:?} k{:?} r{:?} gm {:?}", fit.q.status, fit.n.status, fit.b.status, fit.k.status, fit.r.status, fit.gm.iter().map(|g| (g.sigma.status, g.tc, g.tc_ci95)).collect::<Vec<_>>());
    }
}
