//! FASTSIM's speed-up (issue 18 item 3) leaves its results as they were: the outputs of
//! [`fastsim`] on patches from pure longitudinal creepage to full sliding, elongated both
//! ways, with both traction bounds and with strip counts that leave partial groups of the
//! vectorised march, and those of [`fastrip`] (which shares FASTSIM's scalar march), against
//! the same outputs recorded before the change.
//!
//! The expected values are the pre-optimisation FASTSIM and FaStrip outputs of commit
//! 15a3b7b, printed with `{:e}` (shortest round trip: every bit). They are a regression
//! guard for the speed change, not a physics reference; the physics references are the
//! Kalker and Carter tests in `contact_tangential`.

use railwear::contact::{
    fastrip, fastsim, Creepage, FastripOptions, FastsimOptions, LocalSolution, Material,
    PatchElement, PatchProblem, SlipState, TangentialForces, TractionBound,
};

/// Agreement asked of every digest entry, relative to its scale ([`check`]).
const RELATIVE_TOLERANCE: f64 = 1e-12;

/// Per-element fields summed by [`digest`]: x, pressure, τx, τy, slip velocity x and y,
/// power density, and 1 for a slipping element.
const FIELDS: usize = 8;

/// Entries of a digest: the five global results, the fields' plain sums over the elements,
/// and their sums weighted by element index + 1 (which would notice elements swapped).
const DIGEST: usize = 5 + 2 * FIELDS;

fn problem(a: f64, b: f64, creepage: Creepage, friction: f64) -> PatchProblem {
    PatchProblem {
        a,
        b,
        normal_force: 10_000.0,
        creepage,
        friction,
        material: Material::default(),
        rolling_speed: 20.0,
    }
}

fn creep(longitudinal: f64, lateral: f64, spin: f64) -> Creepage {
    Creepage {
        longitudinal,
        lateral,
        spin,
    }
}

fn grid(nx: usize, ny: usize, bound: TractionBound) -> FastsimOptions {
    FastsimOptions { nx, ny, bound }
}

/// A patch, its grid, and the recorded digests of FASTSIM and (for some) FaStrip.
struct Case {
    name: &'static str,
    problem: PatchProblem,
    grid: FastsimOptions,
    fastsim: [f64; DIGEST],
    fastrip: Option<[f64; DIGEST]>,
}

fn fields(e: &PatchElement) -> [f64; FIELDS] {
    [
        e.x,
        e.pressure,
        e.traction.x,
        e.traction.y,
        e.slip_velocity.x,
        e.slip_velocity.y,
        e.friction_power_density,
        f64::from(u8::from(e.state == SlipState::Slip)),
    ]
}

/// The digest of a solve, and the scale of each entry: the natural magnitude of the global
/// result (μN for forces, μN·max(a, b) for the moment, 1 for the slip fraction), and for a
/// sum the same sum of absolute values.
fn digest(
    p: &PatchProblem,
    f: &TangentialForces,
    local: &LocalSolution,
) -> ([f64; DIGEST], [f64; DIGEST]) {
    let force = p.friction * p.normal_force;
    let mut d = [0.0; DIGEST];
    let mut scale = [0.0; DIGEST];
    d[..5].copy_from_slice(&[
        f.fx,
        f.fy,
        f.mz,
        f.slip_area_fraction,
        f.friction_power_per_speed,
    ]);
    scale[..5].copy_from_slice(&[force, force, force * p.a.max(p.b), 1.0, force]);
    for (k, e) in local.elements.iter().enumerate() {
        let w = (k + 1) as f64;
        for (i, v) in fields(e).into_iter().enumerate() {
            d[5 + i] += v;
            scale[5 + i] += v.abs();
            d[5 + FIELDS + i] += w * v;
            scale[5 + FIELDS + i] += w * v.abs();
        }
    }
    (d, scale)
}

/// Every entry of `got` within [`RELATIVE_TOLERANCE`] of `want`, relative to its scale.
fn check(what: &str, got: &([f64; DIGEST], [f64; DIGEST]), want: &[f64; DIGEST]) {
    let (got, scale) = got;
    for (i, ((g, w), s)) in got.iter().zip(want).zip(scale).enumerate() {
        assert!(
            (g - w).abs() <= RELATIVE_TOLERANCE * s,
            "{what}: digest entry {i}: {g:e} against the recorded {w:e} (scale {s:e})"
        );
    }
}

