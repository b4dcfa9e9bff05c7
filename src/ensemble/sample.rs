//! Sampling the unknowns: a seeded generator, the quantile functions of the distributions an
//! ensemble file names, Latin hypercube strata and the full grid. Everything here is integer
//! arithmetic and `f64` operations in a fixed order, so that a seed gives the same members on
//! every machine that runs the same binary.

use crate::math::Real;

/// SplitMix64 (Steele, Lea & Flood 2014, *Fast splittable pseudorandom number generators*,
/// OOPSLA '14): a 64-bit state advanced by the golden-ratio increment and mixed by two
/// multiply–xorshift rounds. Small, seedable with any integer, and it passes BigCrush; enough
/// for sampling a few hundred members.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1): the top 53 bits as a fraction.
    pub fn uniform(&mut self) -> Real {
        (self.next_u64() >> 11) as Real * (1.0 / (1u64 << 53) as Real)
    }

    /// A uniform integer in 0..n (n ≥ 1), by Lemire's multiply-shift with rejection, so that
    /// every value is equally likely.
    pub fn below(&mut self, n: u64) -> u64 {
        debug_assert!(n > 0);
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = (self.next_u64() as u128) * (n as u128);
            if (m as u64) >= threshold {
                return (m >> 64) as u64;
            }
        }
    }

    /// A random permutation of 0..n (Fisher–Yates).
    pub fn permutation(&mut self, n: usize) -> Vec<usize> {
        let mut p: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = self.below(i as u64 + 1) as usize;
            p.swap(i, j);
        }
        p
    }
}

/// Latin hypercube probabilities (McKay, Beckman & Conover 1979, *Technometrics* 21, 239–245):
/// for each of `dims` variables, `n` probabilities, one in each stratum [k/n, (k+1)/n), the
/// strata in an independent random order per variable:
///
/// uᵢⱼ = (πⱼ(i) + Uᵢⱼ)/n
///
/// Returned as `u[i][j]`, member i, variable j.
pub fn latin_hypercube(n: usize, dims: usize, rng: &mut SplitMix64) -> Vec<Vec<Real>> {
    let mut u = vec![vec![0.0; dims]; n];
    for j in 0..dims {
        let pi = rng.permutation(n);
        for (i, row) in u.iter_mut().enumerate() {
            row[j] = (pi[i] as Real + rng.uniform()) / n as Real;
        }
    }
    u
}

/// Every combination of the per-variable point counts `counts`, the last variable varying
/// fastest: member i's point index per variable.
pub fn grid(counts: &[usize]) -> Vec<Vec<usize>> {
    let total: usize = counts.iter().product();
    (0..total)
        .map(|mut i| {
            let mut index = vec![0; counts.len()];
            for (j, &c) in counts.iter().enumerate().rev() {
                index[j] = i % c;
                i /= c;
            }
            index
        })
        .collect()
}

/// The standard normal quantile Φ⁻¹(p), 0 < p < 1, by Acklam's rational approximation
/// (P. J. Acklam, *An algorithm for computing the inverse normal cumulative distribution
/// function*, 2003): a rational function in the central region |p − ½| ≤ 0.475 and one in
/// q = √(−2 ln p) in each tail; relative error below 1.15·10⁻⁹, far below any spread an
/// engineer states.
pub fn normal_quantile(p: Real) -> Real {
    const A: [Real; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [Real; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [Real; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [Real; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const LOW: Real = 0.02425;
    let tail = |q: Real| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_sequence() {
        // The first outputs of SplitMix64 seeded with 0, as the reference C code of Vigna's
        // prng.di.unimi.it gives them.
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(r.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn each_stratum_is_sampled_once_per_variable() {
        let mut r = SplitMix64::new(7);
        let n = 50;
        let u = latin_hypercube(n, 3, &mut r);
        for j in 0..3 {
            let mut strata: Vec<usize> =
                u.iter().map(|row| (row[j] * n as Real) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>());
        }
    }

    #[test]
    fn the_grid_visits_every_combination_once() {
        let g = grid(&[2, 3]);
        assert_eq!(g.len(), 6);
        assert_eq!(g[0], vec![0, 0]);
        assert_eq!(g[1], vec![0, 1]);
        assert_eq!(g[5], vec![1, 2]);
    }

    #[test]
    fn normal_quantiles_match_tables() {
        // Φ⁻¹ from standard tables (Abramowitz & Stegun, Table 26.5), to the approximation's
        // stated 1.15e-9 relative error, with a little room for the printed digits.
        for (p, z) in [
            (0.5, 0.0),
            (0.975, 1.959_963_984_540_054),
            (0.841_344_746_068_543, 1.0),
            (0.001, -3.090_232_306_167_813),
            (0.999_9, 3.719_016_485_455_709),
        ] {
            let got = normal_quantile(p);
            assert!(
                (got - z).abs() <= 2e-9 * z.abs().max(1.0),
                "Φ⁻¹({p}) = {got}, not {z}"
            );
        }
    }
}
