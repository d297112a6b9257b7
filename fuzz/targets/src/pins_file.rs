use crate::{Outcome, scratch_file};

/// A pins file (`--pins`).
pub fn pins(data: &[u8]) -> Outcome {
    let path = scratch_file("pins.txt", data);
    gensim_drape::read_pins(&path).map(|_| ()).into()
}
