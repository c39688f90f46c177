//! FMU states of the FMI 3.0 bearing: get/set and serialized round trips continue bit for bit,
//! also in a fresh instance; every truncation and every single-bit flip of the serialized bytes
//! is refused with the failed check named, and the refusal changes no value.

#[path = "fmi/harness/mod.rs"]
mod harness;

use bearing::fmu::variables::vr;
use bearing::fmu::REAL_OUTPUTS;
use harness::fmi3::*;

#[test]
fn saved_and_serialized_states_continue_bit_for_bit() {
    let f = Fmu3::initialized(0.0, None);
    assert_eq!(f.set_f64(&[vr::LOAD_Y], &[120.0]), OK);
    f.output_bits(0, 60);
    let saved = f.get_state();
    let bytes = f.serialize(saved);
    let reference = f.output_bits(60, 60);

    assert_eq!(f.set_state(saved), OK);
    assert_eq!(f.output_bits(60, 60), reference, "fmi3SetFMUState");

    // A fresh instance, in Instantiated, restored from the bytes.
    let g = Fmu3::new();
    let restored = g.deserialize(&bytes).expect("own bytes accepted");
    assert_eq!(g.set_state(restored), OK);
    assert_eq!(g.f64(vr::LOAD_Y), 120.0);
    assert_eq!(
        g.output_bits(60, 60),
        reference,
        "deserialized in another instance"
    );
    assert_eq!(
        g.serialize(restored),
        bytes,
        "serialization is deterministic"
    );

    // fmi3GetFMUState into an existing state overwrites it in place.
    let mut again = restored;
    // SAFETY: a live instance and a state of this FMU.
    assert_eq!(
        unsafe { bearing::fmu::fmi3GetFMUState(g.c, &mut again) },
        OK
    );
    assert_eq!(again, restored);
    g.free_state(restored);
    f.free_state(saved);
}

#[test]
fn every_truncation_and_bit_flip_is_refused_and_changes_nothing() {
    let f = Fmu3::initialized(0.0, None);
    f.output_bits(0, 24);
    let saved = f.get_state();
    let bytes = f.serialize(saved);
    let values = f.f64s(&REAL_OUTPUTS);
    let mut refused = 0usize;
    let mut check = |f: &Fmu3, candidate: &[u8], what: &str| {
        assert_eq!(f.deserialize(candidate), Err(ERROR), "{what} accepted");
        let message = f.log.last_error();
        assert!(
            message.contains("fmi3DeserializeFMUState: FMU state refused: "),
            "{what}: {message}"
        );
        // Terminated now, values untouched; the saved state brings it back.
        assert_eq!(f.f64s(&REAL_OUTPUTS), values, "{what} changed a value");
        assert_eq!(f.set_state(saved), OK);
        refused += 1;
    };
    for len in 0..bytes.len() {
        check(&f, &bytes[..len], &format!("truncation to {len} bytes"));
    }
    let mut longer = bytes.clone();
    longer.push(0);
    check(&f, &longer, "a trailing byte");
    for bit in 0..bytes.len() * 8 {
        let mut flipped = bytes.clone();
        flipped[bit / 8] ^= 1 << (bit % 8);
        check(&f, &flipped, &format!("bit {bit} flipped"));
    }
    println!(
        "{refused} corrupted serialized states of {} bytes refused",
        bytes.len()
    );
    assert_eq!(refused, bytes.len() * 9 + 1);
    assert_eq!(f.do_step(24.0 * H, H).status, OK, "usable after all of it");
    f.free_state(saved);
}

#[test]
fn foreign_and_freed_state_pointers_are_refused() {
    let f = Fmu3::initialized(0.0, None);
    let mut not_a_state = [0u64; 8];
    let status = f.set_state(not_a_state.as_mut_ptr().cast());
    f.refused(status, "is not an FMU state of this FMU");
    assert_eq!(f.reset(), OK);
    assert_eq!(f.set_state(f.c), ERROR, "an instance is not a state");
    assert_eq!(f.reset(), OK);
    let bytes = {
        let s = f.get_state();
        let b = f.serialize(s);
        f.free_state(s);
        b
    };
    // The FMI 2.0 format of the same model is not an FMI 3.0 state.
    let mut fmi2_like = bytes.clone();
    fmi2_like[..8].copy_from_slice(b"FMI2STAT");
    assert_eq!(f.deserialize(&fmi2_like), Err(ERROR));
    assert!(f.log.last_error().contains("instead of \"FMI3STAT\""));
}
