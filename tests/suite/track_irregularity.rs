//! Irregularity spectra and realisations against independent references: PSD values typed
//! from the formulas of REFERENCE.md §7, band variances from closed-form integrals, Welch
//! estimates of many realisations against the target, reproducibility and independence of the
//! random streams, and the bad-input cases.

use std::f64::consts::TAU;

use railwear::track::psd::DisturbanceLevel;
use railwear::track::{
    irregularity_rng, Channel, IrregularityError, IrregularityGenerator, IrregularityModel,
    IrregularitySpec, PublishedSides, WelchEstimator,
};

// ------------------------------------------------------------ independent references

const OMEGA_C_FRA: f64 = 0.8245;
const FRA4_AV_M2: f64 = 0.5376e-4; // cm² → m²
const FRA4_AA_M2: f64 = 0.3027e-4;
const FRA4_OMEGA_S: f64 = 1.1312;
const GER_OC: f64 = 0.8246;
const GER_OR: f64 = 0.0206;
const GER_OS: f64 = 0.438;
const GER_LOW_AV: f64 = 4.032e-7;
const GER_LOW_AA: f64 = 2.119e-7;
const GER_LOW_AG: f64 = 5.32e-8;
const SNCF_GOOD_A: f64 = 0.509 * 308e-6;
const SNCF_N0: f64 = 0.0489;

/// ∫_a^b dΩ/(Ω² + p²) = (atan(b/p) − atan(a/p))/p.
fn int_inv_sum(p: f64, a: f64, b: f64) -> f64 {
    ((b / p).atan() - (a / p).atan()) / p
}

/// ∫ k A Ωc² / (Ω²(Ω² + Ωc²)) = kA [1/a − 1/b − ∫ 1/(Ω² + Ωc²)], by partial fractions.
fn fra_roll_off_integral(ka: f64, oc: f64, a: f64, b: f64) -> f64 {
    ka * (1.0 / a - 1.0 / b - int_inv_sum(oc, a, b))
}

/// ∫ 4kA Ωc² / ((Ω² + Ωc²)(Ω² + Ωs²)) = 4kA Ωc²/(Ωs² − Ωc²) [∫1/(Ω²+Ωc²) − ∫1/(Ω²+Ωs²)].
fn fra_band_integral(ka: f64, oc: f64, os: f64, a: f64, b: f64) -> f64 {
    4.0 * ka * oc * oc / (os * os - oc * oc) * (int_inv_sum(oc, a, b) - int_inv_sum(os, a, b))
}

/// ∫ A Ωc² / ((Ω² + Ωr²)(Ω² + Ωc²)) = A Ωc²/(Ωc² − Ωr²) [∫1/(Ω²+Ωr²) − ∫1/(Ω²+Ωc²)].
fn german_roll_off_integral(amp: f64, a: f64, b: f64) -> f64 {
    amp * GER_OC * GER_OC / (GER_OC * GER_OC - GER_OR * GER_OR)
        * (int_inv_sum(GER_OR, a, b) - int_inv_sum(GER_OC, a, b))
}

/// ∫ A Ωc² Ω² / Π(Ω² + pᵢ²): with x = Ω², x/Π(x + Pᵢ) = Σ αᵢ/(x + Pᵢ),
/// αᵢ = −Pᵢ / Π_{j≠i}(Pⱼ − Pᵢ), Pᵢ = pᵢ².
fn german_band_integral(amp: f64, a: f64, b: f64) -> f64 {
    let p = [GER_OR, GER_OC, GER_OS];
    let mut sum = 0.0;
    for i in 0..3 {
        let pi2 = p[i] * p[i];
        let denom: f64 = (0..3)
            .filter(|&j| j != i)
            .map(|j| p[j] * p[j] - pi2)
            .product();
        sum += -pi2 / denom * int_inv_sum(p[i], a, b);
    }
    amp * GER_OC * GER_OC * sum
}

/// ∫ S(n) dn, S = A/(1 + n/n₀)³, between the band's cycles/m edges.
fn sncf_integral(a_m3: f64, a: f64, b: f64) -> f64 {
    let (na, nb) = (a / TAU, b / TAU);
    a_m3 * SNCF_N0 / 2.0 * ((1.0 + na / SNCF_N0).powi(-2) - (1.0 + nb / SNCF_N0).powi(-2))
}

