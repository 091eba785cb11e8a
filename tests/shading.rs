//! The shading of one point: what the material presets hold and what their "does any work"
//! predicates say, the light samples the terms take, the six terms of Hall's equation (finite and
//! non-negative, zero for lights on the horizon or the far side, the highlight where it belongs
//! on a back face), the lobes at exponents 0 and ∞, the ray weights, and zero, NaN or infinite
//! input. Expected values are literals, formulas written here, or the f64 oracle's.

mod common;
use common::host::clear_ball;
use common::model::{
    BAD, GRAZING, all_terms, assert_finite_nonnegative, at_cos, materials, sample,
};
use hall::light::Light;
use hall::reference as r;
use hall::shading::{self, ShadingGeometry, specular_power};
use hall::{
    Attenuation, Fresnel, LightSample, Material, Materials, Rgb, Settings, SpecularLobe, Terms,
    Tracer, TransmissionLobe, Vec3, refract,
};

// ---------------------------------------------------------------------------------------------
// What a material does: the presets and the work predicates

/// The presets are what their docs say (fails for a preset with a field dropped or returning
/// the default material: no render test pins these values).
#[test]
fn presets_hold_their_documented_values() {
    let p = Material::plastic(Rgb::new(0.1, 0.2, 0.3));
    assert_eq!((p.ksr, p.kdr, p.n, p.ior), (0.25, 0.75, 80.0, 1.5));
    assert_eq!(p.fsr, Fresnel::Constant(Rgb::WHITE));
    assert_eq!(p.fdr, Rgb::new(0.1, 0.2, 0.3));
    let m = Material::mirror();
    assert_eq!((m.ksr, m.kdr, m.n, m.fdr), (1.0, 0.0, 400.0, Rgb::BLACK));
    assert_eq!(m.fsr, Fresnel::Constant(Rgb::splat(0.9)));
    let (eta, k) = (Rgb::new(1.0, 1.1, 1.2), Rgb::new(2.0, 2.1, 2.2));
    let metal = Material::metal(eta, k);
    assert_eq!(metal.fsr, Fresnel::Conductor { eta, k });
    assert_eq!((metal.ksr, metal.kdr, metal.n), (1.0, 0.0, 200.0));
    let gold = Material::gold();
    assert_eq!(
        gold.fsr,
        Fresnel::Conductor {
            eta: Rgb::new(0.18, 0.42, 1.37),
            k: Rgb::new(3.42, 2.35, 1.77)
        }
    );
    let al = Material::aluminium();
    assert_eq!(
        al.fsr,
        Fresnel::Conductor {
            eta: Rgb::new(1.66, 0.96, 0.62),
            k: Rgb::new(8.06, 6.69, 5.30)
        }
    );
    assert_eq!((gold.n, al.n), (200.0, 200.0));
}

/// The "does any work" predicates are false exactly when their coefficient is 0 or their color
/// black (fails for `>` → `>=` in `transmits` and `reflects`, and `diffuse` forced true or with
/// `&&` → `||`: the tracer's results do not change, since a zero term adds zero, but the work
/// promised not to be done would be).
#[test]
fn work_predicates_follow_coefficients_and_colors() {
    let glass = Material::glass();
    assert!(glass.transmits() && glass.reflects() && !glass.diffuse());
    assert!(!Material { kst: 0.0, ..glass }.transmits());
    assert!(!Material { ksr: 0.0, ..glass }.reflects());
    let matte = Material::matte(Rgb::new(0.5, 0.4, 0.3));
    assert!(matte.diffuse());
    assert!(!Material { kdr: 0.0, ..matte }.diffuse());
    assert!(
        !Material {
            fdr: Rgb::BLACK,
            ..matte
        }
        .diffuse()
    );
    assert!(
        !Material {
            kdr: 0.0,
            fdr: Rgb::BLACK,
            ..matte
        }
        .diffuse()
    );
}

