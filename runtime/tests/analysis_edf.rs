//! EDF implementations cross-checked against each other and against published numbers.

use sagnac_runtime::analysis::{Kind, edf, edf_greenhall, edf_table5_oadev, edf_totdev};

/// Relative std of the deviation for ν degrees of freedom, in %.
fn rel_std_pct(nu: f64) -> f64 {
    100.0 / (2.0 * nu).sqrt()
}

#[test]
fn greenhall_matches_reference_table() {
    // math-reference §2.4, Monte-Carlo table, columns "Greenhall non-ov." and "Greenhall ov."
    // (N = 4096 rate samples → 4097 phase points), printed to 3 significant digits: allow
    // half a unit in the last printed digit plus 0.5 % for the table's own rounding.
    let nx = 4097;
    let rows: [(i32, usize, f64, f64); 10] = [
        (0, 1, 1.25, 1.25),
        (0, 16, 5.40, 3.73),
        (0, 64, 10.88, 7.30),
        (0, 1024, 47.1, 35.4),
        (-1, 4, 2.34, 2.08),
        (-1, 64, 9.46, 8.26),
        (-1, 1024, 42.3, 40.8),
        (-2, 1, 1.27, 1.27),
        (-2, 64, 9.44, 9.30),
        (-2, 1024, 42.5, 47.3),
    ];
    for (alpha, m, non_ov, ov) in rows {
        let a = rel_std_pct(edf_greenhall(alpha, 2, m, m, 1, nx));
        let b = rel_std_pct(edf_greenhall(alpha, 2, m, m, m, nx));
        let tol = |v: f64| 0.005 * v + 0.006;
        assert!(
            (a - non_ov).abs() < tol(non_ov),
            "non-ov α {alpha} m {m}: {a:.3} vs {non_ov}"
        );
        assert!(
            (b - ov).abs() < tol(ov),
            "ov α {alpha} m {m}: {b:.3} vs {ov}"
        );
    }
}

#[test]
fn table5_matches_reference_table() {
    // math-reference §2.4, column "SP1065 simple (ov.)" (N = 4096), same rounding tolerance.
    let nx = 4097;
    let rows: [(i32, usize, f64); 10] = [
        (0, 1, 1.35),
        (0, 16, 3.63),
        (0, 64, 7.29),
        (0, 1024, 35.4),
        (-1, 4, 1.98),
        (-1, 64, 8.09),
        (-1, 1024, 41.8),
        (-2, 1, 1.10),
        (-2, 64, 9.05),
        (-2, 1024, 50.0),
    ];
    for (alpha, m, v) in rows {
        let a = rel_std_pct(edf_table5_oadev(alpha, m, nx));
        assert!(
            (a - v).abs() < 0.005 * v + 0.006,
            "α {alpha} m {m}: {a:.3} vs {v}"
        );
    }
}

#[test]
fn greenhall_variant_b_agrees_with_table5() {
    // For m(d+1) > J_max the unmodified kernel is the F = ∞ limit (paper's variant b). For
    // white rate noise Table 5's form is the exact large-N expansion, so the two agree to
    // O(m/N) (1 % covers m/N ≤ 1e-3). Not for FFM/RWFM: those Table 5 rows are empirical fits
    // (FFM is 6 % above Greenhall at m = 64), so they are only checked against the table above.
    let nx = 1_000_001;
    for alpha in [0] {
        for m in [64usize, 256, 1024] {
            let g = edf_greenhall(alpha, 2, m, m, m, nx);
            let t = edf_table5_oadev(alpha, m, nx);
            assert!(
                (g / t - 1.0).abs() < 0.01,
                "α {alpha} m {m}: Greenhall {g} Table5 {t}"
            );
        }
    }
}

#[test]
fn white_angle_closed_form_and_domain() {
    // Paper, α = 2 unmodified: 1/ν = (a0 − a1/r)/M with a0 = C(8,4)/C(4,2)² = 35/18.
    let nx = 10_001;
    let m = 10;
    let big_m = 1.0 + ((m * (nx - 2 * m - 1)) / m) as f64; // S = m, L = m + 2m
    let r = big_m / m as f64;
    let expect = big_m / (35.0 / 18.0 - 1.0 / r);
    let got = edf_greenhall(2, 2, m, m, m, nx);
    assert!((got / expect - 1.0).abs() < 1e-12, "{got} {expect}");
    // Every estimator returns a positive finite ν for every α and every legal m.
    for kind in [
        Kind::Oadev,
        Kind::Adev,
        Kind::Mdev,
        Kind::Ohdev,
        Kind::Totdev,
    ] {
        for alpha in -4..=2 {
            for m in [1usize, 2, 3, 100, 333] {
                let nu = edf(kind, alpha, m, 1000);
                assert!(nu.is_finite() && nu > 0.0, "{kind:?} α {alpha} m {m}: {nu}");
            }
        }
    }
}

#[test]
fn totdev_table7() {
    // ν = b·N/m − c.
    assert!((edf_totdev(0, 10, 1000) - 150.0).abs() < 1e-12);
    assert!((edf_totdev(-1, 10, 1000) - (117.0 - 0.22)).abs() < 1e-12);
    assert!((edf_totdev(-2, 10, 1000) - (93.0 - 0.36)).abs() < 1e-12);
}

#[test]
fn strided_greenhall_matches_reference() {
    // math-reference §2.3: N = 1e5+1 phase points, stride m/8 vs fully overlapping,
    // (α, m, ν strided, ν full) as printed (integers). Checked: the retained fraction
    // ν_strided/ν_full within 0.5 % (+ the printed rounding), and ν_full within 0.5 % + 0.5.
    // Exception: the printed full ν = 2306 for white rate at m = 64 disagrees with the exact
    // SP 1065 white-FM closed form (2341, which this implementation reproduces to 0.1 %); that
    // row's full value is checked against the closed form instead.
    let nx = 100_001;
    let rows: [(i32, usize, f64, f64); 6] = [
        (0, 64, 2272.0, 2306.0),
        (-1, 64, 1831.0, 1831.0),
        (-2, 64, 1447.0, 1447.0),
        (0, 1024, 142.0, 144.0),
        (-1, 1024, 113.0, 113.0),
        (-2, 1024, 89.0, 89.0),
    ];
    for (alpha, m, strided, full) in rows {
        let s = edf_greenhall(alpha, 2, m, m, 8, nx);
        let f = edf_greenhall(alpha, 2, m, m, m, nx);
        let want = strided / full;
        let tol = 0.005 + 0.5 / strided + 0.5 / full;
        assert!(
            (s / f - want).abs() < tol,
            "α {alpha} m {m}: ratio {} vs {want}",
            s / f
        );
        let full_ref = if (alpha, m) == (0, 64) {
            edf_table5_oadev(0, m, nx)
        } else {
            full
        };
        assert!(
            (f - full_ref).abs() < 0.005 * full_ref + 0.5,
            "α {alpha} m {m}: {f} vs {full_ref}"
        );
    }
}
