//! Bad input during a trace, through C beside the Rust tracer: a bad primary ray, a bad hit
//! (on the primary ray or on a shadow ray of hall's occlusion walk) and a bad callback answer
//! (a transmittance, a background color, a return value outside the contract) make
//! `hall_trace`, `hall_trace_batch` and `hall_trace_colors` fail with the Rust tracer's problem,
//! ray kind and depth for the same ray, or, for what Rust cannot express, the detail and field
//! the header gives; `hall_trace` writes nothing and a batch writes each ray's failure.
//!
//! The twins are tests/common/c_twins.rs. `cargo test -p hall-tools --test ffi_trace_problems`.

mod common;
use common::c_host::c_ray;
use common::c_twins::*;
use common::scenes::DefaultWalk;
use core::ffi::c_void;
use hall::ffi::*;
use hall::shapes;
use hall::{
    Hit, Light, Lights, Material, Materials, Offset, Problem, Ray, RayKind, Rgb, Scene, Settings,
    TraceError, Tracer, Vec3,
};

/// Where every primary ray here starts, and its direction: straight down onto the floor.
const O: Vec3 = Vec3::new(0.0, 2.0, 0.0);
const DOWN: Vec3 = Vec3::new(0.0, -1.0, 0.0);

/// The floor's light, above it.
fn light() -> Light {
    Light::point(Vec3::new(0.0, 5.0, 0.0), Rgb::WHITE)
}

/// A bad primary ray (a NaN origin, a zero or an infinite direction) fails `hall_trace` with
/// the Rust tracer's problem, before any callback, writing nothing.
#[test]
fn bad_primary_rays_give_the_rust_problem() {
    let tracer = Tracer::new(Settings::default()).unwrap();
    let rust = DefaultWalk(&shapes::default_scene(1.0).0);
    let ct = new_tracer(None).2.unwrap();
    let cs = new_scene(&miss_desc(&[], &[])).2.unwrap();
    for (o, dir) in [
        (Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Z),
        (Vec3::ZERO, Vec3::ZERO),
        (Vec3::ZERO, Vec3::new(0.0, f32::INFINITY, 0.0)),
    ] {
        let e = tracer.trace(&rust, o, dir).unwrap_err();
        let (st, err, out) = trace(&ct, &cs, &c_ray(o, dir), unwritten());
        assert_eq!(st, hall_status::InvalidArgument, "{o} {dir}");
        assert_eq!(err, c_error(&e), "{o} {dir}");
        assert!(bytes(&out) == bytes(&unwritten()), "{o} {dir}");
    }
}

// ---------------------------------------------------------------------------------------------
// Bad hits.

/// Which ray gets the bad hit: the primary ray, or the shadow rays of the default occlusion
/// walk (the primary ray then gets a good hit, lit by one light).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Via {
    Primary,
    ShadowWalk,
}
/// A host whose primary ray hits a matte floor at the origin and whose shadow rays (walked
/// with closest hits) meet an opaque occluder halfway to the light, one of them spoiled by
/// `spoil`.
#[derive(Clone, Copy)]
struct BadHost {
    via: Via,
    spoil: fn(&mut hall_hit, &hall_ray),
}

impl BadHost {
    fn answer(&self, ray: &hall_ray) -> Option<hall_hit> {
        let up = hall_vec3 {
            x: 0.0,
            y: 1.0,
            z: 0.0,
        };
        let mut h = match ray.kind {
            0 => hall_hit {
                t: 2.0,
                point: hall_vec3::default(),
                geometric_normal: up,
                shading_normal: up,
                ..hall_hit::default()
            },
            3 => hall_hit {
                t: 1.0,
                point: hall_vec3 {
                    x: 0.0,
                    y: 1.0,
                    z: 0.0,
                },
                geometric_normal: hall_vec3 {
                    x: 0.0,
                    y: -1.0,
                    z: 0.0,
                },
                shading_normal: hall_vec3 {
                    x: 0.0,
                    y: -1.0,
                    z: 0.0,
                },
                ..hall_hit::default()
            },
            _ => return None,
        };
        let target = match self.via {
            Via::Primary => 0,
            Via::ShadowWalk => 3,
        };
        if ray.kind == target {
            (self.spoil)(&mut h, ray);
        }
        Some(h)
    }
}