#[test]
fn a_black_constant_fresnel_is_zero_and_does_no_work() {
    // Fails for Fresnel::is_zero forced false (then a black Fst still "transmits" and spawns
    // transmitted rays of weight 0).
    assert!(Fresnel::Constant(Rgb::BLACK).is_zero());
    assert!(!Fresnel::Constant(Rgb::new(0.0, 0.0, 1e-6)).is_zero());
    assert!(!Fresnel::Dielectric.is_zero());
    assert!(
        !Fresnel::SchlickF0(Rgb::BLACK).is_zero(),
        "0 at normal incidence, not at grazing"
    );
    let black = Material {
        fsr: Fresnel::Constant(Rgb::BLACK),
        fst: Fresnel::Constant(Rgb::BLACK),
        ..Material::glass()
    };
    assert!(!black.transmits() && !black.reflects());
    // A ball of it casts no secondary ray.
    let mut scene = clear_ball(Attenuation::None);
    scene.materials = Materials::new(vec![black]).unwrap();
    let tracer = Tracer::new(Settings::default()).unwrap();
    let r = tracer
        .trace(&scene, Vec3::new(0.0, 0.0, -5.0), Vec3::Z)
        .unwrap();
    assert_eq!((r.counters.reflection, r.counters.transmission), (0, 0));
    assert_eq!(r.counters.nodes, 1);
}

// ---------------------------------------------------------------------------------------------
// Light samples