/// Target band variance per channel (lateral, vertical, gauge, cross-level), m².
fn reference_variances(name: &str, a: f64, b: f64) -> [f64; 4] {
    match name {
        "fra4" => [
            fra_roll_off_integral(0.25 * FRA4_AA_M2, OMEGA_C_FRA, a, b),
            fra_roll_off_integral(0.25 * FRA4_AV_M2, OMEGA_C_FRA, a, b),
            // Gauge uses A_v by default (REFERENCE.md §7.1).
            fra_band_integral(0.25 * FRA4_AV_M2, OMEGA_C_FRA, FRA4_OMEGA_S, a, b),
            fra_band_integral(0.25 * FRA4_AV_M2, OMEGA_C_FRA, FRA4_OMEGA_S, a, b),
        ],
        "german-low" => [
            german_roll_off_integral(GER_LOW_AA, a, b),
            german_roll_off_integral(GER_LOW_AV, a, b),
            german_band_integral(GER_LOW_AG, a, b),
            // Cross-level as a height difference: (A_v/b²)·(2b)² = 4 A_v.
            german_band_integral(4.0 * GER_LOW_AV, a, b),
        ],
        "sncf-good" => [0.0, sncf_integral(SNCF_GOOD_A, a, b), 0.0, 0.0],
        _ => unreachable!(),
    }
}

fn spec(name: &str) -> IrregularitySpec {
    IrregularitySpec::new(IrregularityModel::from_name(name).unwrap())
}

fn band_edges(spec: &IrregularitySpec) -> (f64, f64) {
    (TAU / spec.wavelength_max_m, TAU / spec.wavelength_min_m)
}

// ------------------------------------------------------------ PSD values

#[test]
fn psd_values_match_the_published_formulas() {
    // Each formula typed again from REFERENCE.md §7 at one frequency; 1e-12 relative is
    // rounding only.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    let w: f64 = 0.5;
    let fra = spec("fra4").channel_psds().unwrap();
    let oc2 = OMEGA_C_FRA * OMEGA_C_FRA;
    assert!(close(
        fra[Channel::Vertical.index()].density(w),
        0.25 * FRA4_AV_M2 * oc2 / (w * w * (w * w + oc2))
    ));
    assert!(close(
        fra[Channel::Crosslevel.index()].density(w),
        4.0 * 0.25 * FRA4_AV_M2 * oc2 / ((w * w + oc2) * (w * w + FRA4_OMEGA_S.powi(2)))
    ));
    let ger = spec("b176-low").channel_psds().unwrap();
    let w = 0.1;
    let d = (w * w + GER_OR * GER_OR) * (w * w + GER_OC * GER_OC);
    assert!(close(
        ger[Channel::Lateral.index()].density(w),
        GER_LOW_AA * GER_OC * GER_OC / d
    ));
    // Cross-level: the published angle PSD (A_v/b²)Ωc²Ω²/(…) with b = 0.75 m, times (2b)².
    let b = 0.75;
    let angle = GER_LOW_AV / (b * b) * GER_OC * GER_OC * w * w / (d * (w * w + GER_OS * GER_OS));
    assert!(close(
        ger[Channel::Crosslevel.index()].density(w),
        angle * 4.0 * b * b
    ));
    // SNCF in cycles/m: G(Ω) = S(Ω/2π)/(2π).
    let sncf = spec("sncf-good").channel_psds().unwrap();
    let n = 0.1;
    assert!(close(
        sncf[Channel::Vertical.index()].density(TAU * n),
        SNCF_GOOD_A / (1.0 + n / SNCF_N0).powi(3) / TAU
    ));
    assert_eq!(sncf[Channel::Lateral.index()].density(0.3), 0.0);
    // Reading the formulas as two-sided doubles G.
    let mut two = spec("fra4");
    two.published_sides = PublishedSides::Two;
    let two = two.channel_psds().unwrap();
    assert!(close(two[1].density(0.5), 2.0 * fra[1].density(0.5)));
}

