//! `live::Sample::decode_authenticated` on arbitrary bytes, with a fixed
//! key.
//!
//! Invariants: it never panics; the input as it is is accepted only if it
//! is 80 bytes whose last 16 are the tag of the first 64, and then it
//! decodes as those 64 bytes do; the first 64 bytes of the input (padded)
//! tagged under the key decode exactly as `Sample::decode` decodes them
//! (never as unauthenticated), under another key never; any one bit
//! flipped in a tagged packet makes it unauthenticated.
#![no_main]

use libfuzzer_sys::fuzz_target;
use live::{Key, PacketError, Sample, AUTH_SAMPLE_LEN, SAMPLE_LEN, TAG_LEN};

fuzz_target!(|data: &[u8]| {
    let key = Key::new(std::array::from_fn(|i| i as u8));
    let verdict = Sample::decode_authenticated(data, &key);
    let tagged_right =
        data.len() == AUTH_SAMPLE_LEN && key.tag(&data[..SAMPLE_LEN]) == data[SAMPLE_LEN..];
    if tagged_right {
        assert_eq!(verdict, Sample::decode(&data[..SAMPLE_LEN]));
    } else {
        assert_eq!(verdict, Err(PacketError::Unauthenticated));
    }

    let mut body = [0u8; SAMPLE_LEN];
    let n = data.len().min(SAMPLE_LEN);
    body[..n].copy_from_slice(&data[..n]);
    let mut packet = [0u8; AUTH_SAMPLE_LEN];
    packet[..SAMPLE_LEN].copy_from_slice(&body);
    packet[SAMPLE_LEN..].copy_from_slice(&key.tag(&body));
    assert_eq!(
        Sample::decode_authenticated(&packet, &key),
        Sample::decode(&body)
    );
    let other = Key::new([0x5a; 32]);
    assert_eq!(
        Sample::decode_authenticated(&packet, &other),
        Err(PacketError::Unauthenticated)
    );
    // One bit flipped, chosen by the input.
    let bit = data.iter().fold(0usize, |a, &b| {
        a.wrapping_mul(31).wrapping_add(usize::from(b))
    }) % (8 * AUTH_SAMPLE_LEN);
    packet[bit / 8] ^= 1 << (bit % 8);
    assert_eq!(
        Sample::decode_authenticated(&packet, &key),
        Err(PacketError::Unauthenticated)
    );
    assert_eq!(TAG_LEN, AUTH_SAMPLE_LEN - SAMPLE_LEN);
});
