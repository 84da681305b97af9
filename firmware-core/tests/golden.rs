//! The committed golden vectors still produce the committed output-stream hashes (the same
//! hashes the QEMU firmware must print: `cargo xtask qemu`).
use firmware_core::golden::{hash_text, Golden};

#[test]
fn golden_vectors_give_the_committed_hashes() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden");
    for name in ["crossing5", "crossing3"] {
        let bytes = std::fs::read(dir.join(format!("{name}.bin"))).unwrap();
        let g = Golden::parse(&bytes).unwrap();
        assert!(g.len() > 2000);
        let want = std::fs::read_to_string(dir.join(format!("{name}.hashes"))).unwrap();
        assert_eq!(
            hash_text(&bytes).unwrap(),
            want,
            "{name}: regenerate with `cargo xtask golden` if intended"
        );
    }
}