#[test]
fn band_variance_of_the_library_matches_the_closed_forms() {
    // The library integrates numerically (log-spaced Gauss–Legendre); the reference is the
    // partial-fraction closed form. 1e-9 relative: quadrature error only.
    for name in ["fra4", "german-low", "sncf-good"] {
        let s = spec(name);
        let (a, b) = band_edges(&s);
        let reference = reference_variances(name, a, b);
        for channel in Channel::ALL {
            let v = s.band_variance(channel).unwrap();
            let r = reference[channel.index()];
            assert!(
                (v - r).abs() <= 1e-9 * r.abs().max(1e-30),
                "{name} {channel:?}: {v} vs {r}"
            );
        }
    }
    // Sanity of magnitude: German low vertical in 3–150 m has σ ≈ 3 mm.
    let s = spec("german-low");
    let sigma = s.band_variance(Channel::Vertical).unwrap().sqrt();
    assert!((2.5e-3..3.5e-3).contains(&sigma), "σ = {sigma}");
}

// ------------------------------------------------------------ realisations

/// Mean square about zero (the process has zero mean by construction) of a channel.
fn mean_square(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
}

#[test]
fn realised_variance_equals_the_psd_integral() {
    // 16 realisations of 2 km per model; the realised mean square against the closed-form
    // band integral within 3 % (issue 5). A realisation spans nearly its whole period (8001 of
    // 8100 samples), over which the cosines are orthogonal, so the sample variance is within
    // ~1 % of Σ A_k²/2 already for a single realisation; the 3 % is the bound.
    for name in ["fra4", "german-low", "sncf-good"] {
        let s = spec(name);
        let (a, b) = band_edges(&s);
        let reference = reference_variances(name, a, b);
        let mut generator = IrregularityGenerator::new(&s, 2000.0).unwrap();
        let mut sums = [0.0; 4];
        let runs = 16;
        for r in 0..runs {
            let mut rng = irregularity_rng(11, 3, r);
            let irr = generator.generate(&mut rng);
            for c in Channel::ALL {
                sums[c.index()] += mean_square(irr.channel(c)) / runs as f64;
            }
        }
        for c in Channel::ALL {
            let (v, r) = (sums[c.index()], reference[c.index()]);
            if r == 0.0 {
                assert_eq!(v, 0.0, "{name} {c:?} must be zero");
            } else {
                eprintln!("{name} {c:?}: realised/target variance = {:.4}", v / r);
                assert!((v / r - 1.0).abs() < 0.03, "{name} {c:?}: {v:e} vs {r:e}");
            }
        }
    }
}

#[test]
fn welch_psd_of_many_realisations_matches_the_target_over_the_band() {
    // Segments of 1200 m (bins ΔΩ = 5.2e-3 rad/m, the band edge 2π/150 at bin 8), 48 km of
    // realisation per model (16 × 12 km) → 16 × 19 = 304 half-overlapping segments. Compared
    // per bin, the bins at least three from either band edge: the Hann window smears ±2 bins,
    // so the edge bins see the zero power outside the band (a known bias, not an error).
    // There, Hann's smoothing bias is ≤ 3 (0.6 ΔΩ/Ω)² ≈ 1 % for the steepest (Ω⁻²…Ω⁻⁴)
    // slopes; the statistical scatter of a 304-segment average is ≈ 1/√(304·0.9) ≈ 6 % per
    // bin for a Gaussian process, and the largest of ~370 such deviations would reach ±10 %
    // by chance, so each bin is compared after averaging the ratio estimate/target over 9
    // neighbouring bins (a 9-bin moving average: ≈ 2–3 % scatter, ≥ 3.5σ to the bound); an
    // error in the spectrum's shape or level over the band would not average out. The single
    // bins are held to ±10 % as well: with deterministic amplitudes the scatter is smaller than
    // for a Gaussian process (observed worst 6–8 % with these fixed seeds), so this holds, but
    // with less margin than the averaged check.
    let segment_samples = 4800;
    let runs = 16;
    for name in ["fra4", "german-low", "sncf-good"] {
        let s = spec(name);
        let psds = s.channel_psds().unwrap();
        let (lo, hi) = band_edges(&s);
        let mut generator = IrregularityGenerator::new(&s, 12_000.0).unwrap();
        let mut welch = WelchEstimator::new(segment_samples).unwrap();
        let freqs = welch.frequencies(s.step_m);
        let mut sums = vec![vec![0.0; welch.bins()]; 4];
        let mut count = 0;
        for r in 0..runs {
            let irr = generator.generate(&mut irregularity_rng(5, 1, r));
            for c in Channel::ALL {
                let n = welch
                    .accumulate(irr.channel(c), s.step_m, &mut sums[c.index()])
                    .unwrap();
                if c == Channel::Lateral {
                    count += n;
                }
            }
        }
        let d_omega = freqs[0];
        for c in Channel::ALL {
            let psd = psds[c.index()];
            if !psd.is_defined() {
                assert!(sums[c.index()].iter().all(|&v| v == 0.0));
                continue;
            }
            let ratio: Vec<f64> = freqs
                .iter()
                .zip(&sums[c.index()])
                .map(|(&w, &sum)| sum / count as f64 / psd.density(w))
                .collect();
            let inside: Vec<usize> = (0..freqs.len())
                .filter(|&k| freqs[k] >= lo + 3.0 * d_omega && freqs[k] <= hi - 3.0 * d_omega)
                .collect();
            let mut worst: f64 = 0.0;
            let raw_worst = inside
                .iter()
                .map(|&k| (ratio[k] - 1.0).abs())
                .fold(0.0, f64::max);
            assert!(
                raw_worst < 0.10,
                "{name} {c:?}: single-bin deviation {raw_worst:.3}"
            );
            for &k in &inside[4..inside.len() - 4] {
                let avg = ratio[k - 4..=k + 4].iter().sum::<f64>() / 9.0;
                worst = worst.max((avg - 1.0).abs());
                assert!(
                    (avg - 1.0).abs() < 0.10,
                    "{name} {c:?} at Ω = {:.4}: ratio {avg:.3}",
                    freqs[k]
                );
            }
            eprintln!("{name} {c:?}: worst |ratio − 1| over the band: 9-bin {worst:.3}, single bin {raw_worst:.3}");
            // Outside the band nothing: at 1.5 Ω_u the estimate is below 1e-3 of the formula.
            let k_out = freqs.iter().position(|&w| w > 1.5 * hi).unwrap();
            assert!(
                ratio[k_out] < 1e-3,
                "{name} {c:?} leaks above the band: {}",
                ratio[k_out]
            );
        }
    }
}

