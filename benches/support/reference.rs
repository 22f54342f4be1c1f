//! The reference meshes the benches use when `../shared` is present.

use std::path::PathBuf;

/// The YCB cracker box (16k triangles), beside the repository or at the machine's shared folder.
pub fn cracker_box() -> Option<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    [
        here.join("../shared/data/meshes/reference/ycb_CrackerBox.obj"),
        PathBuf::from("/work/shared/data/meshes/reference/ycb_CrackerBox.obj"),
    ]
    .into_iter()
    .find(|p| p.exists())
}
