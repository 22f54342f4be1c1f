//! The reference meshes the benches use when `../shared` is present.

use std::path::PathBuf;

/// The YCB cracker box (16k triangles), in `../shared` beside the repository.
pub fn cracker_box() -> Option<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let p = here.join("../shared/data/meshes/reference/ycb_CrackerBox.obj");
    p.exists().then_some(p)
}
