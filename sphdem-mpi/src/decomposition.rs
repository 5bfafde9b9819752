//! `split_domain` (seed section 3.2.2): a regular grid of sub-domains over [RMIN, RMAX] with the
//! 3^NDIM neighbour table of each (periodic axes wrap; a mirror wall points at the rank itself).

/// One rank's sub-domain and its neighbours.
#[derive(Clone, Debug, PartialEq)]
pub struct SubDomain {
    /// Lower corner (NDIM entries).
    pub lower: Vec<f64>,
    /// Upper corner.
    pub upper: Vec<f64>,
    /// Ranks of the 3^NDIM neighbours (offsets −1, 0, +1 per axis, last axis fastest);
    /// −1 where there is none.
    pub neighbours: Vec<i64>,
}

/// Split [lower, upper] into `split[0] × split[1] × …` equal boxes, numbered with axis 0 fastest.
pub fn split_domain(
    lower: &[f64],
    upper: &[f64],
    periodic: &[bool],
    ghost: &[u8],
    split: &[usize],
) -> Vec<SubDomain> {
    let ndim = lower.len();
    let total: usize = split.iter().product();
    let index_of = |c: &[usize]| -> usize {
        c.iter()
            .zip(split)
            .rev()
            .fold(0, |acc, (&ci, &n)| acc * n + ci)
    };
    (0..total)
        .map(|rank| {
            let mut c = vec![0usize; ndim];
            let mut rem = rank;
            for d in 0..ndim {
                c[d] = rem % split[d];
                rem /= split[d];
            }
            let size = |d: usize| (upper[d] - lower[d]) / split[d] as f64;
            let lo: Vec<f64> = (0..ndim)
                .map(|d| lower[d] + c[d] as f64 * size(d))
                .collect();
            let hi: Vec<f64> = (0..ndim)
                .map(|d| {
                    if c[d] + 1 == split[d] {
                        upper[d]
                    } else {
                        lower[d] + (c[d] + 1) as f64 * size(d)
                    }
                })
                .collect();
            let mut neighbours = Vec::with_capacity(3usize.pow(ndim as u32));
            let mut offs = vec![-1i64; ndim];
            loop {
                let mut nc = vec![0usize; ndim];
                let mut valid = true;
                for d in 0..ndim {
                    let x = c[d] as i64 + offs[d];
                    let n = split[d] as i64;
                    if (0..n).contains(&x) {
                        nc[d] = x as usize;
                    } else if periodic[d] {
                        nc[d] = x.rem_euclid(n) as usize;
                    } else if ghost[2 * d + usize::from(x >= n)] > 0 {
                        nc[d] = c[d];
                    } else {
                        valid = false;
                    }
                }
                neighbours.push(if valid { index_of(&nc) as i64 } else { -1 });
                // advance the offsets, last axis fastest
                let mut d = ndim;
                loop {
                    if d == 0 {
                        return SubDomain {
                            lower: lo,
                            upper: hi,
                            neighbours,
                        };
                    }
                    d -= 1;
                    if offs[d] < 1 {
                        offs[d] += 1;
                        break;
                    }
                    offs[d] = -1;
                }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_by_one_periodic_box() {
        let s = split_domain(&[0.0, 0.0], &[1.0, 1.0], &[true, false], &[0; 4], &[2, 1]);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].upper, vec![0.5, 1.0]);
        assert_eq!(s[1].lower, vec![0.5, 0.0]);
        // offsets (dx, dy) with dy fastest: (-1,-1) (-1,0) (-1,1) (0,-1) (0,0) ...
        assert_eq!(s[0].neighbours, vec![-1, 1, -1, -1, 0, -1, -1, 1, -1]);
    }
}
