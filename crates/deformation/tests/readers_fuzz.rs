//! Fuzzing of the deformation crate's text readers (handle files, libigl `.tgf` skeletons, pose
//! files): random bytes and seeded mutations of valid files never panic, and every refusal is
//! one printable line, as the mesh readers' harness demands of theirs.
#![allow(clippy::unwrap_used)]

use meridian_deformation::handles::parse_handles;
use meridian_deformation::skinning::{Skeleton, parse_pose};
use proptest::prelude::*;

const HANDLES: &str = "# vertex x y z\n0 0 0 0\n5 1.5 -2 3e-3\n17 1 1 1\n";
const TGF: &str = "1 0 0 0\n2 0 1 0\n3 0 2 0\n#\n1 2\n2 3\n";
const POSE: &str = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n1 0 0 0 0.5 0 0\n";

/// Runs every reader on `text`; an error must be one line without control characters.
fn check(text: &str) -> Result<(), TestCaseError> {
    let messages = [
        parse_handles(text).err().map(|e| e.to_string()),
        Skeleton::from_tgf(text).err().map(|e| e.to_string()),
        parse_pose(text).err().map(|e| e.to_string()),
    ];
    for m in messages.into_iter().flatten() {
        prop_assert!(!m.chars().any(char::is_control), "{m:?}");
        prop_assert!(!m.is_empty());
    }
    Ok(())
}

#[test]
fn the_valid_samples_are_read() {
    assert_eq!(parse_handles(HANDLES).unwrap().len(), 3);
    assert_eq!(Skeleton::from_tgf(TGF).unwrap().n_bones(), 2);
    assert_eq!(parse_pose(POSE).unwrap().len(), 2);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..256)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn mutated_files_never_panic(
        which in 0usize..3,
        flips in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..128), 0..6),
        cut in any::<prop::sample::Index>(),
        truncate in any::<bool>(),
    ) {
        let mut bytes = [HANDLES, TGF, POSE][which].as_bytes().to_vec();
        for (i, b) in flips {
            let k = i.index(bytes.len());
            bytes[k] = b;
        }
        if truncate {
            bytes.truncate(cut.index(bytes.len()));
        }
        check(&String::from_utf8_lossy(&bytes))?;
    }
}