/// Inverse-square falloff on the scaled path of `Light::sample` (|d|² beyond f32's range): the
/// intensity is I/r² there too, saturating at `f32::MAX` for a light almost at the point (fails
/// for a change to `(1.0 / (r * r)).min(f32::MAX)` in that path, which no render reaches).
#[test]
fn inverse_square_falloff_holds_for_lights_beyond_the_squared_range() {
    let i = Rgb::splat(2.0);
    let at = |d: f32| {
        let light = Light::Point {
            position: Vec3::new(0.0, d, 0.0),
            intensity: i,
            falloff: hall::Falloff::InverseSquare,
        };
        light.sample(Vec3::ZERO).unwrap()
    };
    // 4e19: |d|² = 1.6e39 overflows f32; I/r² = 1.25e-39, a subnormal.
    let far = at(4e19);
    assert_eq!(far.distance, 4e19);
    let want = 2.0f64 / (4e19f64 * 4e19f64);
    assert!(
        (f64::from(far.intensity.r) - want).abs() <= 1e-6 * want,
        "{far:?}"
    );
    // 1e-20: |d|² = 1e-40 is below f32's normal range; 1/r² = 1e40 saturates.
    let near = at(1e-20);
    assert_eq!(near.distance, 1e-20);
    assert_eq!(near.intensity, Rgb::splat(f32::MAX));
    // Between the two paths' ranges nothing jumps: 1e19 and 1e-19 lie on either side.
    for d in [1e19f32, 2e19, 1e-19, 2e-19] {
        let s = at(d);
        let want = 2.0f64 / (f64::from(d) * f64::from(d));
        let got = f64::from(s.intensity.r);
        assert!(
            (got - want.min(f64::from(f32::MAX))).abs() <= 1e-5 * want.min(f64::from(f32::MAX)),
            "{d}: {got}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// The six terms

// src/model/shading/ `Terms::to_array` and `Terms::from_array` follow the order of `Terms::NAMES`
// (fails for either replaced by `Default::default()`).
#[test]
fn terms_arrays_follow_the_names() {
    use hall::Terms;
    let a: [Rgb; 6] = core::array::from_fn(|i| Rgb::new(i as f32, 10.0 + i as f32, -1.0));
    let t = Terms::from_array(a);
    assert_eq!(t.specular_reflection_lights, a[0]);
    assert_eq!(t.specular_transmission_lights, a[1]);
    assert_eq!(t.diffuse_lights, a[2]);
    assert_eq!(t.specular_reflection_surfaces, a[3]);
    assert_eq!(t.specular_transmission_surfaces, a[4]);
    assert_eq!(t.ambient, a[5]);
    assert_eq!(t.to_array(), a);
    assert_eq!(Terms::NAMES.len(), 6);
}

#[test]
fn all_six_terms_are_finite_and_nonnegative_at_grazing_view_and_light() {
    let ls = [
        at_cos(0.5),
        at_cos(-0.5),
        Vec3::Z,
        -Vec3::Z,
        Vec3::new(-0.6, 0.0, 0.8),
        Vec3::new(-0.6, 0.0, -0.8),
    ];
    for m in materials() {
        for cv in GRAZING {
            let g = ShadingGeometry::facing(at_cos(cv), Vec3::Z, 1.0, m.ior);
            let mut lights = ls.to_vec();
            for cl in GRAZING {
                lights.push(Vec3::new(-1.0, 0.0, cl).normalize());
                lights.push(Vec3::new(-1.0, 0.0, -cl).normalize());
                lights.push(Vec3::new(0.0, 1.0, cl).normalize());
            }
            for l in lights {
                let t = all_terms(&m, &g, l);
                assert_finite_nonnegative(&t, &format!("{m:?} v·n {cv} l {l}"));
            }
            // A light exactly in the tangent plane contributes nothing (documented).
            let lt = shading::light_terms(&m, &g, &sample(Vec3::Y, Rgb::WHITE));
            assert_eq!(lt, shading::LightTerms::default());
        }
    }
}

// src/model/shading/ `light_terms_with`, `specular_reflection_from_lights_with` and
// `specular_transmission_from_lights_with` (fails for `N·L > 0` → `>=` and `N·L < 0` →
// `<=`). A light exactly on the horizon (N·L = 0) lights neither side:
// every term is zero, though its lobes there are not (a broad highlight, and a Phong-like
// transmitted lobe, which only looks at the refracted ray and L).
#[test]
fn a_light_on_the_horizon_gives_no_terms() {
    use hall::shading::{self, light_terms};
    use hall::{LightSample, ShadingGeometry, TransmissionLobe};
    let mut m = Material::glass();
    (m.n, m.n_t, m.kdr, m.fdr) = (4.0, 4.0, 0.5, Rgb::splat(0.8));
    let mut phong = m;
    phong.transmission_lobe = TransmissionLobe::Phong;
    let mut lit = 0;
    for m in [Material::plastic(Rgb::splat(0.5)), m, phong] {
        for v in [Vec3::Z, Vec3::new(-0.6, 0.0, 0.8), Vec3::new(0.6, 0.0, 0.8)] {
            let g = ShadingGeometry {
                n: Vec3::Z,
                v,
                eta_v: 1.0,
                eta_t: 1.5,
            };
            for l in [Vec3::X, -Vec3::X, Vec3::Y] {
                let sample = |l: Vec3| LightSample {
                    l,
                    distance: 1.0,
                    intensity: Rgb::WHITE,
                };
                let at = |l: Vec3| light_terms(&m, &g, &sample(l));
                let s = [sample(l)];
                let t = light_terms(&m, &g, &s[0]);
                let sums = [
                    shading::specular_reflection_from_lights(&m, &g, &s),
                    shading::specular_transmission_from_lights(&m, &g, &s),
                    shading::diffuse_reflection_from_lights(&m, &g, &s),
                ];
                assert_eq!(sums, [Rgb::BLACK; 3], "{l} seen from {v}: the sums");
                assert_eq!(t.diffuse, Rgb::BLACK, "{l} seen from {v}");
                assert_eq!(t.specular_reflection, Rgb::BLACK, "{l} seen from {v}");
                assert_eq!(t.specular_transmission, Rgb::BLACK, "{l} seen from {v}");
                // A hair above or below the horizon the same light does shade: the test above
                // is about the boundary, not an unlit configuration.
                let up = at((l + 1e-3 * Vec3::Z).normalize());
                let down = at((l - 1e-3 * Vec3::Z).normalize());
                if !(up.specular_reflection + up.diffuse).is_black() {
                    lit += 1;
                }
                if !down.specular_transmission.is_black() {
                    lit += 1;
                }
            }
        }
    }
    assert!(lit >= 10, "{lit}");
}

// ---------------------------------------------------------------------------------------------
// Back faces

#[test]
fn a_back_face_is_shaded_from_the_flipped_normal_where_the_naive_lobe_is_nan() {
    // A ray hitting a sphere from inside sees the outward normal facing away (N·V < 0).
    // Naive: shade with N as given; (N·H)^n of a negative cosine with a non-integral exponent
    // is NaN, and N·L of a light in front comes out negative.
    let n_out = Vec3::Z;
    let v = at_cos(-0.6); // viewer behind the surface
    let l = Vec3::new(-0.8, 0.0, -0.6);
    let h = (v + l).normalize();
    let naive = n_out.dot(h).powf(12.5);
    assert!(naive.is_nan());
    let g = ShadingGeometry::facing(v, n_out, 1.0, 1.52);
    assert!(g.n.dot(v) > 0.0);
    assert_eq!((g.eta_v, g.eta_t), (1.52, 1.0));
    let m = Material {
        n: 12.5,
        ..Material::plastic(Rgb::WHITE)
    };
    let s = LightSample {
        l,
        distance: 1.0,
        intensity: Rgb::WHITE,
    };
    let t = shading::light_terms(&m, &g, &s);
    // The value is the f64 oracle's for the flipped geometry (N toward the viewer, inside the
    // glass looking out).
    let m64 = r::Material64::from_f32(&m);
    let want = r::light_terms(
        &m64,
        g.n.as_dvec3(),
        v.as_dvec3(),
        1.52,
        1.0,
        l.as_dvec3(),
        r::Rgb64::splat(1.0),
    );
    for (got, want) in [
        (t.specular_reflection, want.specular_reflection),
        (t.diffuse, want.diffuse),
        (t.specular_transmission, want.specular_transmission),
    ] {
        for (a, b) in [(got.r, want.r), (got.g, want.g), (got.b, want.b)] {
            assert!(
                (f64::from(a) - b).abs() <= 1e-5 * b.abs().max(1e-3),
                "{a} vs oracle {b}"
            );
        }
    }
    assert!(want.specular_reflection.r > 1e-3 && want.diffuse.r > 1e-3);
}

#[test]
fn lights_on_the_far_side_give_no_reflection_terms() {
    let v = Vec3::new(0.0, 0.6, 0.8);
    for m in materials() {
        for n_out in [Vec3::Z, -Vec3::Z] {
            let g = ShadingGeometry::facing(v, n_out, 1.0, m.ior);
            for l in [
                -g.n,
                Vec3::new(0.0, -0.6, -0.8),
                Vec3::new(0.8, 0.0, -0.6),
                -v,
            ] {
                let l = if l.dot(g.n) > 0.0 { -l } else { l };
                let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
                assert_eq!(t.specular_reflection, Rgb::BLACK, "{m:?} {l}");
                assert_eq!(t.diffuse, Rgb::BLACK, "{m:?} {l}");
                if !m.transmits() {
                    assert_eq!(t, shading::LightTerms::default());
                }
                let lights = [sample(l, Rgb::WHITE)];
                assert_eq!(
                    shading::specular_reflection_from_lights(&m, &g, &lights),
                    Rgb::BLACK
                );
                assert_eq!(
                    shading::diffuse_reflection_from_lights(&m, &g, &lights),
                    Rgb::BLACK
                );
            }
            // And lights on the viewer's side give no transmission term.
            let lights = [
                sample(Vec3::new(0.0, -0.6, 0.8), Rgb::WHITE),
                sample(g.n, Rgb::WHITE),
            ];
            let lights = lights.map(|s| LightSample {
                l: if s.l.dot(g.n) < 0.0 { -s.l } else { s.l },
                ..s
            });
            assert_eq!(
                shading::specular_transmission_from_lights(&m, &g, &lights),
                Rgb::BLACK
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The lobes at exponents 0 and ∞

fn lobe_material(n: f32, phong: bool, phong_t: bool) -> Material {
    Material {
        ksr: 1.0,
        kst: 1.0,
        kdr: 0.0,
        fsr: Fresnel::Constant(Rgb::WHITE),
        fst: Fresnel::Constant(Rgb::WHITE),
        fdr: Rgb::BLACK,
        n,
        n_t: n,
        ior: 1.5,
        specular_lobe: if phong {
            SpecularLobe::Phong
        } else {
            SpecularLobe::HalfVector
        },
        transmission_lobe: if phong_t {
            TransmissionLobe::Phong
        } else {
            TransmissionLobe::HalfVector
        },
        ..Material::default()
    }
}

#[test]
fn exponent_zero_gives_a_flat_lobe_of_one_over_the_lit_hemisphere() {
    let v = at_cos(0.8);
    let g = ShadingGeometry {
        n: Vec3::Z,
        v,
        eta_v: 1.0,
        eta_t: 1.5,
    };
    for phong in [false, true] {
        let m = lobe_material(0.0, phong, phong);
        // Every light on the viewer's side, grazing ones and the one behind the viewer too.
        for cl in [1.0f32, 0.5, 1e-3, 1e-7, f32::MIN_POSITIVE] {
            for l in [
                at_cos(cl),
                Vec3::new(-at_cos(cl).x, 0.0, cl),
                Vec3::new(0.0, 1.0, cl),
            ] {
                let t = shading::light_terms(&m, &g, &sample(l.normalize(), Rgb::WHITE));
                assert_eq!(t.specular_reflection, Rgb::WHITE, "phong {phong}, l {l}");
                assert_eq!(t.specular_transmission, Rgb::BLACK);
            }
        }
        // Lights behind: the Phong-like lobe (T·L)^0 = 1 wherever T exists, the H' lobe 1 where
        // H' exists, 0 where it does not (too far off the refracted ray).
        for l in [
            -Vec3::Z,
            at_cos(-0.9),
            Vec3::new(-0.6, 0.0, -0.8),
            Vec3::new(0.0, 1.0, -1e-3),
        ] {
            let l = l.normalize();
            let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
            assert_eq!(t.specular_reflection, Rgb::BLACK);
            // H' exists where −L·V > min(η)/max(η) = 1/1.5 (optics::transmission_half_vector's
            // documented condition; these lights are far from its edge: −L·V = 0.8, 0.46, 1,
            // 8e-4).
            let h_prime_exists = -f64::from(l.dot(v)) > 1.0 / 1.5;
            let expected = if phong || h_prime_exists {
                Rgb::WHITE
            } else {
                Rgb::BLACK
            };
            assert_eq!(t.specular_transmission, expected, "phong {phong}, l {l}");
        }
        // A light straight on the refracted ray is lit by both lobes.
        let l = refract(v, Vec3::Z, 1.0, 1.5).unwrap();
        let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
        assert_eq!(t.specular_transmission, Rgb::WHITE);
    }
    assert_eq!(specular_power(0.0, 0.0), 1.0);
    assert_eq!(specular_power(-0.5, 0.0), 1.0);
}

#[test]
fn huge_exponent_is_zero_off_peak_and_one_at_the_exact_peak() {
    for n in [1e6f32, f32::MAX, f32::INFINITY] {
        for phong in [false, true] {
            let m = lobe_material(n, phong, phong);
            // Exact peaks: V = L = N gives N·H = R·V = 1 exactly; V = N with L = −N gives H' = −N
            // and T = −N exactly.
            let g = ShadingGeometry {
                n: Vec3::Z,
                v: Vec3::Z,
                eta_v: 1.0,
                eta_t: 1.5,
            };
            let t = shading::light_terms(&m, &g, &sample(Vec3::Z, Rgb::WHITE));
            assert_eq!(t.specular_reflection, Rgb::WHITE, "n {n} phong {phong}");
            let t = shading::light_terms(&m, &g, &sample(-Vec3::Z, Rgb::WHITE));
            assert_eq!(t.specular_transmission, Rgb::WHITE, "n {n} phong {phong}");
            // Off the peak by 0.01 rad or more: (cos 0.005)^1e6 = e^-12.5 ≈ 4e-6; by 0.1: 0.
            for (angle, bound) in [(0.01f32, 1e-5f32), (0.1, 0.0), (1.0, 0.0)] {
                let l = Vec3::new(angle.sin(), 0.0, angle.cos());
                let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
                let x = t.specular_reflection.max_channel();
                assert!(x.is_finite() && (0.0..=bound).contains(&x), "n {n}: {x}");
                let t = shading::light_terms(&m, &g, &sample(-l, Rgb::WHITE));
                let x = t.specular_transmission.max_channel();
                assert!(x.is_finite() && (0.0..=bound).contains(&x), "n {n}: {x}");
            }
        }
    }
    assert_eq!(specular_power(1.0, f32::INFINITY), 1.0);
    assert_eq!(specular_power(0.99999994, f32::INFINITY), 0.0);
    assert_eq!(specular_power(0.5, 1e6), 0.0);
}

// ---------------------------------------------------------------------------------------------
// The ray weights

/// The ray weights share one Fresnel evaluation between Fsr and Fst only when they are the same
/// angle-dependent factor: a dielectric Fsr with a Schlick Fst, and a constant Fsr equal to its
/// Fst, each use Fst's own transmittance (fails for `&&` → `||` and `==` → `!=` in `ray_weights`'
/// test of the shared factor).
#[test]
fn ray_weights_share_fresnel_only_for_the_same_factor() {
    use hall::{ShadingGeometry, shading};
    let v = Vec3::new(0.6, 0.0, 0.8);
    let g = ShadingGeometry::facing(v, Vec3::Z, hall::ior::AIR, hall::ior::GLASS);
    let cos_v = g.n.dot(g.v);
    for (fsr, fst) in [
        (Fresnel::Dielectric, Fresnel::Schlick),
        (
            Fresnel::Constant(Rgb::new(0.3, 0.2, 0.1)),
            Fresnel::Constant(Rgb::new(0.3, 0.2, 0.1)),
        ),
        (Fresnel::Dielectric, Fresnel::Dielectric),
    ] {
        let m = Material {
            ksr: 0.4,
            kst: 0.5,
            fsr,
            fst,
            ..Material::glass()
        };
        let w = shading::ray_weights(&m, &g);
        let want = m.fst.transmittance(cos_v, g.eta_v, g.eta_t) * m.kst;
        assert_eq!(w.transmission, want, "{fsr:?} / {fst:?}");
        let want_r = m.fsr.reflectance(cos_v, g.eta_v, g.eta_t) * m.ksr;
        assert_eq!(w.reflection, want_r, "{fsr:?} / {fst:?}");
    }
}

/// At an index no material or medium can have (0, negative, NaN or infinite, on either side of
/// the surface), glass's combined ray weights are still what `reflection_weight`,
/// `transmission_weight` and `refract` give, bit for bit, at every angle (grazing and normal
/// incidence, either side): no refracted ray, and the same two weights.
#[test]
fn ray_weights_at_an_invalid_index_are_the_separate_functions() {
    use hall::{ShadingGeometry, shading};
    let m = Material {
        tt: Attenuation::None,
        ..Material::glass()
    };
    let bits = |c: Rgb| [c.r, c.g, c.b].map(f32::to_bits);
    for bad in [0.0, -0.0, -1.5, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        for (eta_v, eta_t) in [(bad, hall::ior::GLASS), (hall::ior::AIR, bad), (bad, bad)] {
            for v in [
                Vec3::new(0.6, 0.0, 0.8),
                Vec3::Z,
                Vec3::X,
                Vec3::new(0.0, 0.6, -0.8),
            ] {
                let g = ShadingGeometry {
                    n: Vec3::Z,
                    v,
                    eta_v,
                    eta_t,
                };
                let w = shading::ray_weights(&m, &g);
                let at = format!("η {eta_v} / {eta_t}, V {v}");
                assert_eq!(
                    bits(w.reflection),
                    bits(shading::reflection_weight(&m, &g)),
                    "{at}"
                );
                assert_eq!(
                    bits(w.transmission),
                    bits(shading::transmission_weight(&m, &g)),
                    "{at}"
                );
                assert_eq!(w.refracted, None, "{at}");
                assert_eq!(refract(v, g.n, eta_v, eta_t), None, "{at}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Zero, NaN and infinite input

// src/model/shading/ `specular_reflection_from_surfaces` and `specular_transmission_from_surfaces`
// (fails for `w.is_black() || i.is_black()` → `&&`). A zero weight or a black incoming intensity
// gives exactly black, without evaluating the rest (a NaN distance or intensity from a host
// included: the term whose coefficient is zero costs nothing and says nothing).
#[test]
fn a_zero_surface_term_is_black_whatever_else_comes_in() {
    use hall::ShadingGeometry;
    use hall::shading::{specular_reflection_from_surfaces, specular_transmission_from_surfaces};
    let g = ShadingGeometry {
        n: Vec3::Z,
        v: Vec3::new(0.6, 0.0, 0.8),
        eta_v: 1.0,
        eta_t: 1.5,
    };
    let nan = Rgb::splat(f32::NAN);
    let matte = Material::matte(Rgb::splat(0.5)); // neither reflects nor transmits
    let glass = Material::glass();
    assert_eq!(
        specular_reflection_from_surfaces(&matte, &g, nan, 1.0),
        Rgb::BLACK
    );
    assert_eq!(
        specular_transmission_from_surfaces(&matte, &g, nan, 1.0),
        Rgb::BLACK
    );
    assert_eq!(
        specular_reflection_from_surfaces(&glass, &g, Rgb::BLACK, f32::NAN),
        Rgb::BLACK
    );
    assert_eq!(
        specular_transmission_from_surfaces(&glass, &g, Rgb::BLACK, f32::NAN),
        Rgb::BLACK
    );
    // And with both non-zero the term is there.
    assert!(!specular_transmission_from_surfaces(&glass, &g, Rgb::WHITE, 1.0).is_black());
}

#[test]
fn nan_and_infinite_inputs_to_the_shading_terms() {
    let v = at_cos(0.6);
    for m in materials() {
        let g = ShadingGeometry::facing(v, Vec3::Z, 1.0, m.ior);
        for x in BAD {
            // A light direction holding NaN or infinity has N·L = NaN (0·∞ for N = Z): on
            // neither side of the surface, so it contributes nothing.
            for l in [Vec3::new(x, 0.0, 0.5), Vec3::splat(x)] {
                assert!(g.n.dot(l).is_nan());
                let lt = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
                assert_eq!(lt, shading::LightTerms::default(), "{m:?} {l}");
                let ls = [sample(l, Rgb::WHITE)];
                assert_eq!(
                    shading::shade_local(&m, &g, &ls, &[], Rgb::BLACK),
                    Terms::default()
                );
            }
            // A NaN intensity comes out NaN where the light reaches (it went in).
            let lt = shading::light_terms(
                &m,
                &g,
                &sample(Vec3::new(0.0, -0.6, 0.8), Rgb::splat(f32::NAN)),
            );
            if m.diffuse() {
                assert!(lt.diffuse.r.is_nan());
            }
            // A black light costs nothing, whatever the geometry.
            let lt = shading::light_terms(&m, &g, &sample(Vec3::splat(x), Rgb::BLACK));
            assert_eq!(lt, shading::LightTerms::default());
        }
        // The from-surfaces terms: a NaN distance through a real attenuation is NaN (documented
        // on Attenuation), an infinite one is the limit; Attenuation::None ignores the distance.
        let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, m.ior);
        let st = shading::specular_transmission_from_surfaces(&m, &g, Rgb::WHITE, f32::NAN);
        if m.transmits() {
            assert_eq!(st.r.is_nan(), !matches!(m.tt, Attenuation::None), "{m:?}");
        } else {
            assert_eq!(st, Rgb::BLACK);
        }
        let sr = shading::specular_reflection_from_surfaces(&m, &g, Rgb::WHITE, f32::NAN);
        if matches!(m.tr, Attenuation::None) {
            assert!(sr.is_finite() && sr.min_channel() >= 0.0, "{m:?}");
        }
        let sr = shading::specular_reflection_from_surfaces(&m, &g, Rgb::WHITE, f32::INFINITY);
        assert!(sr.is_finite() && sr.min_channel() >= 0.0);
        // Ambient: NaN in, NaN out (unless the material has no diffuse part).
        let a = shading::ambient(&m, Rgb::splat(f32::NAN));
        assert_eq!(a.r.is_nan(), m.diffuse(), "{m:?}");
        // Viewer direction holding NaN: the traced-ray weights of an angle-dependent Fresnel
        // are NaN (it went in); no light term turns NaN from a finite light.
        let g = ShadingGeometry {
            v: Vec3::splat(f32::NAN),
            ..g
        };
        let w = shading::reflection_weight(&m, &g);
        if m.reflects() && m.fsr.depends_on_angle() {
            assert!(w.r.is_nan(), "{m:?}: {w:?}");
        }
    }
}
