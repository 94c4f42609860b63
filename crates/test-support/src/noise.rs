//! Reproducible test inputs without statistical demands: a xorshift64 sequence in [−0.5, 0.5),
//! the same on every platform, for checks such as an adjoint identity ⟨Ax, y⟩ = ⟨x, Aᵀy⟩ that
//! hold for any vectors and only need vectors without structure. Property tests that search a
//! space use proptest instead.

/// The next value of the xorshift64 sequence from `seed` (nonzero), in [−0.5, 0.5) with 53
/// random bits.
pub fn noise(seed: u64) -> impl FnMut() -> f64 {
    assert!(seed != 0, "xorshift64 stays at 0 from a zero seed");
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::noise;

    #[test]
    fn noise_is_in_range_and_not_constant() {
        let mut next = noise(0x9e37_79b9_7f4a_7c15);
        let values: Vec<f64> = (0..10_000).map(|_| next()).collect();
        assert!(values.iter().all(|v| (-0.5..0.5).contains(v)));
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        assert!(mean.abs() < 0.02, "mean {mean}");
        let distinct: std::collections::BTreeSet<u64> =
            values.iter().map(|v| v.to_bits()).collect();
        assert_eq!(distinct.len(), values.len());
    }
}
