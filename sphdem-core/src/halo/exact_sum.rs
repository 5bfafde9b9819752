//! Sums over the ranks that do not depend on how the terms are split among the ranks, nor on
//! their order within a rank: a rigid block's force (`DEM_BLOCK`) is then the same on any
//! number of ranks, bit for bit.
//!
//! Floating-point addition is not associative, so adding each rank's partial sum gives a result
//! that depends on the split. Here every term x is first rounded to a fixed-point grid,
//! q = round(x·2^s), the same grid on every rank: s = 100 − ⌈log₂(M·N)⌉, M the largest |x| over
//! all ranks and N the number of terms, so |Σq| < 2^100. Integers add exactly in any order; the
//! ranks exchange their i128 sums as five 26-bit limbs held in f64s (each limb's sum over the
//! ranks stays far below 2^53, so the f64 reduction is exact too), and the total is converted
//! back once: Σx ≈ (Σq)·2^−s. Each term is off by at most 2^−s−1, so the sum is off by at most
//! N·2^−s−1 ≤ M·N²·2^−100: 8e-19 M for a million terms, below the rounding of a plain f64 sum.
//! A non-finite term makes the whole sum NaN.

use crate::halo::Halo;
use crate::species::Species;
use crate::vector::Vector;

/// Bits of the fixed-point sum.
const BITS: i32 = 100;
/// Bits per limb of the exchanged sum.
const LIMB_BITS: u32 = 26;
/// Limbs per component: four of 26 bits and a signed top limb.
const LIMBS: usize = 5;

/// x·2^s, in two steps so that 2^s itself never overflows or underflows.
#[inline(always)]
fn scaled(x: f64, s: i32) -> f64 {
    let half = s / 2;
    x * 2f64.powi(half) * 2f64.powi(s - half)
}

/// The grid exponent s for the largest term `max` among `count` terms (0 when every term is 0).
fn grid(max: f64, count: f64) -> i32 {
    if max == 0.0 {
        0
    } else {
        BITS - (max * count).log2().ceil() as i32
    }
}

/// `sum` as limbs: the four low 26-bit groups, then the rest (signed), each an exact f64.
fn limbs(sum: i128) -> [f64; LIMBS] {
    let mask = (1i128 << LIMB_BITS) - 1;
    let mut out = [0.0; LIMBS];
    for (j, limb) in out.iter_mut().enumerate() {
        let shifted = sum >> (LIMB_BITS * j as u32);
        *limb = if j + 1 < LIMBS {
            shifted & mask
        } else {
            shifted
        } as f64;
    }
    out
}

/// The integer whose limbs (each summed over the ranks) are `limbs`.
fn from_limbs(limbs: &[f64]) -> i128 {
    limbs
        .iter()
        .enumerate()
        .map(|(j, &l)| (l as i128) << (LIMB_BITS * j as u32))
        .sum()
}

/// Σ over all ranks of each of the K components of `terms` (this rank's terms), independent of
/// the split and of the order (see the module's notes). Collective: every rank calls it.
pub fn split_independent_sum<V: Vector, P: Species<V>, const K: usize>(
    halo: &dyn Halo<V, P>,
    terms: impl Iterator<Item = [f64; K]> + Clone,
) -> [f64; K] {
    // this rank's largest |x| per component (infinite for a non-finite term) and its count
    let mut largest = [0.0f64; K];
    let mut count = [0.0];
    for t in terms.clone() {
        for (m, x) in largest.iter_mut().zip(t) {
            *m = if x.is_finite() {
                m.max(x.abs())
            } else {
                f64::INFINITY
            };
        }
        count[0] += 1.0;
    }
    halo.sum_all(&mut count);
    let mut grids = [0i32; K];
    for (k, s) in grids.iter_mut().enumerate() {
        let max = -halo.min_all(-largest[k]);
        if !max.is_finite() {
            return [f64::NAN; K];
        }
        *s = grid(max, count[0]);
    }
    // Σq on each component's grid, exactly, in one more pass over the terms
    let mut sums = [0i128; K];
    for t in terms {
        for k in 0..K {
            sums[k] += scaled(t[k], grids[k]).round() as i128;
        }
    }
    let mut exchanged = sums.map(limbs);
    halo.sum_all(exchanged.as_flattened_mut());
    let mut out = [0.0; K];
    for ((x, limbs), &s) in out.iter_mut().zip(&exchanged).zip(&grids) {
        *x = scaled(from_limbs(limbs) as f64, -s);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::halo::SerialHalo;
    use crate::params::Params;
    use crate::random::unit_deviate;
    use glam::DVec3;

    /// Terms of magnitudes spread over 12 decades, both signs.
    fn terms(n: usize) -> Vec<[f64; 2]> {
        (0..n as u64)
            .map(|k| {
                let x = unit_deviate(3 * k) * 10f64.powf(6.0 * unit_deviate(3 * k + 1));
                [x, unit_deviate(3 * k + 2)]
            })
            .collect()
    }

    #[test]
    fn limbs_of_parts_add_up_to_the_whole() {
        // any split of an integer sum into parts: the parts' limbs, added as f64, are the sum's
        let values: Vec<i128> = (0..40)
            .map(|k| (k as i128 - 20) * 0x1234_5678_9abc_def1_2345 * (k % 3 + 1) as i128)
            .collect();
        let total: i128 = values.iter().sum();
        assert_eq!(from_limbs(&limbs(total)), total);
        for parts in [1, 2, 3, 7, 40] {
            let mut added = [0.0; LIMBS];
            for chunk in values.chunks(values.len().div_ceil(parts)) {
                for (a, l) in added.iter_mut().zip(limbs(chunk.iter().sum())) {
                    *a += l;
                }
            }
            assert_eq!(from_limbs(&added), total, "{parts} parts");
        }
    }

    #[test]
    fn the_sum_is_the_same_in_any_order_and_close_to_exact() {
        let halo: SerialHalo<DVec3> =
            SerialHalo::new(Params::periodic_box(3, 4, 1.3).boundaries::<DVec3>());
        let halo: &dyn Halo<DVec3, crate::particle::Particle<DVec3>> = &halo;
        let mut t = terms(10_000);
        let forward = split_independent_sum(halo, t.iter().copied());
        t.reverse();
        let backward = split_independent_sum(halo, t.iter().copied());
        t.sort_by(|a, b| a[0].abs().total_cmp(&b[0].abs()));
        let sorted = split_independent_sum(halo, t.iter().copied());
        assert_eq!(forward, backward);
        assert_eq!(forward, sorted);
        // against a compensated (Kahan–Babuška) sum of the terms smallest first
        let (mut s, mut c) = (0.0f64, 0.0f64);
        for x in t.iter().map(|t| t[0]) {
            let y = s + x;
            c += if s.abs() >= x.abs() {
                (s - y) + x
            } else {
                (x - y) + s
            };
            s = y;
        }
        let largest = t.iter().map(|t| t[0].abs()).fold(0.0, f64::max);
        assert!(
            (forward[0] - (s + c)).abs() < 1e-15 * largest,
            "{} against {}",
            forward[0],
            s + c
        );
        assert_eq!(
            split_independent_sum(halo, std::iter::empty::<[f64; 2]>()),
            [0.0; 2]
        );
        let bad = [[1.0, f64::NAN], [2.0, 1.0]];
        assert!(split_independent_sum(halo, bad.iter().copied())[0].is_nan());
    }
}