unsafe extern "C" fn bad_intersect(
    user: *mut c_void,
    ray: *const hall_ray,
    hit: *mut hall_hit,
) -> i32 {
    // SAFETY: `user` is the BadHost the test passed; `ray` and `hit` are valid during the call.
    let (host, ray) = unsafe { (&*(user as *const BadHost), &*ray) };
    match host.answer(ray) {
        Some(h) => {
            // SAFETY: valid during the call.
            unsafe { hit.write(h) };
            1
        }
        None => 0,
    }
}

/// The Rust twin of a [`BadHost`] scene (no occlusion of its own: hall's walk).
struct BadScene {
    host: BadHost,
    materials: Materials,
    lights: Lights,
}

impl Scene for BadScene {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let c = hall_ray {
            origin: ray.origin.into(),
            direction: ray.direction.into(),
            t_max: ray.t_max,
            kind: ray.kind as u32,
            depth: ray.depth,
            primary: 0,
        };
        // A hit Rust cannot express (an unknown flag bit, a reserved word set) is a miss here;
        // its case says so.
        self.host.answer(&c).and_then(|h| rust_hit(&h).ok())
    }
    fn materials(&self) -> &Materials {
        &self.materials
    }
    fn lights(&self) -> &Lights {
        &self.lights
    }
    fn ambient(&self) -> Rgb {
        Rgb::splat(0.1)
    }
}

/// The floor's materials (matte, and plastic; an index of 2 is past the table).
fn floor_materials() -> Materials {
    Materials::new(vec![
        Material::matte(Rgb::splat(0.6)),
        Material::plastic(Rgb::new(0.2, 0.3, 0.9)),
    ])
    .unwrap()
}

impl BadHost {
    /// The C scene over this host (which must outlive it): the floor's tables, no occlusion
    /// callback (hall's walk), an ambient light of 0.1.
    fn c_scene(&self) -> CScene {
        let mats = common::c_host::c_materials(&floor_materials());
        let lights = [hall_light::from(&light())];
        let d = desc(
            self as *const BadHost as *mut c_void,
            Some(bad_intersect),
            None,
            None,
            &mats,
            &lights,
            Rgb::splat(0.1).into(),
            hall_rgb::default(),
        );
        new_scene(&d).2.unwrap()
    }

    /// The Rust twin of [`BadHost::c_scene`].
    fn twin(self) -> BadScene {
        BadScene {
            host: self,
            materials: floor_materials(),
            lights: Lights::new(vec![light()]).unwrap(),
        }
    }
}