/// Pearson correlation of two equally long series.
fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    sxy / (sxx * syy).sqrt()
}

/// (seed, section id, realisation index) of one random stream.
type StreamKey = (u64, u32, u32);

/// Standard deviation of the correlation of two independent realisations. Over a full period
/// ρ = Σ wₖ cos(Δφₖ) / Σ wₖ with wₖ = Aₖ²/2 ∝ G(Ωₖ) and Δφₖ independent uniform phases, so
/// Var ρ = Σ wₖ² / (2 (Σ wₖ)²). The weights are the target PSD at the lines of the period.
fn correlation_sigma(
    psd: &railwear::track::ChannelPsd,
    spec: &IrregularitySpec,
    period_m: f64,
) -> f64 {
    let (lo, hi) = band_edges(spec);
    let d = TAU / period_m;
    let weights: Vec<f64> = (1..)
        .map(|k| k as f64 * d)
        .take_while(|&w| w <= hi)
        .filter(|&w| w >= lo)
        .map(|w| psd.density(w))
        .collect();
    let sum: f64 = weights.iter().sum();
    let sum2: f64 = weights.iter().map(|w| w * w).sum();
    (sum2 / (2.0 * sum * sum)).sqrt()
}

#[test]
fn same_seed_gives_identical_samples_in_any_order() {
    let s = spec("german-high");
    let mut g = IrregularityGenerator::new(&s, 500.0).unwrap();
    let first = g.generate(&mut irregularity_rng(42, 7, 3));
    let _other = g.generate(&mut irregularity_rng(42, 7, 4));
    let again = g.generate(&mut irregularity_rng(42, 7, 3));
    assert_eq!(first, again);
    // A fresh generator (another thread's clone) gives the same bytes.
    let mut fresh = IrregularityGenerator::new(&s, 500.0).unwrap();
    assert_eq!(first, fresh.generate(&mut irregularity_rng(42, 7, 3)));
    assert_eq!(first.len(), 2001);
    assert_eq!(first.s_m(2000), 500.0);
}

