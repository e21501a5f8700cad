//! Measured irregularity files (CSV) and the Welch estimator: white noise and a sinusoid as
//! independent references for the PSD scaling, a file round trip, and each bad-file error.

use std::f64::consts::{PI, TAU};
use std::path::Path;

use railwear::track::measured::CSV_HEADER;
use railwear::track::{
    irregularity_rng, parse_irregularity_csv, welch_psd, write_irregularity_csv, Channel,
    IrregularityGenerator, IrregularityModel, IrregularitySpec, MeasuredFileError, WelchError,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn welch_of_white_noise_is_flat_at_sigma2_step_over_pi() {
    // Uniform noise on [−√3, √3]σ has variance σ²; sampled at Δs its one-sided PSD in rad/m is
    // σ²Δs/π, flat on (0, π/Δs). 2¹⁸ samples in 1024-sample segments: 511 segments, mean of the
    // bins to 0.5 % (scatter 1/√(511·512·0.9) ≈ 0.07 %, tolerance ~7σ), single bins to 25 %
    // (scatter ≈ 1/√(511·0.9) ≈ 4.7 %: ~5σ).
    let sigma = 2e-3;
    let step = 0.5;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let half_width = 3.0_f64.sqrt() * sigma;
    let x: Vec<f64> = (0..1 << 18)
        .map(|_| rng.random_range(-half_width..half_width))
        .collect();
    let est = welch_psd(&x, step, 1024).unwrap();
    let expected = sigma * sigma * step / PI;
    // Bins 1 … M/2 − 1 (the Nyquist bin is one-sided by construction and skipped).
    let inner = &est.density[..est.density.len() - 1];
    let mean = inner.iter().sum::<f64>() / inner.len() as f64;
    assert!(
        (mean / expected - 1.0).abs() < 0.005,
        "mean {mean:e} vs {expected:e}"
    );
    assert!(inner.iter().all(|d| (d / expected - 1.0).abs() < 0.25));
    assert_eq!(est.segments, 511);
    assert!((est.omega_rad_per_m[0] - TAU / (1024.0 * step)).abs() < 1e-15);
}

#[test]
fn welch_of_a_sinusoid_integrates_to_its_mean_square() {
    // a·cos(Ω₀s + φ) has mean square a²/2; Σ G ΔΩ over the bins recovers it (Parseval with
    // the window power U). Off-bin frequency on purpose; 1 % (Hann scalloping does not change
    // the integral, only the peak).
    let (a, step, omega0) = (3e-3, 0.25, 0.7345);
    let x: Vec<f64> = (0..1 << 16)
        .map(|n| a * (omega0 * n as f64 * step + 0.3).cos())
        .collect();
    let est = welch_psd(&x, step, 4096).unwrap();
    let d_omega = est.omega_rad_per_m[0];
    let total: f64 = est.density.iter().sum::<f64>() * d_omega;
    assert!((total / (a * a / 2.0) - 1.0).abs() < 0.01, "{total:e}");
    let peak = est
        .density
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(y.1))
        .unwrap()
        .0;
    assert!((est.omega_rad_per_m[peak] - omega0).abs() <= d_omega);
}

#[test]
fn welch_rejects_short_signals_and_segments() {
    assert!(matches!(
        welch_psd(&[0.0; 100], 0.25, 8),
        Err(WelchError::SegmentTooShort { .. })
    ));
    assert!(matches!(
        welch_psd(&[0.0; 100], 0.25, 128),
        Err(WelchError::SignalTooShort { .. })
    ));
    assert!(matches!(
        welch_psd(&[0.0; 100], 0.0, 64),
        Err(WelchError::BadStep { .. })
    ));
}

#[test]
fn a_written_realisation_reads_back_to_1e_9_m() {
    // Six decimals in mm: 1 nm resolution, so round-trip errors ≤ 0.5e-9 m.
    let spec = IrregularitySpec::new(IrregularityModel::from_name("fra5").unwrap());
    let mut g = IrregularityGenerator::new(&spec, 300.0).unwrap();
    let irr = g.generate(&mut irregularity_rng(1, 2, 3));
    let mut bytes = Vec::new();
    write_irregularity_csv(&mut bytes, &irr).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    assert!(text.starts_with(CSV_HEADER));
    let back = parse_irregularity_csv(&text, Path::new("mem.csv")).unwrap();
    assert_eq!(back.len(), irr.len());
    assert!((back.step_m - 0.25).abs() < 1e-12 && back.start_s_m == 0.0);
    for c in Channel::ALL {
        for (a, b) in irr.channel(c).iter().zip(back.channel(c)) {
            assert!((a - b).abs() <= 0.5e-9 + 1e-15);
        }
    }
}

#[test]
fn measured_file_is_read_in_mm_with_comments() {
    let text = format!("# recording car run 12\n{CSV_HEADER}\n10.0, 1.0, -2.0, 0.5, 3.0\n\n10.5,0,0,0,0\n11.0,1,1,1,1\n");
    let irr = parse_irregularity_csv(&text, Path::new("run12.csv")).unwrap();
    assert_eq!(irr.len(), 3);
    assert_eq!(irr.start_s_m, 10.0);
    assert!((irr.step_m - 0.5).abs() < 1e-15);
    assert_eq!(irr.vertical_m[0], -2e-3);
    assert_eq!(irr.crosslevel_m[0], 3e-3);
}

fn parse_err(body: &str) -> MeasuredFileError {
    parse_irregularity_csv(body, Path::new("bad.csv")).unwrap_err()
}

#[test]
fn bad_measured_files_name_file_line_column_and_value() {
    let e = parse_err("s,lat,vert,gauge,cross\n0,0,0,0,0\n");
    assert!(matches!(e, MeasuredFileError::Header { line: 1, .. }));
    assert!(e.to_string().starts_with("bad.csv:1:"));

    let e = parse_err(&format!("{CSV_HEADER}\n0,0,0,0,0\n0.25,0,abc,0,0\n"));
    assert!(
        matches!(&e, MeasuredFileError::Value { line: 3, column: "vertical_mm", value, .. } if value == "abc")
    );
    let message = e.to_string();
    assert!(
        message.contains("bad.csv:3") && message.contains("vertical_mm") && message.contains("abc")
    );

    let e = parse_err(&format!("{CSV_HEADER}\n0,0,0,0,0\n0.25,0,0,0\n"));
    assert!(matches!(
        e,
        MeasuredFileError::FieldCount {
            line: 3,
            found: 4,
            ..
        }
    ));

    let e = parse_err(&format!(
        "{CSV_HEADER}\n0,0,0,0,0\n0.25,0,0,0,0\n0.6,0,0,0,0\n"
    ));
    assert!(matches!(
        e,
        MeasuredFileError::NonUniformStep { line: 4, .. }
    ));
    let e = parse_err(&format!("{CSV_HEADER}\n1,0,0,0,0\n0.5,0,0,0,0\n"));
    assert!(matches!(
        e,
        MeasuredFileError::NonUniformStep { line: 3, .. }
    ));

    let e = parse_err(&format!("{CSV_HEADER}\n0,0,0,0,0\n"));
    assert!(matches!(e, MeasuredFileError::TooFewRows { rows: 1, .. }));
    let e = parse_err(&format!("{CSV_HEADER}\n0,0,inf,0,0\n"));
    assert!(matches!(
        e,
        MeasuredFileError::Value {
            column: "vertical_mm",
            ..
        }
    ));
}