/// The bad hits: (what, how the hit is spoiled, the detail C reports, whether only a shadow
/// ray can meet it).
#[allow(clippy::type_complexity)]
const BAD_HITS: [(&str, fn(&mut hall_hit, &hall_ray), hall_detail, bool); 21] = [
    ("t = 0", |h, _| h.t = 0.0, hall_detail::HitDistance, false),
    ("t = -1", |h, _| h.t = -1.0, hall_detail::HitDistance, false),
    (
        "t = NaN",
        |h, _| h.t = f32::NAN,
        hall_detail::HitDistance,
        false,
    ),
    (
        "t = inf",
        |h, _| h.t = f32::INFINITY,
        hall_detail::HitDistance,
        false,
    ),
    (
        "t > t_max",
        |h, r| h.t = r.t_max * 2.0,
        hall_detail::HitBeyondTMax,
        true,
    ),
    (
        "NaN point",
        |h, _| h.point.y = f32::NAN,
        hall_detail::HitPoint,
        false,
    ),
    (
        "error NaN",
        |h, _| h.error = f32::NAN,
        hall_detail::HitErrorBound,
        false,
    ),
    (
        "error -1",
        |h, _| h.error = -1.0,
        hall_detail::HitErrorBound,
        false,
    ),
    (
        "error inf",
        |h, _| h.error = f32::INFINITY,
        hall_detail::HitErrorBound,
        false,
    ),
    (
        "zero geometric normal",
        |h, _| h.geometric_normal = hall_vec3::default(),
        hall_detail::GeometricNormal,
        false,
    ),
    (
        "NaN geometric normal",
        |h, _| h.geometric_normal.x = f32::NAN,
        hall_detail::GeometricNormal,
        false,
    ),
    (
        "zero shading normal",
        |h, _| h.shading_normal = hall_vec3::default(),
        hall_detail::ShadingNormal,
        false,
    ),
    (
        "NaN shading normal",
        |h, _| h.shading_normal.z = f32::NAN,
        hall_detail::ShadingNormal,
        false,
    ),
    (
        "material out of range",
        |h, _| h.material = 2,
        hall_detail::MaterialId,
        false,
    ),
    (
        "material u32::MAX",
        |h, _| h.material = u32::MAX,
        hall_detail::MaterialId,
        false,
    ),
    (
        "NaN diffuse",
        |h, _| {
            h.flags = hall_hit_flag::Diffuse as u32;
            h.diffuse = hall_rgb {
                r: 0.5,
                g: f32::NAN,
                b: 0.5,
            }
        },
        hall_detail::DiffuseOverride,
        false,
    ),
    (
        "negative diffuse",
        |h, _| {
            h.flags = hall_hit_flag::Diffuse as u32;
            h.diffuse = hall_rgb {
                r: 0.5,
                g: 0.5,
                b: -0.25,
            }
        },
        hall_detail::DiffuseOverride,
        false,
    ),
    (
        "unknown flag bit",
        |h, _| h.flags = 1 << 7,
        hall_detail::HitFlags,
        false,
    ),
    (
        "unknown flag bit with the diffuse one",
        |h, _| {
            h.flags = 1 | 1 << 31;
            h.diffuse = hall_rgb {
                r: 0.5,
                g: 0.5,
                b: 0.5,
            }
        },
        hall_detail::HitFlags,
        false,
    ),
    (
        "a reserved word set",
        |h, _| h.reserved[0] = 1,
        hall_detail::Reserved,
        false,
    ),
    (
        "the last reserved word set",
        |h, _| h.reserved[3] = u32::MAX,
        hall_detail::Reserved,
        false,
    ),
];

/// Unspoiled, the floor traces the same through C and Rust, whichever ray [`Via`] names: lit
/// through one shadow ray, every byte of the result Rust's.
#[test]
fn the_unspoiled_floor_traces_as_in_rust() {
    let tracer = Tracer::new(Settings::default()).unwrap();
    let ct = new_tracer(None).2.unwrap();
    for via in [Via::Primary, Via::ShadowWalk] {
        let host = BadHost {
            via,
            spoil: |_, _| {},
        };
        let cs = host.c_scene();
        let t = tracer.trace(&host.twin(), O, DOWN).unwrap();
        assert_eq!(
            t.counters.shadow, 1,
            "the floor is lit through one shadow ray"
        );
        let (st, _, out) = trace(&ct, &cs, &c_ray(O, DOWN), hall_trace_result::default());
        assert_eq!(st, hall_status::Ok);
        assert!(bytes(&out) == bytes(&c_result(&t)));
    }
}

