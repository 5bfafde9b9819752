//! Reproducible deviates for initial conditions (jittered lattices, noise): a pure function of an
//! integer key, so a setup gives the same particles on any machine and any number of threads.

/// A uniform deviate in [−1, 1) from the key `z`: the SplitMix64 finaliser (Steele, Lea & Flood
/// 2014, "Fast splittable pseudorandom number generators") mapped to the top 52 bits.
pub fn unit_deviate(mut z: u64) -> f64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deviates_fill_the_interval_evenly() {
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(unit_deviate).collect();
        assert!(xs.iter().all(|x| (-1.0..1.0).contains(x)));
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| x * x).sum::<f64>() / n as f64 - mean * mean;
        // uniform on [−1, 1): mean 0, variance 1/3; 5σ bounds for 1e5 samples
        assert!(
            mean.abs() < 5.0 * (1.0f64 / 3.0 / n as f64).sqrt(),
            "{mean}"
        );
        assert!((var - 1.0 / 3.0).abs() < 0.005, "{var}");
    }
}
