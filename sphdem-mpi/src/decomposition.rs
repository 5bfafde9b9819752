//! `split_domain` (seed section 3.2.2): a regular grid of sub-domains over [RMIN, RMAX] with the
//! 3^NDIM neighbour table of each (periodic axes wrap; a mirror wall points at the rank itself).

/// One rank's sub-domain and its neighbours.
#[derive(Clone, Debug, PartialEq)]
pub struct SubDomain {
    /// Lower corner (NDIM entries).
    pub lower: Vec<f64>,
    /// Upper corner.
    pub upper: Vec<f64>,
    /// Position in the grid of sub-domains (NDIM entries, `0..split[d]`).
    pub coords: Vec<usize>,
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
                            coords: c,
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

impl SubDomain {
    /// The rank beyond the lower (`side` 0) or upper (`side` 1) face along `axis`: an entry of
    /// the neighbour table (offset ∓1 along `axis`, 0 along the others), −1 where there is none.
    pub fn face_neighbour(&self, axis: usize, side: usize) -> i64 {
        let nd = self.coords.len();
        let index = (0..nd).fold(0, |acc, d| {
            let offset = if d == axis { 2 * side } else { 1 };
            acc * 3 + offset
        });
        self.neighbours[index]
    }
}

/// The split of `ranks` processes over a box with side `lengths` that cuts the least area:
/// every factorisation into NDIM factors is tried, and a cut costs the area of the faces it makes
/// (`split[d] − 1` interior planes, plus the wrap plane of a periodic axis that is split).
/// Of splits that cut the same area, the one with the widest narrowest sub-domain wins (it keeps
/// the halo within the face neighbours for the most ranks), then the one with more ranks along
/// the first axes.
pub fn choose_split(ranks: usize, lengths: &[f64], periodic: &[bool]) -> Vec<usize> {
    let ndim = lengths.len();
    let volume: f64 = lengths.iter().product();
    let cost = |split: &[usize]| -> f64 {
        (0..ndim)
            .map(|d| {
                let planes = split[d] - 1 + usize::from(periodic[d] && split[d] > 1);
                planes as f64 * volume / lengths[d]
            })
            .sum()
    };
    let narrowest = |split: &[usize]| -> f64 {
        (0..ndim)
            .map(|d| lengths[d] / split[d] as f64)
            .fold(f64::INFINITY, f64::min)
    };
    let mut best: Option<(f64, f64, Vec<usize>)> = None;
    let mut split = vec![1usize; ndim];
    factorisations(ranks, 0, &mut split, &mut |s| {
        let (c, w) = (cost(s), narrowest(s));
        let better = match &best {
            None => true,
            Some((bc, bw, _)) => {
                c < bc * (1.0 - 1e-12) || (c <= bc * (1.0 + 1e-12) && w > bw * (1.0 + 1e-12))
            }
        };
        if better {
            best = Some((c, w, s.to_vec()));
        }
    });
    best.map(|(_, _, s)| s).unwrap_or(split)
}

/// Call `visit` with every way of writing `n` as `split[axis] × split[axis+1] × …`,
/// larger factors on earlier axes first.
fn factorisations(n: usize, axis: usize, split: &mut Vec<usize>, visit: &mut impl FnMut(&[usize])) {
    if axis + 1 == split.len() {
        split[axis] = n;
        visit(split);
        return;
    }
    for f in (1..=n).rev().filter(|&f| n.is_multiple_of(f)) {
        split[axis] = f;
        factorisations(n / f, axis + 1, split, visit);
    }
}

/// The rank that owns position `x` in the split of [lower, upper] (positions outside the box go to
/// the nearest sub-domain; migration moves them on). Numbering as in [`split_domain`].
pub fn owner(lower: &[f64], upper: &[f64], split: &[usize], x: &[f64]) -> usize {
    (0..lower.len()).rev().fold(0, |acc, d| {
        let w = (upper[d] - lower[d]) / split[d] as f64;
        let c = ((x[d] - lower[d]) / w)
            .floor()
            .clamp(0.0, (split[d] - 1) as f64) as usize;
        acc * split[d] + c
    })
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
        assert_eq!(s[1].coords, vec![1, 0]);
        // across x (periodic) both faces lead to the other rank; along y there is nothing
        assert_eq!(s[0].face_neighbour(0, 0), 1);
        assert_eq!(s[0].face_neighbour(0, 1), 1);
        assert_eq!(s[0].face_neighbour(1, 0), -1);
        assert_eq!(s[0].face_neighbour(1, 1), -1);
    }

    #[test]
    fn least_cut_area_split() {
        assert_eq!(choose_split(4, &[1.0, 1.0], &[true, true]), vec![2, 2]);
        assert_eq!(choose_split(2, &[1.0, 1.0], &[true, true]), vec![2, 1]);
        // a long box is cut across its length
        assert_eq!(choose_split(4, &[4.0, 1.0], &[false, false]), vec![4, 1]);
        assert_eq!(choose_split(8, &[1.0, 1.0, 1.0], &[true; 3]), vec![2, 2, 2]);
        assert_eq!(choose_split(1, &[1.0, 2.0], &[true, true]), vec![1, 1]);
        assert_eq!(choose_split(7, &[1.0, 1.0], &[true, true]), vec![7, 1]);
    }

    #[test]
    fn owner_matches_the_sub_domains() {
        let split = [3, 2];
        let subs = split_domain(&[0.0, 0.0], &[3.0, 1.0], &[true, false], &[0; 4], &split);
        for (i, x) in [[0.2, 0.2], [1.5, 0.7], [2.9, 0.1], [3.0, 1.0], [-0.1, 0.5]]
            .iter()
            .enumerate()
        {
            let o = owner(&[0.0, 0.0], &[3.0, 1.0], &split, x);
            let s = &subs[o];
            let inside = (0..2).all(|d| {
                let xd = x[d].clamp(0.0, if d == 0 { 3.0 } else { 1.0 });
                xd >= s.lower[d] && xd <= s.upper[d]
            });
            assert!(inside, "case {i}: {x:?} -> {o} {s:?}");
        }
    }
}
