//! The deletion test of an explanation: remove what it points at and see
//! whether the rank moves (the "deletion" check of Petsiuk et al. 2018,
//! RISE, in one step). The chosen feature pixels are set to "no return"
//! (input 0) and the change of the rank z is set against the change when as
//! many pixels drawn at random from the same candidates are removed
//! instead, and against removing the whole chosen or other half. A faithful
//! explanation of what raises z gives a larger drop for its pixels than for
//! random ones.

use util::KeyedRng;

use crate::inference::features::Selection;
use crate::inference::model_file::DriftRanker;

/// Changes of the rank z of one image when pixels are removed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Deletion {
    /// z of the image as it is.
    pub rank: f32,
    /// Change of z with the chosen pixels removed.
    pub chosen: f32,
    /// Change of z with as many random candidates removed.
    pub random: f32,
    /// Change of z with every pixel of the chosen half removed.
    pub chosen_half: f32,
    /// Change of z with every pixel of the other half removed.
    pub other_half: f32,
}

/// The deletion test of `selection`, made on `input` (16 x 1800, the
/// network's input) of `columns` columns; `key` seeds the random draw.
pub fn deletion(ranker: &DriftRanker, input: &[f32], columns: usize, selection: &Selection, key: &[u64]) -> Deletion {
    let removed = |pixels: &mut dyn Iterator<Item = usize>| {
        let mut image = input.to_vec();
        pixels.for_each(|i| image[i] = 0.0);
        image
    };
    let mut drawn = selection.candidates.clone();
    KeyedRng::new(key).shuffle(&mut drawn);
    drawn.truncate(selection.pixels.len());
    let half = columns / 2;
    let on_left = |i: &usize| i % columns < half;
    let images = [
        input.to_vec(),
        removed(&mut selection.pixels.iter().copied()),
        removed(&mut drawn.into_iter()),
        removed(&mut (0..input.len()).filter(|i| on_left(i) == selection.left)),
        removed(&mut (0..input.len()).filter(|i| on_left(i) != selection.left)),
    ];
    let z = ranker.rank(&images.iter().map(Vec::as_slice).collect::<Vec<_>>());
    Deletion { rank: z[0], chosen: z[1] - z[0], random: z[2] - z[0], chosen_half: z[3] - z[0], other_half: z[4] - z[0] }
}
