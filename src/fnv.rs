//! 64-bit FNV-1a: the digest of the files a run reads (stored in its record), of the
//! sources a build is made from (`build.rs` includes this file) and of a rough field's
//! heights in the model cache's key, for change detection, not security.

/// The digest of no bytes.
pub const START: u64 = 0xcbf2_9ce4_8422_2325;

/// The digest `h` extended by `bytes`.
pub fn extend(h: u64, bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(h, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// `h` as the text records store.
pub fn text(h: u64) -> String {
    format!("fnv1a64:{h:016x}")
}