#[test]
fn different_seeds_sections_and_realisations_are_uncorrelated() {
    // For each channel, 24 pairs of realisations differing in seed, section id or realisation
    // index: every |ρ| < 4σ_ρ (σ_ρ from the line weights, above; P(|ρ| > 4σ) ≈ 6e-5 per
    // pair), and the mean of ρ over the pairs within 4σ_ρ/√24 of zero — correlated streams
    // would bias it. The realisations span all but 1 % of the period (8001 of 8100 samples).
    let s = spec("fra4");
    let psds = s.channel_psds().unwrap();
    let mut g = IrregularityGenerator::new(&s, 2000.0).unwrap();
    let period = g.period_m();
    let keys: Vec<(StreamKey, StreamKey)> = (0..8)
        .flat_map(|i| {
            [
                ((i, 0, 0), (i + 100, 0, 0)),
                ((9, i as u32, 0), (9, i as u32 + 1, 0)),
                ((9, 2, i as u32), (9, 2, i as u32 + 50)),
            ]
        })
        .collect();
    for c in Channel::ALL {
        let sigma = correlation_sigma(&psds[c.index()], &s, period);
        let mut mean = 0.0;
        for &((s1, sec1, r1), (s2, sec2, r2)) in &keys {
            let a = g.generate(&mut irregularity_rng(s1, sec1, r1));
            let b = g.generate(&mut irregularity_rng(s2, sec2, r2));
            let rho = correlation(a.channel(c), b.channel(c));
            assert!(
                rho.abs() < 4.0 * sigma,
                "{c:?}: ρ = {rho:.3}, bound {:.3}",
                4.0 * sigma
            );
            mean += rho / keys.len() as f64;
        }
        assert!(
            mean.abs() < 4.0 * sigma / (keys.len() as f64).sqrt(),
            "{c:?}: mean ρ {mean}"
        );
    }
    // The channels of one realisation are independent of each other too.
    let irr = g.generate(&mut irregularity_rng(1, 1, 1));
    for (c1, c2) in [
        (Channel::Lateral, Channel::Vertical),
        (Channel::Lateral, Channel::Gauge),
        (Channel::Vertical, Channel::Crosslevel),
        (Channel::Gauge, Channel::Crosslevel),
    ] {
        let bound = 4.0
            * correlation_sigma(&psds[c1.index()], &s, period).max(correlation_sigma(
                &psds[c2.index()],
                &s,
                period,
            ));
        let rho = correlation(irr.channel(c1), irr.channel(c2));
        assert!(rho.abs() < bound, "{c1:?}/{c2:?}: ρ = {rho}");
    }
}

#[test]
fn rails_are_derived_from_alignment_gauge_profile_and_crosslevel() {
    // y_L − y_R = g and (y_L + y_R)/2 = a; z_L − z_R = c and (z_L + z_R)/2 = v; so the left
    // rail's lateral variance is var(a) + var(g)/4 for the independent channels (checked to
    // 3 %, the variance tolerance above).
    let s = spec("german-low");
    let mut g = IrregularityGenerator::new(&s, 2000.0).unwrap();
    let irr = g.generate(&mut irregularity_rng(3, 0, 0));
    let mut left = Vec::with_capacity(irr.len());
    for i in 0..irr.len() {
        let r = irr.rails_at(i);
        assert!((r.left_lateral_m - r.right_lateral_m - irr.gauge_m[i]).abs() < 1e-15);
        assert!((0.5 * (r.left_vertical_m + r.right_vertical_m) - irr.vertical_m[i]).abs() < 1e-15);
        assert!((r.left_vertical_m - r.right_vertical_m - irr.crosslevel_m[i]).abs() < 1e-15);
        left.push(r.left_lateral_m);
    }
    let expected =
        s.band_variance(Channel::Lateral).unwrap() + s.band_variance(Channel::Gauge).unwrap() / 4.0;
    assert!((mean_square(&left) / expected - 1.0).abs() < 0.03);
    // Interpolation at a sample is the sample; half-way it is the mean of the neighbours.
    let mid = irr.at(0.125).unwrap();
    assert!((mid[0] - 0.5 * (irr.lateral_m[0] + irr.lateral_m[1])).abs() < 1e-15);
    assert_eq!(irr.at(0.25).unwrap()[1], irr.vertical_m[1]);
}

#[test]
fn two_sided_reading_doubles_the_variance() {
    let mut s = spec("german-low");
    let one = IrregularityGenerator::new(&s, 1000.0)
        .unwrap()
        .line_variance(Channel::Vertical);
    s.published_sides = PublishedSides::Two;
    let two = IrregularityGenerator::new(&s, 1000.0)
        .unwrap()
        .line_variance(Channel::Vertical);
    assert!((two / one - 2.0).abs() < 1e-12);
}