fn cases() -> Vec<Case> {
    use TractionBound::{Elliptic, Parabolic};
    vec![
        Case {
            name: "pure longitudinal",
            problem: problem(6e-3, 4e-3, creep(1e-3, 0.0, 0.0), 0.3),
            grid: grid(20, 20, Parabolic),
            fastsim: [
                -2.9993640931518935e3,
                0e0,
                5.412337245047638e-16,
                9.686391426368492e-1,
                2.851672649400242e0,
                -5.0090140368830305e-17,
                4.72037838391778e10,
                -1.415846005644321e10,
                0e0,
                7.666810063392445e0,
                0e0,
                2.6957005386334413e8,
                3.9e2,
                -6.289060809356988e0,
                9.464358659755143e12,
                -2.8387961708163877e12,
                0e0,
                1.5600141998450968e3,
                0e0,
                5.4598192715616844e10,
                7.8286e4,
            ],
            fastrip: None,
        },
        Case {
            name: "small creepage, mostly adhesion",
            problem: problem(6e-3, 4e-3, creep(1e-4, 5e-5, 0.05), 0.3),
            grid: grid(20, 20, Parabolic),
            fastsim: [
                -7.170013303288825e2,
                -1.3258455231814255e3,
                -9.424883337956707e-1,
                2.0799744587119437e-1,
                1.516946504022446e-1,
                -5.0090140368830305e-17,
                4.72037838391778e10,
                -3.3550200684818106e9,
                -6.24849137545217e9,
                6.992935755416412e-1,
                3.8044341037187057e-1,
                1.6127670156329041e7,
                1.03e2,
                -6.289060809356988e0,
                9.464358659755143e12,
                -3.0000543399164886e11,
                -1.2915162888495813e12,
                2.9128209576945295e1,
                7.41275127645237e1,
                2.0348002167574365e9,
                1.5421e4,
            ],
            fastrip: None,
        },
        Case {
            name: "lateral + spin",
            problem: problem(6e-3, 4e-3, creep(0.0, -2e-4, 0.4), 0.3),
            grid: grid(20, 20, Elliptic),
            fastsim: [
                -1.3500311979441904e-13,
                -1.0730749380408572e3,
                -7.772336323745018e0,
                9.053136087194216e-1,
                3.52190315255397e0,
                -5.0090140368830305e-17,
                4.919493497599312e10,
                -8.493661880493164e-7,
                -4.836055347219887e9,
                -7.008282842946301e-16,
                -6.093997635343034e-1,
                3.646463241987451e8,
                3.66e2,
                -6.289060809356988e0,
                9.863584462686635e12,
                9.590087376550845e11,
                -9.299983093889985e11,
                -9.769996857357492e2,
                -1.7123255245230536e2,
                7.351141732933626e10,
                7.3436e4,
            ],
            fastrip: None,
        },
        Case {
            name: "saturated",
            problem: problem(6e-3, 4e-3, creep(1e-2, 5e-3, 1.0), 0.3),
            grid: grid(20, 20, Parabolic),
            fastsim: [
                -2.601970871702174e3,
                -1.302180839283486e3,
                -1.6997732517234505e0,
                1e0,
                3.503982512544519e1,
                -5.0090140368830305e-17,
                4.72037838391778e10,
                -1.2272255704263508e10,
                -6.174668688576109e9,
                7.97211173031813e1,
                4.230884856075351e1,
                3.305491909333527e9,
                4e2,
                -6.289060809356988e0,
                9.464358659755143e12,
                -2.4110686229730635e12,
                -1.317958070763599e12,
                1.3419904859775032e4,
                8.328580084992838e3,
                6.135158725851211e11,
                8.02e4,
            ],
            fastrip: None,
        },
        Case {
            name: "bench problem",
            problem: problem(6e-3, 4e-3, creep(5e-4, -2e-4, 0.4), 0.3),
            grid: grid(20, 20, Parabolic),
            fastsim: [
                -9.135307247794622e2,
                -1.334581604168271e3,
                -6.023378559010331e0,
                9.176101725398904e-1,
                3.1401123923368415e0,
                -5.0090140368830305e-17,
                4.72037838391778e10,
                -3.983014933070011e9,
                -5.951079703005353e9,
                3.9441531209187093e0,
                -6.291508351713688e-1,
                3.100815372215281e8,
                3.73e2,
                -6.289060809356988e0,
                9.464358659755143e12,
                -7.952450914144484e10,
                -1.295472948853207e12,
                -2.233928535224811e2,
                -1.7939196046442154e2,
                5.263555893125067e10,
                7.3397e4,
            ],
            fastrip: Some([
                -9.921035362974086e2,
                -1.3341050164072e3,
                -6.45669038008895e0,
                1e0,
                3.516659215590901e0,
                -5.0090140368830305e-17,
                4.919493498517078e10,
                -4.382234541245658e9,
                -6.022663704208124e9,
                3.8157718957292825e0,
                -6.265721674748201e-1,
                3.6311552260918576e8,
                4e2,
                -6.289060809356988e0,
                9.863584464651248e12,
                -1.6475203952350302e10,
                -1.3513723375553113e12,
                -2.0788843588565328e2,
                -1.736589963440059e2,
                6.143296151529408e10,
                8.02e4,
            ]),
        },
        Case {
            name: "elongated a/b = 5, odd strip count",
            problem: problem(10e-3, 2e-3, creep(3e-4, 4e-4, -0.8), 0.35),
            grid: grid(17, 21, Elliptic),
            fastsim: [
                -3.3173343699573775e2,
                8.034113476594184e2,
                1.302056666891894e1,
                9.517497870345958e-1,
                1.2472450874518113e1,
                3.642919299551295e-17,
                5.268118320782525e10,
                -1.622183558666236e9,
                4.051884934687929e9,
                2.1096985597467084e0,
                -3.192595131331277e-1,
                1.2872965692717433e9,
                3.43e2,
                -7.942160932214544e0,
                9.429931794200725e12,
                -9.674691271357515e11,
                6.343214772456083e11,
                1.241747518691739e3,
                8.938999305198666e1,
                2.3564038063948898e11,
                6.1734e4,
            ],
            fastrip: None,
        },
        Case {
            name: "elongated a/b = 0.2, odd strip count",
            problem: problem(2e-3, 10e-3, creep(-6e-4, 2e-4, 0.3), 0.25),
            grid: grid(25, 7, Parabolic),
            fastsim: [
                5.800365000238179e2,
                -8.882371282589793e2,
                -7.9646828393454046e0,
                8.598222604369384e-1,
                3.6721513957767593e0,
                -8.456776945386935e-18,
                2.4916371828830097e10,
                1.2851034961910207e9,
                -2.049006839258205e9,
                -2.072413237368184e0,
                7.908322645001079e-1,
                2.0120266998780474e8,
                1.55e2,
                -1.1623228896389413e0,
                2.1926407209370464e12,
                3.039333747870894e11,
                -1.593145299083519e11,
                -5.84882780612896e2,
                6.489085071820827e1,
                2.047730295014829e10,
                1.404e4,
            ],
            fastrip: Some([
                5.278692901936424e2,
                -9.850421530749825e2,
                -8.874757781106315e0,
                9.370692100207042e-1,
                4.017213626291057e0,
                -8.456776945386935e-18,
                2.5929588066443142e10,
                1.177652142179354e9,
                -2.3461772304788847e9,
                -2.0368727534364495e0,
                7.592771518147007e-1,
                2.329189151872304e8,
                1.66e2,
                -1.1623228896389413e0,
                2.2818037496965835e12,
                3.2957836114955383e11,
                -1.8052696017359637e11,
                -5.665941175035591e2,
                6.389985960616662e1,
                2.367456031905817e10,
                1.4825e4,
            ]),
        },
        Case {
            name: "one strip",
            problem: problem(6e-3, 4e-3, creep(5e-4, -2e-4, 0.4), 0.3),
            grid: grid(30, 1, Elliptic),
            fastsim: [
                -1.590357793957432e3,
                -9.806729321625709e2,
                -6.076246585147658e0,
                1e0,
                3.679930755313175e0,
                -3.382710778154774e-17,
                3.124999999999999e9,
                -4.969868106116975e8,
                -3.0646029130080336e8,
                2.922426382082037e-1,
                -5.789458502062875e-2,
                2.2999567220707342e7,
                3e1,
                -8.990000000000006e-1,
                4.843749999999998e10,
                -8.566835389178204e9,
                -3.066870515844047e6,
                5.551342352119037e0,
                -8.99070939671669e0,
                3.888350682980554e8,
                4.65e2,
            ],
            fastrip: None,
        },
    ]
}

/// One `LocalSolution` serves every case in turn, as in the hot paths, so that its reuse
/// across grid shapes is checked too.
#[test]
fn fastsim_outputs_match_the_pre_optimisation_values() {
    let mut local = LocalSolution::new();
    for case in cases() {
        let f = fastsim(&case.problem, &case.grid, &mut local).unwrap();
        check(case.name, &digest(&case.problem, &f, &local), &case.fastsim);
    }
}

#[test]
fn fastrip_outputs_match_the_pre_optimisation_values() {
    let mut local = LocalSolution::new();
    for case in cases() {
        let Some(want) = case.fastrip else { continue };
        let grid = FastripOptions {
            nx: case.grid.nx,
            ny: case.grid.ny,
        };
        let f = fastrip(&case.problem, &grid, &mut local).unwrap();
        check(case.name, &digest(&case.problem, &f, &local), &want);
    }
}
