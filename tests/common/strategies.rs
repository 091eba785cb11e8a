//! proptest strategies for the C ABI's structs, and the property tests' configuration, for the
//! tests that give the C entry points arbitrary input (tests/ffi_*.rs).
//!
//! Not a module of `common` (mod.rs), since only the `tools` package's targets have proptest:
//! a test file includes it with `#[path = "common/strategies.rs"] mod strategies;` beside its
//! `mod common;`.
#![allow(dead_code)]

use hall::ffi::*;
use proptest::prelude::*;

/// Floats that matter at a boundary: arbitrary bit patterns (NaN payloads, denormals,
/// infinities, huge values) mixed with ordinary ones and the special values.
pub fn any_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => any::<u32>().prop_map(f32::from_bits),
        4 => -4.0f32..4.0,
        1 => Just(0.0f32),
        1 => Just(-0.0f32),
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => Just(1e-30f32),
    ]
}

pub fn any_vec3() -> impl Strategy<Value = hall_vec3> {
    (any_f32(), any_f32(), any_f32()).prop_map(|(x, y, z)| hall_vec3 { x, y, z })
}

pub fn any_rgb() -> impl Strategy<Value = hall_rgb> {
    (any_f32(), any_f32(), any_f32()).prop_map(|(r, g, b)| hall_rgb { r, g, b })
}

/// A color that is usually valid (finite, non-negative) and sometimes anything.
pub fn mostly_good_rgb() -> impl Strategy<Value = hall_rgb> {
    prop_oneof![
        4 => (0.0f32..2.0, 0.0f32..2.0, 0.0f32..2.0).prop_map(|(r, g, b)| hall_rgb { r, g, b }),
        1 => any_rgb(),
    ]
}

/// An enum value: usually one of the first few, sometimes any.
pub fn small_enum() -> impl Strategy<Value = u32> {
    prop_oneof![4 => 0u32..6, 1 => any::<u32>()]
}

/// A material: a valid preset with some fields replaced by arbitrary values.
pub fn any_material() -> impl Strategy<Value = hall_material> {
    (
        0u32..8,
        any_rgb(),
        proptest::collection::vec((0usize..14, any_f32(), small_enum()), 0..3),
    )
        .prop_map(|(preset, color, edits)| {
            let mut m = hall_material::default();
            let c = hall_rgb {
                r: 0.5,
                g: 0.4,
                b: 0.3,
            };
            // SAFETY: `m` is a valid, writable hall_material.
            assert_eq!(
                unsafe { hall_material_preset(preset, c, &mut m) },
                hall_status::Ok
            );
            for (field, x, e) in edits {
                match field {
                    0 => m.ksr = x,
                    1 => m.kst = x,
                    2 => m.kdr = x,
                    3 => m.fsr.kind = e,
                    4 => m.fst.color = color,
                    5 => m.fdr = color,
                    6 => m.n = x,
                    7 => m.n_t = x,
                    8 => m.ior = x,
                    9 => m.tt.kind = e,
                    10 => m.specular_lobe = e,
                    11 => m.transmission_lobe = e,
                    12 => m.tt.value = color,
                    _ => m.fsr.eta = color,
                }
            }
            m
        })
}

/// A light: any kind (0–2, of which 2 is unknown), vector, intensity and falloff (0–2).
pub fn any_light() -> impl Strategy<Value = hall_light> {
    (small_enum(), any_vec3(), any_rgb(), small_enum()).prop_map(
        |(kind, vector, intensity, falloff)| hall_light {
            kind: kind % 3,
            vector,
            intensity,
            falloff: falloff % 3,
        },
    )
}

/// `cases` property-test cases (6 under Miri), scaled with proptest's reject limits by
/// `HALL_PROPTEST_SCALE` for a soak run.
pub fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        max_global_rejects: crate::common::cases(ProptestConfig::default().max_global_rejects),
        max_local_rejects: crate::common::cases(ProptestConfig::default().max_local_rejects),
        ..ProptestConfig::with_cases(if cfg!(miri) {
            6
        } else {
            crate::common::cases(cases)
        })
    }
}