#[test]
fn short_sections_still_carry_the_long_wavelengths() {
    // A 50 m section: the period is stretched to 4 λ_max = 600 m, so the lines still carry
    // the full band variance (to quadrature precision, 1e-9).
    let s = spec("fra4");
    let g = IrregularityGenerator::new(&s, 50.0).unwrap();
    assert!(g.period_m() >= 600.0);
    assert_eq!(g.samples(), 201);
    for c in Channel::ALL {
        let v = s.band_variance(c).unwrap();
        assert!((g.line_variance(c) / v - 1.0).abs() < 1e-9);
    }
}

// ------------------------------------------------------------ bad input

#[test]
fn unknown_model_names_are_rejected_with_the_known_list() {
    for name in ["fra7", "fra0", "german", "b176-medium", "", "sncf"] {
        let e = IrregularityModel::from_name(name).unwrap_err();
        assert!(matches!(e, IrregularityError::UnknownModel { .. }));
        assert!(e.to_string().contains("fra4") && e.to_string().contains("b176-low"));
    }
    assert_eq!(
        IrregularityModel::from_name("B176-Low").unwrap(),
        IrregularityModel::german(DisturbanceLevel::Low)
    );
}

#[test]
fn empty_or_unresolved_bands_and_bad_steps_are_rejected() {
    let mut s = spec("fra4");
    s.wavelength_min_m = 150.0;
    s.wavelength_max_m = 3.0;
    assert!(matches!(
        IrregularityGenerator::new(&s, 100.0).unwrap_err(),
        IrregularityError::EmptyBand { min_m, max_m } if min_m == 150.0 && max_m == 3.0
    ));
    s.wavelength_max_m = 150.0;
    s.wavelength_min_m = 0.4;
    assert!(matches!(
        IrregularityGenerator::new(&s, 100.0).unwrap_err(),
        IrregularityError::BandAboveNyquist { .. }
    ));
    s.wavelength_min_m = 3.0;
    s.step_m = -0.25;
    assert!(matches!(
        IrregularityGenerator::new(&s, 100.0).unwrap_err(),
        IrregularityError::NonPositive { key: "step_m", .. }
    ));
    s.step_m = 0.25;
    assert!(matches!(
        IrregularityGenerator::new(&s, -1.0).unwrap_err(),
        IrregularityError::NonPositive {
            key: "length_m",
            ..
        }
    ));
    assert!(matches!(
        IrregularityGenerator::new(&s, 1e9).unwrap_err(),
        IrregularityError::TooManySamples { .. }
    ));
}

#[test]
fn model_files_are_closed_and_checked() {
    let ok: IrregularitySpec =
        toml::from_str("wavelength_max_m = 70.0\n[spectrum]\nmodel = \"b176\"\nlevel = \"high\"\n")
            .unwrap();
    assert_eq!(
        ok.spectrum,
        IrregularityModel::german(DisturbanceLevel::High)
    );
    assert_eq!(ok.wavelength_min_m, 3.0);
    // Overriding an UNCONFIRMED FRA parameter.
    let fra: IrregularitySpec =
        toml::from_str("[spectrum]\nmodel = \"fra\"\nclass = 4\na_g_cm2_rad_per_m = 0.3027\n")
            .unwrap();
    let g = fra.channel_psds().unwrap()[Channel::Gauge.index()].density(0.5);
    let expected = 4.0 * 0.25 * FRA4_AA_M2 * OMEGA_C_FRA.powi(2)
        / ((0.25 + OMEGA_C_FRA.powi(2)) * (0.25 + FRA4_OMEGA_S.powi(2)));
    assert!((g / expected - 1.0).abs() < 1e-12);
    for (text, word) in [
        ("[spectrum]\nmodel = \"ore\"\n", "ore"),
        ("[spectrum]\nmodel = \"fra\"\nclass = 4\nav = 1.0\n", "av"),
        (
            "step = 0.5\n[spectrum]\nmodel = \"sncf\"\nquality = \"good\"\n",
            "step",
        ),
    ] {
        let e = toml::from_str::<IrregularitySpec>(text)
            .unwrap_err()
            .to_string();
        assert!(e.contains(word), "'{word}' not in {e}");
    }
    let bad: IrregularitySpec = toml::from_str("[spectrum]\nmodel = \"fra\"\nclass = 9\n").unwrap();
    assert_eq!(
        bad.channel_psds().unwrap_err(),
        IrregularityError::UnknownFraClass { class: 9 }
    );
}
