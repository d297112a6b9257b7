use gensim_mesh::TriMesh;

use crate::SceneError;

/// The bodies of a motion, one a frame, all with one topology: what a sequence drapes on.
pub trait BodyFrames: Sync {
    /// Number of frames.
    fn len(&self) -> usize;

    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The number frame `i` goes by in file names and errors (its frame in the clip).
    fn frame_number(&self, i: usize) -> usize;

    /// Seconds from one frame to the next.
    fn frame_time_s(&self) -> f64;

    /// The body of frame `i`.
    fn body(&self, i: usize) -> Result<TriMesh, SceneError>;

    /// Whether the bodies were made here (worth writing beside the garment), not read from the
    /// user's files.
    fn generated(&self) -> bool;
}
