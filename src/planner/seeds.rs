//! Random streams of the Monte Carlo: one independent ChaCha8 stream per (master seed,
//! sample index, purpose), so that a sample's draws do not depend on which thread or shard
//! runs it, nor on how many other samples run (DESIGN.md, "Reproducible Monte Carlo").
//!
//! The purpose selects the key (master seed XOR an ASCII tag), the sample index the stream;
//! ChaCha's 2^64 streams per key are independent by construction (Bernstein 2008).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a stream is drawn for; each purpose has its own key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Purpose {
    /// Friction and lubrication states.
    Friction,
    /// Vehicle loads (payload draws).
    Load,
    /// Wear-coefficient uncertainty.
    WearCoefficient,
    /// Wheel-profile classes of other traffic.
    WheelClass,
    /// Track-irregularity realisation index.
    Irregularity,
}

impl Purpose {
    /// ASCII tag of the purpose (8 bytes), XORed into the master seed.
    fn tag(self) -> u64 {
        u64::from_be_bytes(*match self {
            Purpose::Friction => b"friction",
            Purpose::Load => b"loadvehi",
            Purpose::WearCoefficient => b"wearcoef",
            Purpose::WheelClass => b"whlclass",
            Purpose::Irregularity => b"irregrlz",
        })
    }
}

/// The stream of `purpose` for sample `sample` under `master_seed`.
pub fn sample_rng(master_seed: u64, sample: u64, purpose: Purpose) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(master_seed ^ purpose.tag());
    rng.set_stream(sample);
    rng
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let draw = |seed, sample, purpose| -> Vec<u64> {
            let mut r = sample_rng(seed, sample, purpose);
            (0..4).map(|_| r.random()).collect()
        };
        assert_eq!(draw(1, 5, Purpose::Friction), draw(1, 5, Purpose::Friction));
        assert_ne!(draw(1, 5, Purpose::Friction), draw(1, 6, Purpose::Friction));
        assert_ne!(draw(1, 5, Purpose::Friction), draw(1, 5, Purpose::Load));
        assert_ne!(draw(1, 5, Purpose::Friction), draw(2, 5, Purpose::Friction));
    }
}