/// Each of [`BAD_HITS`], on the primary ray or on a shadow ray of hall's walk: `hall_trace`
/// fails with the Rust tracer's problem, ray kind and depth (for a flag bit or a reserved word,
/// which Rust cannot express, the header's detail and field) and writes nothing; a batch and
/// the colors call report it for the ray, with its failure as the ray's result.
#[test]
fn bad_hits_give_the_rust_problem_for_the_same_ray() {
    let tracer = Tracer::new(Settings::default()).unwrap();
    let ct = new_tracer(None).2.unwrap();
    let ray = c_ray(O, DOWN);
    for (name, spoil, problem, shadow_only) in BAD_HITS {
        for via in [Via::Primary, Via::ShadowWalk] {
            if shadow_only && via == Via::Primary {
                continue;
            }
            let ctx = format!("{name} via {via:?}");
            let host = BadHost { via, spoil };
            let cs = host.c_scene();
            let kind = match via {
                Via::Primary => RayKind::Primary,
                Via::ShadowWalk => RayKind::Shadow,
            };
            // Rust: the same problem, ray kind and depth (a flag bit or a reserved word has no
            // Rust form: then the header's field).
            let want = match problem.problem() {
                Some(_) => {
                    let e = tracer.trace(&host.twin(), O, DOWN).unwrap_err();
                    let TraceError::InvalidHit { problem: p, .. } = e else {
                        panic!("{ctx}: {e:?}");
                    };
                    assert_eq!(hall_detail::from(p), problem, "{ctx}");
                    assert_eq!(
                        e,
                        TraceError::InvalidHit {
                            problem: p,
                            kind,
                            depth: 0
                        },
                        "{ctx}"
                    );
                    c_error(&e)
                }
                None => {
                    let field = match problem {
                        hall_detail::HitFlags => hall_field::HitFlags,
                        _ => hall_field::HitReserved,
                    };
                    hall_error {
                        ray_kind: kind as u32,
                        ..error(
                            hall_status::InvalidHit,
                            Some(Detail::from(problem).at(field)),
                        )
                    }
                }
            };
            let (st, err, out) = trace(&ct, &cs, &ray, unwritten());
            assert_eq!(
                (st, err),
                (hall_status::InvalidHit, want),
                "{ctx}: hall_trace"
            );
            assert!(
                bytes(&out) == bytes(&unwritten()),
                "{ctx}: a failed hall_trace wrote its output"
            );
            let (st, err, results) = trace_batch(&ct, &cs, &[ray], unwritten());
            assert_eq!(st, hall_status::RaysFailed, "{ctx}");
            assert_eq!(err, hall_error { index: 0, ..want }, "{ctx}");
            assert!(
                bytes(&results[0]) == bytes(&c_failure(&want)),
                "{ctx}: {:?}",
                results[0]
            );
            let (st, err, colors, statuses) = trace_colors(&ct, &cs, &[ray]);
            assert_eq!(st, hall_status::RaysFailed, "{ctx}");
            assert_eq!(err, hall_error { index: 0, ..want }, "{ctx}");
            assert_eq!(
                (colors[0], statuses[0]),
                (hall_rgb::default(), hall_status::InvalidHit),
                "{ctx}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Bad callback answers.

/// A host whose primary ray hits the lit floor of [`BadHost`] and whose occlusion callback
/// or background callback answers `answer` (with return value `rc`).
#[derive(Clone, Copy)]
struct AnswerHost {
    rc: i32,
    answer: hall_rgb,
    /// The intersect callback's return value for the primary ray (1: the floor).
    hit_rc: i32,
}

unsafe extern "C" fn answer_intersect(
    user: *mut c_void,
    ray: *const hall_ray,
    hit: *mut hall_hit,
) -> i32 {
    // SAFETY: `user` is the AnswerHost the test passed; `ray` and `hit` are valid during the call.
    let (host, ray) = unsafe { (&*(user as *const AnswerHost), &*ray) };
    if ray.kind != 0 {
        return 0;
    }
    let up = hall_vec3 {
        x: 0.0,
        y: 1.0,
        z: 0.0,
    };
    // SAFETY: valid during the call.
    unsafe {
        hit.write(hall_hit {
            t: 2.0,
            geometric_normal: up,
            shading_normal: up,
            ..hall_hit::default()
        })
    };
    host.hit_rc
}

unsafe extern "C" fn answer_occlusion(
    user: *mut c_void,
    _ray: *const hall_ray,
    t: *mut hall_rgb,
) -> i32 {
    // SAFETY: as above.
    let host = unsafe { &*(user as *const AnswerHost) };
    // SAFETY: valid during the call.
    unsafe { t.write(host.answer) };
    host.rc
}

unsafe extern "C" fn answer_background(user: *mut c_void, _d: hall_vec3, out: *mut hall_rgb) {
    // SAFETY: as above.
    let host = unsafe { &*(user as *const AnswerHost) };
    // SAFETY: valid during the call.
    unsafe { out.write(host.answer) };
}

/// The Rust twin of an [`AnswerHost`] scene whose callbacks keep their contract: `occlusion`
/// answers as the callback does; `background` answers `answer`.
struct AnswerScene {
    host: AnswerHost,
    materials: Materials,
    lights: Lights,
    hit: bool,
}

impl Scene for AnswerScene {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        (self.hit && ray.kind == RayKind::Primary).then(|| Hit::new(2.0, Vec3::ZERO, Vec3::Y, 0))
    }
    fn occlusion(&self, _ray: &Ray, _offset: Offset) -> Result<Rgb, Problem> {
        assert_eq!(
            self.host.rc, 0,
            "a return value outside the contract has no Rust form"
        );
        Ok(self.host.answer.into())
    }
    fn materials(&self) -> &Materials {
        &self.materials
    }
    fn lights(&self) -> &Lights {
        &self.lights
    }
    fn background(&self, _d: Vec3) -> Rgb {
        self.host.answer.into()
    }
}

/// The matte floor's one material, as the answer scenes have it.
fn answer_materials() -> Materials {
    Materials::new(vec![Material::matte(Rgb::splat(0.6))]).unwrap()
}

/// The Rust tracer's error on `host`'s twin, which must be `problem` on a ray of `kind` at
/// depth 0, as C reports it.
fn rust_error(what: &str, host: AnswerHost, problem: Problem, kind: RayKind) -> hall_error {
    let twin = AnswerScene {
        host,
        materials: answer_materials(),
        lights: Lights::new(vec![light()]).unwrap(),
        hit: host.hit_rc == 1,
    };
    let e = Tracer::new(Settings::default())
        .unwrap()
        .trace(&twin, O, DOWN)
        .unwrap_err();
    assert_eq!(
        e,
        TraceError::InvalidHit {
            problem,
            kind,
            depth: 0
        },
        "{what}"
    );
    c_error(&e)
}

/// The C error for a callback return value outside the contract on a ray of `kind`: a
/// negative one is the host's failure, any other the detail `HALL_DETAIL_CALLBACK_RESULT`.
fn contract_error(rc: i32, kind: RayKind) -> hall_error {
    let e = if rc < 0 {
        error(hall_status::CallbackFailed, None)
    } else {
        error(
            hall_status::InvalidHit,
            Some(hall_detail::CallbackResult.into()),
        )
    };
    hall_error {
        ray_kind: kind as u32,
        ..e
    }
}

/// `host` behind C, with its occlusion callback (`occlusion`) or its background callback:
/// `hall_trace` fails with `want` and writes nothing, and a batch of two of the ray fails with
/// it at index 0, each ray's result its failure.
fn assert_fails_with(what: &str, host: AnswerHost, occlusion: bool, want: hall_error) {
    let mats = common::c_host::c_materials(&answer_materials());
    let lights = [hall_light::from(&light())];
    let d = desc(
        &host as *const AnswerHost as *mut c_void,
        Some(answer_intersect),
        if occlusion {
            Some(answer_occlusion)
        } else {
            None
        },
        if occlusion {
            None
        } else {
            Some(answer_background)
        },
        &mats,
        &lights,
        hall_rgb::default(),
        hall_rgb::default(),
    );
    let cs = new_scene(&d).2.unwrap();
    let ct = new_tracer(None).2.unwrap();
    let ray = c_ray(O, DOWN);
    let (st, err, out) = trace(&ct, &cs, &ray, unwritten());
    assert_eq!((st, err), (want.status, want), "{what}");
    assert!(bytes(&out) == bytes(&unwritten()), "{what}");
    let (st, err, results) = trace_batch(&ct, &cs, &[ray, ray], unwritten());
    assert_eq!(st, hall_status::RaysFailed, "{what}");
    assert_eq!(err, hall_error { index: 0, ..want }, "{what}");
    for r in &results {
        assert!(bytes(r) == bytes(&c_failure(&want)), "{what}: {r:?}");
    }
}

const fn rgb(r: f32, g: f32, b: f32) -> hall_rgb {
    hall_rgb { r, g, b }
}

/// A NaN, negative or infinite transmittance from the occlusion callback fails the shadow ray
/// with the Rust tracer's `Problem::Transmittance`.
#[test]
fn bad_transmittance_gives_the_rust_problem_on_the_shadow_ray() {
    for (what, answer) in [
        ("NaN transmittance", rgb(1.0, f32::NAN, 1.0)),
        ("negative transmittance", rgb(1.0, 1.0, -0.5)),
        ("infinite transmittance", rgb(f32::INFINITY, 1.0, 1.0)),
    ] {
        let host = AnswerHost {
            rc: 0,
            answer,
            hit_rc: 1,
        };
        let want = rust_error(what, host, Problem::Transmittance, RayKind::Shadow);
        assert_fails_with(what, host, true, want);
    }
}

/// An occlusion callback returning neither 0 nor a negative value fails the shadow ray with
/// `HALL_DETAIL_CALLBACK_RESULT` (no Rust form: the C contract alone).
#[test]
fn occlusion_return_values_outside_the_contract_fail_the_shadow_ray() {
    for rc in [1, 7] {
        let host = AnswerHost {
            rc,
            answer: rgb(1.0, 1.0, 1.0),
            hit_rc: 1,
        };
        let what = format!("occlusion returns {rc}");
        assert_fails_with(&what, host, true, contract_error(rc, RayKind::Shadow));
    }
}

/// A NaN, negative or infinite color from the background callback fails the primary ray that
/// escaped with the Rust tracer's `Problem::Background`.
#[test]
fn bad_background_gives_the_rust_problem_on_the_primary_ray() {
    for (what, answer) in [
        ("NaN background", rgb(f32::NAN, 0.0, 0.0)),
        ("negative background", rgb(0.0, -1.0, 0.0)),
        ("infinite background", rgb(0.0, 0.0, f32::INFINITY)),
    ] {
        let host = AnswerHost {
            rc: 0,
            answer,
            hit_rc: 0,
        };
        let want = rust_error(what, host, Problem::Background, RayKind::Primary);
        assert_fails_with(what, host, false, want);
    }
}

/// An intersect callback returning neither 0 nor 1 fails the primary ray: a negative value as
/// the host's failure (`HALL_STATUS_CALLBACK_FAILED`), any other with
/// `HALL_DETAIL_CALLBACK_RESULT` (no Rust form: the C contract alone).
#[test]
fn intersect_return_values_outside_the_contract_fail_the_primary_ray() {
    for hit_rc in [2, i32::MAX, -1] {
        let host = AnswerHost {
            rc: 0,
            answer: rgb(1.0, 1.0, 1.0),
            hit_rc,
        };
        let what = format!("intersect returns {hit_rc}");
        let want = contract_error(hit_rc, RayKind::Primary);
        assert_fails_with(&what, host, true, want);
    }
}
