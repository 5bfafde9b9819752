//! [`Images`]: the ghosts a rank makes of its own particles (periodic wraps onto itself and
//! mirror images), listed by owner, so that a stage's pass over the owners can write each ghost's state as it
//! computes its owner's, instead of a ghost refresh in a pass of its own after it.

use super::Transform;
use crate::fields::Fields;
use crate::vector::Vector;
use std::marker::PhantomData;
use std::ops::Range;

/// Every ghost of a rank whose ghosts are all images of its own owned particles, listed by
/// owner: owner i's images are `images[first[i]..first[i + 1]]`. Each ghost appears exactly
/// once, so a pass that writes the images of each owner once writes every ghost once.
#[derive(Clone, Debug, Default)]
pub struct Images<V: Vector> {
    first: Vec<u32>,
    images: Vec<Image>,
    maps: Vec<Transform<V>>,
}

/// One ghost as the image of its owner.
#[derive(Copy, Clone, Debug, Default)]
struct Image {
    /// The ghost's index, counted from the first ghost.
    ghost: u32,
    /// Its owner's index.
    owner: u32,
    /// The index of its map in [`Images::maps`].
    map: u32,
}

impl<V: Vector> Images<V> {
    /// The images of `owners` owned particles given each ghost's `(root, map index)` in ghost
    /// order (`roots[g]` for ghost g, every root an owner), with the maps `maps`: a counting
    /// sort of the ghosts by root, stable, so each owner's images keep the ghosts' order.
    pub(crate) fn by_owner(owners: usize, roots: &[(u32, u32)], maps: Vec<Transform<V>>) -> Self {
        // (the indices are u32, as everywhere in the halo: so are the ghosts' counts)
        assert!(
            roots.len() < u32::MAX as usize,
            "more ghosts than a u32 counts"
        );
        let mut first = vec![0u32; owners + 1];
        for &(root, _) in roots {
            first[root as usize + 1] += 1;
        }
        for i in 0..owners {
            first[i + 1] += first[i];
        }
        let mut cursor = first.clone();
        let mut images = vec![Image::default(); roots.len()];
        for (g, &(owner, map)) in roots.iter().enumerate() {
            let slot = &mut cursor[owner as usize];
            images[*slot as usize] = Image {
                ghost: g as u32,
                owner,
                map,
            };
            *slot += 1;
        }
        Images {
            first,
            images,
            maps,
        }
    }

    /// The number of owned particles the images were made for.
    pub fn owners(&self) -> usize {
        self.first.len().saturating_sub(1)
    }

    /// The number of ghosts.
    pub fn len(&self) -> usize {
        self.images.len()
    }

    /// True if there are no ghosts.
    pub fn is_empty(&self) -> bool {
        self.images.is_empty()
    }

    /// Every ghost with its owner: (ghost index counted from the first ghost, owner index), by
    /// owner.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.images
            .iter()
            .map(|m| (m.ghost as usize, m.owner as usize))
    }

    /// A writer of the ghost entries `ghosts` (one per ghost, in ghost order) for a pass over
    /// the owners.
    pub fn writer<'a, G>(&'a self, ghosts: &'a mut [G]) -> ImageWriter<'a, V, G> {
        assert_eq!(ghosts.len(), self.len(), "one entry per ghost");
        ImageWriter {
            images: self,
            ghosts: ghosts.as_mut_ptr(),
            _ghosts: PhantomData,
        }
    }
}

/// The ghost entries of an [`Images`], borrowed for one pass over the owners, in which each
/// task writes the images of its own owners ([`ImageWriter::set`]).
pub struct ImageWriter<'a, V: Vector, G> {
    images: &'a Images<V>,
    ghosts: *mut G,
    _ghosts: PhantomData<&'a mut [G]>,
}

// SAFETY: the writer only writes through `set`, whose contract gives each ghost one writer.
unsafe impl<V: Vector, G: Send> Sync for ImageWriter<'_, V, G> {}
unsafe impl<V: Vector, G: Send> Send for ImageWriter<'_, V, G> {}

impl<V: Vector, G: Fields<V>> ImageWriter<'_, V, G> {
    /// Set every image of the owners `owners` to its owner's state in `states` (one per owner
    /// of the range) mapped through its face, the map a ghost refresh applies; `also(ghost,
    /// image)` is called with each (the ghost's index counted from the first ghost).
    ///
    /// # Safety
    /// Within one pass, the ranges of different calls do not overlap, for example each the
    /// owners of one task of a parallel pass over chunks of the owners: the images of different
    /// owners are different ghosts, so no entry has two writers.
    #[inline(always)]
    pub unsafe fn set(&self, owners: Range<usize>, states: &[G], mut also: impl FnMut(usize, &G)) {
        assert_eq!(states.len(), owners.len(), "one state per owner");
        let (a, b) = (
            self.images.first[owners.start],
            self.images.first[owners.end],
        );
        for image in &self.images.images[a as usize..b as usize] {
            let owner = image.owner as usize - owners.start;
            let state = states[owner].transformed(&self.images.maps[image.map as usize]);
            // SAFETY: the ghost index is below len (by_owner lists each ghost once), and by
            // the contract no other task writes it in this pass
            unsafe { *self.ghosts.add(image.ghost as usize) = state };
            also(image.ghost as usize, &state);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::particle::ContactState;
    use glam::DVec3;

    #[test]
    fn each_ghost_once_by_owner_in_ghost_order() {
        // ghosts 0..5 of owners 2, 0, 2, 1, 2 through maps 0, 1, 0, 0, 1
        let roots = [(2, 0), (0, 1), (2, 0), (1, 0), (2, 1)];
        let maps = vec![
            Transform::periodic(0, 1.0, 0.0),
            Transform::periodic(1, -2.0, 0.0),
        ];
        let images = Images::<DVec3>::by_owner(3, &roots, maps);
        assert_eq!((images.owners(), images.len()), (3, 5));
        assert_eq!(images.first, [0, 1, 2, 5]);
        let listed: Vec<_> = images
            .images
            .iter()
            .map(|m| (m.ghost, m.owner, m.map))
            .collect();
        assert_eq!(
            listed,
            [(1, 0, 1), (3, 1, 0), (0, 2, 0), (2, 2, 0), (4, 2, 1)]
        );

        let mut ghosts = vec![ContactState::default(); 5];
        let writer = images.writer(&mut ghosts);
        let mut seen = Vec::new();
        let owners: Vec<_> = (0..3)
            .map(|i| ContactState {
                r: DVec3::splat(i as f64),
                ..Default::default()
            })
            .collect();
        // SAFETY: two disjoint ranges, on one thread
        unsafe { writer.set(0..1, &owners[..1], |g, s| seen.push((g, s.r))) };
        unsafe { writer.set(1..3, &owners[1..], |g, s| seen.push((g, s.r))) };
        let r = |x, y, z| DVec3::new(x, y, z);
        let expected = [
            r(3.0, 2.0, 2.0),
            r(0.0, -2.0, 0.0),
            r(3.0, 2.0, 2.0),
            r(2.0, 1.0, 1.0),
            r(2.0, 0.0, 2.0),
        ];
        assert_eq!(ghosts.iter().map(|s| s.r).collect::<Vec<_>>(), expected);
        assert_eq!(seen.len(), 5);
        assert!(seen.iter().all(|&(g, r)| expected[g] == r));
    }
}
