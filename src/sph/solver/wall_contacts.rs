//! Stage 2a, [`Stage::Walls`](super::Stage::Walls): the wall geometry within 2h of each
//! particle, found once a step for the two passes and the integration.

use rayon::prelude::*;

use super::Solver;
use crate::sph::boundary::WallContact;

/// Particles per block of [`WallContacts`].
const WALL_BLOCK: usize = 1024;
/// The slot of a particle that no wall is within reach of.
const NO_WALL: u32 = u32::MAX;

/// The wall geometry of the particles that have a wall within 2h, stored for those alone: in
/// a flow on a bed most particles have none, and a [`WallContact`] is 128 bytes. Particles
/// are taken in fixed blocks, each with its own list, so that the lists are filled in
/// parallel, in particle order whatever the threads, and keep their capacity from step to
/// step.
#[derive(Clone, Debug, Default)]
pub struct WallContacts {
    blocks: Vec<Vec<WallContact>>,
    /// Per particle: its index in its block's list, or [`NO_WALL`].
    slot: Vec<u32>,
}

impl WallContacts {
    /// The walls around particle `i` ([`WallContact::NONE`] when none is within 2h).
    #[inline]
    pub fn get(&self, i: usize) -> &WallContact {
        match self.slot.get(i) {
            Some(&k) if k != NO_WALL => &self.blocks[i / WALL_BLOCK][k as usize],
            _ => &WallContact::NONE,
        }
    }

    /// How many particles have a wall within 2h.
    pub fn len(&self) -> usize {
        self.blocks.iter().map(Vec::len).sum()
    }

    /// Whether no particle has a wall within 2h.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Heap bytes held by the lists and the slots.
    pub(super) fn heap_bytes(&self) -> usize {
        self.slot.capacity() * 4
            + self.blocks.capacity() * std::mem::size_of::<Vec<WallContact>>()
            + self
                .blocks
                .iter()
                .map(|b| b.capacity() * std::mem::size_of::<WallContact>())
                .sum::<usize>()
    }
}

impl Solver {
    /// The walls within 2h of each particle, for the two passes and the integration.
    pub(super) fn find_wall_contacts(&mut self) {
        let n = self.particles.len();
        let (walls, model, kernel, g) = (&self.walls, &self.wall_model, &self.kernel, self.gravity);
        let x = &self.particles.x;
        let WallContacts { blocks, slot } = &mut self.wall_contacts;
        blocks.resize_with(n.div_ceil(WALL_BLOCK), Vec::new);
        slot.resize(n, NO_WALL);
        blocks
            .par_iter_mut()
            .zip(slot.par_chunks_mut(WALL_BLOCK))
            .enumerate()
            .for_each(|(b, (found, slots))| {
                found.clear();
                for (k, s) in slots.iter_mut().enumerate() {
                    let contact = model.contact(walls, kernel, x[b * WALL_BLOCK + k], g);
                    *s = if contact.touches() {
                        found.push(contact);
                        (found.len() - 1) as u32
                    } else {
                        NO_WALL
                    };
                }
            });
    }
}
