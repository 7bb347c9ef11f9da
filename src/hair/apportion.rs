//! Integer shares of a total in proportion to weights: how many follow strands each guide (or
//! growth-mesh triangle) gets when a strand count is spread over them. Used by
//! `follow_groom`'s resampling and by the renderer's tessellation layout (`render::tess_layout`),
//! so it lives in the CPU layer both can reach.

/// Splits `total` into integer shares proportional to `weights` (largest remainder), so the
/// shares add up to `total` exactly. Non-positive or non-finite weights get nothing.
pub fn distribute(total: u64, weights: &[f32]) -> Vec<u32> {
    let clean: Vec<f64> = weights
        .iter()
        .map(|&w| {
            if w.is_finite() && w > 0.0 {
                w as f64
            } else {
                0.0
            }
        })
        .collect();
    let sum: f64 = clean.iter().sum();
    if sum <= 0.0 || total == 0 {
        return vec![0; weights.len()];
    }
    let exact: Vec<f64> = clean.iter().map(|w| w / sum * total as f64).collect();
    let mut shares: Vec<u32> = exact.iter().map(|x| x.floor() as u32).collect();
    let assigned: u64 = shares.iter().map(|&s| s as u64).sum();
    let mut order: Vec<usize> = (0..weights.len()).filter(|&i| clean[i] > 0.0).collect();
    // Largest fractional part first; ties by index for determinism.
    order.sort_by(|&a, &b| {
        (exact[b] - exact[b].floor())
            .total_cmp(&(exact[a] - exact[a].floor()))
            .then(a.cmp(&b))
    });
    for &i in order.iter().cycle().take((total - assigned) as usize) {
        shares[i] += 1;
    }
    shares
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distribute_is_exact_and_proportional() {
        let s = distribute(100, &[1.0, 2.0, 1.0, 0.0, f32::NAN]);
        assert_eq!(s.iter().sum::<u32>(), 100);
        assert_eq!(s, vec![25, 50, 25, 0, 0]);
        let s = distribute(7, &[1.0; 3]);
        assert_eq!(s.iter().sum::<u32>(), 7);
        assert!(s.iter().all(|&x| x == 2 || x == 3));
        assert_eq!(distribute(5, &[0.0, 0.0]), vec![0, 0]);
    }
}
