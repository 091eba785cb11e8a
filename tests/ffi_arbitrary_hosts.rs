//! Traces through C scene callbacks that answer anything (any hit fields, return values,
//! transmittances and background colors), with any settings, tables and environment, beside the
//! Rust tracer on the Rust twin of the same host: `hall_tracer_new` and `hall_scene_new` accept
//! what Rust accepts and reject the rest with the Rust problem for the same entry, and
//! `hall_trace`, `hall_trace_batch` and `hall_trace_colors` give the Rust trace's every byte,
//! or its error with the output untouched; no panic escapes (one would abort this process).
//!
//! The twins are tests/common/c_twins.rs. `cargo test -p hall-tools --test ffi_arbitrary_hosts`
//! (built by the `tools` package, which has proptest); under Miri the property runs a handful
//! of cases.

mod common;
#[path = "common/strategies.rs"]
mod strategies;
use common::c_twins::*;
use core::cell::Cell;
use core::ffi::c_void;
use hall::ffi::*;
use hall::scene::occlusion_by_closest_hit;
use hall::{
    HallShader, Hit, Light, Lights, Material, Materials, Offset, PhongShader, Problem, Ray, Rgb,
    Scene, Settings, Trace, TraceError, Tracer, Vec3,
};
use proptest::prelude::*;
use strategies::*;

/// The Rust twin of a `hall_tracer`: the tracer of the shader the C settings chose.
enum RustTracer {
    Hall(Tracer<HallShader>),
    Phong(Tracer<PhongShader>),
}

impl RustTracer {
    fn new(s: Settings, shader: u32) -> Self {
        match shader {
            0 => Self::Hall(Tracer::new(s).expect("valid settings")),
            _ => Self::Phong(Tracer::phong(s).expect("valid settings")),
        }
    }
    fn trace<S: Scene + ?Sized>(&self, s: &S, o: Vec3, d: Vec3) -> Result<Trace, TraceError> {
        match self {
            Self::Hall(t) => t.trace(s, o, d),
            Self::Phong(t) => t.trace(s, o, d),
        }
    }
    fn trace_color<S: Scene + ?Sized>(&self, s: &S, o: Vec3, d: Vec3) -> Result<Rgb, TraceError> {
        match self {
            Self::Hall(t) => t.trace_color(s, o, d).map(|c| c.color),
            Self::Phong(t) => t.trace_color(s, o, d).map(|c| c.color),
        }
    }
}

/// What the Rust-implemented host callbacks return: one hit, whatever its fields, for every ray
/// that starts far away (z > 5) and is shallow in the tree (depth ≤ 4, so a tree of reflecting
/// and transmitting hits stays small); a miss for every other ray.
#[derive(Clone, Copy, Debug)]
struct FakeHost {
    hit: Option<hall_hit>,
    rc: i32,
    occlusion: Option<(i32, hall_rgb)>,
    background: Option<hall_rgb>,
}

impl FakeHost {
    /// The intersect callback's return value and hit for a ray from `origin_z` at `depth`.
    fn answer(&self, origin_z: f32, depth: u32) -> (i32, Option<hall_hit>) {
        match self.hit {
            Some(h) if origin_z > 5.0 && depth <= 4 => (self.rc, Some(h)),
            Some(_) => (0, None),
            None => (self.rc, None),
        }
    }
}

unsafe extern "C" fn fake_intersect(
    user: *mut c_void,
    ray: *const hall_ray,
    hit: *mut hall_hit,
) -> i32 {
    // SAFETY: `user` is the FakeHost the test passed; `ray` and `hit` are valid during the call.
    let (host, ray) = unsafe { (&*(user as *const FakeHost), &*ray) };
    let (rc, h) = host.answer(ray.origin.z, ray.depth);
    if let Some(h) = h {
        // SAFETY: valid during the call.
        unsafe { hit.write(h) };
    }
    rc
}

unsafe extern "C" fn fake_occlusion(
    user: *mut c_void,
    _ray: *const hall_ray,
    t: *mut hall_rgb,
) -> i32 {
    // SAFETY: as above.
    let host = unsafe { &*(user as *const FakeHost) };
    let (rc, c) = host.occlusion.unwrap();
    // SAFETY: valid during the call.
    unsafe { t.write(c) };
    rc
}

unsafe extern "C" fn fake_background(user: *mut c_void, _d: hall_vec3, out: *mut hall_rgb) {
    // SAFETY: as above.
    let host = unsafe { &*(user as *const FakeHost) };
    // SAFETY: valid during the call.
    unsafe { out.write(host.background.unwrap()) };
}

/// The Rust twin of a C scene over a [`FakeHost`]: the same answers to the same rays, and the
/// C layer's rule for what the tracer cannot see (a callback's return value, an unknown flag
/// bit): the first such failure wins, and every later callback answers a miss, black or the
/// background, so the trace ends quickly.
struct Twin<'a> {
    host: &'a FakeHost,
    materials: Materials,
    lights: Lights,
    ambient: Rgb,
    background: Rgb,
    latched: Cell<Option<hall_error>>,
}

impl Twin<'_> {
    fn latch(&self, status: hall_status, detail: Option<Detail>, ray: &Ray) {
        if self.latched.get().is_none() {
            self.latched.set(Some(hall_error {
                ray_kind: ray.kind as u32,
                depth: ray.depth,
                ..error(status, detail)
            }));
        }
    }

    /// What the C side reports for one primary ray traced by `f`.
    fn run<T>(&self, f: impl FnOnce() -> Result<T, TraceError>) -> Result<T, hall_error> {
        self.latched.set(None);
        let r = f();
        match self.latched.get() {
            Some(e) => Err(e),
            None => r.map_err(|e| c_error(&e)),
        }
    }
}

impl Scene for Twin<'_> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        if self.latched.get().is_some() {
            return None;
        }
        let (rc, h) = self.host.answer(ray.origin.z, ray.depth);
        match rc {
            0 => None,
            1 => match rust_hit(&h.unwrap_or_default()) {
                Ok(h) => Some(h),
                Err(p) => {
                    self.latch(hall_status::InvalidHit, Some(p), ray);
                    None
                }
            },
            x if x < 0 => {
                self.latch(hall_status::CallbackFailed, None, ray);
                None
            }
            _ => {
                self.latch(
                    hall_status::InvalidHit,
                    Some(hall_detail::CallbackResult.into()),
                    ray,
                );
                None
            }
        }
    }

    fn occlusion(&self, ray: &Ray, offset: Offset) -> Result<Rgb, Problem> {
        if self.latched.get().is_some() {
            return Ok(Rgb::BLACK);
        }
        match self.host.occlusion {
            None => occlusion_by_closest_hit(self, ray, offset),
            Some((0, c)) => Ok(c.into()),
            Some((x, _)) if x < 0 => {
                self.latch(hall_status::CallbackFailed, None, ray);
                Ok(Rgb::BLACK)
            }
            // Latched, as the C layer latches it: no Rust `Problem` names it.
            Some(_) => {
                self.latch(
                    hall_status::InvalidHit,
                    Some(hall_detail::CallbackResult.into()),
                    ray,
                );
                Ok(Rgb::BLACK)
            }
        }
    }

    fn materials(&self) -> &Materials {
        &self.materials
    }

    fn lights(&self) -> &Lights {
        &self.lights
    }

    fn ambient(&self) -> Rgb {
        self.ambient
    }

    fn background(&self, _direction: Vec3) -> Rgb {
        match self.host.background {
            Some(_) if self.latched.get().is_some() => Rgb::BLACK,
            Some(c) => c.into(),
            None => self.background,
        }
    }
}

/// A hit: arbitrary fields, or plausible ones (each field usually valid, the point sometimes
/// far away so that secondary and shadow rays hit again).
fn any_hit() -> impl Strategy<Value = hall_hit> {
    let plausible_f32 = |lo: f32, hi: f32| prop_oneof![6 => lo..hi, 1 => any_f32()];
    let plausible_vec3 = move |lo: f32, hi: f32| {
        (
            plausible_f32(lo, hi),
            plausible_f32(lo, hi),
            plausible_f32(lo, hi),
        )
            .prop_map(|(x, y, z)| hall_vec3 { x, y, z })
    };
    let fields = prop_oneof![
        1 => (any_f32(), any_vec3(), any_vec3(), any_vec3()),
        3 => (plausible_f32(1e-3, 20.0), plausible_vec3(-8.0, 8.0), plausible_vec3(-1.0, 1.0), plausible_vec3(-1.0, 1.0)),
    ];
    (
        fields,
        prop_oneof![3 => Just(0u32), 3 => 0u32..3, 1 => any::<u32>()],
        prop_oneof![2 => Just(0.0f32), 2 => 0.0f32..1e-3, 1 => any_f32()],
        prop_oneof![4 => Just(0u32), 4 => Just(1u32), 1 => any::<u32>()],
        prop_oneof![3 => mostly_good_rgb(), 1 => any_rgb()],
    )
        .prop_map(
            |((t, point, ng, ns), material, error, flags, diffuse)| hall_hit {
                t,
                point,
                geometric_normal: ng,
                shading_normal: ns,
                material,
                error,
                flags,
                diffuse,
                reserved: [0; 4],
            },
        )
}

/// A material: a preset, or one with arbitrary edits.
fn some_material() -> impl Strategy<Value = hall_material> {
    prop_oneof![
        2 => (0u32..8, mostly_good_rgb()).prop_map(|(preset, c)| {
            let mut m = hall_material::default();
            // SAFETY: `m` is writable.
            let st = unsafe { hall_material_preset(preset, c, &mut m) };
            if st != hall_status::Ok {
                // SAFETY: as above; a valid color.
                unsafe { hall_material_preset(preset, hall_rgb::default(), &mut m) };
            }
            m
        }),
        1 => any_material(),
    ]
}

/// A light: arbitrary, or usually valid.
fn some_light() -> impl Strategy<Value = hall_light> {
    prop_oneof![
        1 => any_light(),
        2 => (0u32..2, (-8.0f32..8.0, -8.0f32..8.0, -8.0f32..8.0), mostly_good_rgb(), 0u32..2).prop_map(
            |(kind, (x, y, z), intensity, falloff)| hall_light { kind, vector: hall_vec3 { x, y, z }, intensity, falloff },
        ),
    ]
}

/// A primary ray's origin or direction: usually finite and modest, sometimes anything.
fn some_vec3() -> impl Strategy<Value = hall_vec3> {
    prop_oneof![
        4 => (-4.0f32..4.0, -4.0f32..4.0, -4.0f32..4.0).prop_map(|(x, y, z)| hall_vec3 { x, y, z }),
        1 => any_vec3(),
    ]
}

fn any_settings() -> impl Strategy<Value = hall_settings> {
    (
        (0u32..40, any_f32(), small_enum(), any_f32()),
        (
            small_enum(),
            small_enum(),
            any_f32(),
            prop_oneof![
                4 => Just(hall::settings::DEFAULT_LIGHT_EPSILON),
                2 => Just(0.0f32),
                2 => 0.0f32..0.01,
                1 => any_f32(),
            ],
        ),
        prop_oneof![
            6 => Just(hall_attenuation::default()),
            1 => (small_enum(), any_rgb()).prop_map(|(kind, value)| hall_attenuation { kind: kind % 4, value }),
        ],
        prop_oneof![
            8 => Just(size_of::<hall_settings>() as u32),
            1 => Just(0u32),
            1 => any::<u32>(),
        ],
    )
        .prop_map(
            |((max_depth, epsilon, offset, fixed), (bottom, shader, ior, light), attenuation, size)| {
                let mut s = hall_settings::defaults();
                s.size = size;
                s.max_depth = max_depth;
                if epsilon.is_nan() || epsilon > 0.5 {
                    s.epsilon = epsilon;
                }
                s.offset = offset % 3;
                s.fixed_offset = fixed;
                s.bottom = bottom % 4;
                s.shader = shader % 3;
                if ior < 0.0 || ior.is_nan() {
                    s.outside_ior = ior;
                }
                s.outside_attenuation = attenuation;
                s.light_epsilon = light;
                s
            },
        )
}

/// What the C side reports for the primary rays `rays` of one batch, from the Rust twin: each
/// ray's own result, until a callback reports failure (that ray and every later one then fail
/// with it, untraced); and the batch's status and error.
fn twin_batch(
    rt: &RustTracer,
    twin: &Twin<'_>,
    rays: &[hall_ray],
) -> (hall_status, hall_error, Vec<hall_trace_result>) {
    let mut stopped: Option<hall_error> = None;
    let mut first: Option<hall_error> = None;
    let mut out = Vec::new();
    for (i, r) in rays.iter().enumerate() {
        let res = match stopped {
            Some(e) => Err(e),
            None => twin.run(|| rt.trace(twin, r.origin.into(), r.direction.into())),
        };
        match res {
            Ok(t) => out.push(c_result(&t)),
            Err(e) => {
                out.push(c_failure(&e));
                if first.is_none() {
                    // The first failed ray, with its own status.
                    first = Some(hall_error {
                        index: i as u64,
                        ..e
                    });
                }
                if e.status == hall_status::CallbackFailed {
                    stopped = Some(e);
                }
            }
        }
    }
    match first {
        None => (hall_status::Ok, NO_ERROR, out),
        Some(e) => (hall_status::RaysFailed, e, out),
    }
}

proptest! {
    #![proptest_config(config(5000))]

    /// One primary ray through a [`FakeHost`] with arbitrary settings, tables and environment:
    /// the tracer and the scene are accepted or rejected as Rust accepts or rejects them (a
    /// rejected one is replaced by the defaults or the valid entries alone); the ray through
    /// `hall_trace` is the Rust trace, every byte, or its error with nothing written; between
    /// two good rays in a batch it gets the same result, a callback failure stops the batch,
    /// and `hall_trace_colors` gives the batch's colors and statuses bit for bit.
    #[test]
    fn traces_never_panic_and_match_the_rust_tracer(
        hit in any_hit(), rc in prop_oneof![8 => Just(1), 1 => Just(0), 1 => Just(-1), 1 => Just(7)],
        occ in proptest::option::of((prop_oneof![Just(0), Just(-3), Just(2)], any_rgb())),
        background_fn in proptest::option::of(mostly_good_rgb()),
        settings in any_settings(),
        origin in some_vec3(), dir in some_vec3(),
        mats in proptest::collection::vec(some_material(), 0..4),
        lights in proptest::collection::vec(some_light(), 0..3),
        ambient in mostly_good_rgb(), background in mostly_good_rgb(),
    ) {
        // The tracer: C and Rust accept the same settings, and reject the rest with the same
        // problem. A rejected tracer is replaced by the defaults.
        let (st, err, tracer) = new_tracer(Some(&settings));
        let (rs, shader) = match rust_settings(&settings) {
            Ok(s) => {
                prop_assert_eq!(st, hall_status::Ok);
                prop_assert_eq!(err, NO_ERROR);
                s
            }
            Err(p) => {
                prop_assert_eq!(st, hall_status::InvalidArgument);
                prop_assert_eq!(err, error(hall_status::InvalidArgument, Some(p)));
                (Settings::default(), 0)
            }
        };
        let tracer = match tracer {
            Some(t) => t,
            None => new_tracer(None).2.expect("the default settings are valid"),
        };
        let rt = RustTracer::new(rs, shader);

        // The scene: hall_scene_new rejects it for its first bad entry, in the header's order,
        // with that entry's own check; the valid entries alone then make a scene.
        let host = FakeHost { hit: Some(hit), rc, occlusion: occ, background: background_fn };
        let user = &host as *const FakeHost as *mut c_void;
        let occlusion: hall_occlusion_fn = if occ.is_some() { Some(fake_occlusion) } else { None };
        let bg: hall_background_fn = if background_fn.is_some() { Some(fake_background) } else { None };
        let d = desc(user, Some(fake_intersect), occlusion, bg, &mats, &lights, ambient, background);
        let (st, err, scene) = new_scene(&d);
        let good_color = |c: hall_rgb| { let c = Rgb::from(c); c.is_finite() && c.min_channel() >= 0.0 };
        let expected = if !good_color(ambient) {
            Some(error(hall_status::InvalidArgument, Some(Problem::Ambient.into())))
        } else if !good_color(background) {
            Some(error(hall_status::InvalidArgument, Some(Problem::Background.into())))
        } else if let Some((i, p)) = mats.iter().enumerate().find_map(|(i, m)| rust_material(m).err().map(|p| (i, p))) {
            Some(hall_error { index: i as u64, ..error(hall_status::InvalidMaterial, Some(p)) })
        } else if let Some((i, p)) = lights.iter().enumerate().find_map(|(i, l)| rust_light(l).err().map(|p| (i, p))) {
            Some(hall_error { index: i as u64, ..error(hall_status::InvalidArgument, Some(p)) })
        } else {
            None
        };
        prop_assert_eq!(err, expected.unwrap_or(NO_ERROR));
        prop_assert_eq!(st, err.status);
        let rmats: Vec<Material> = mats.iter().filter_map(|m| rust_material(m).ok()).collect();
        let rlights: Vec<Light> = lights.iter().filter_map(|l| rust_light(l).ok()).collect();
        let (ambient, background) = (
            if good_color(ambient) { ambient } else { hall_rgb::default() },
            if good_color(background) { background } else { hall_rgb::default() },
        );
        let scene = match scene {
            Some(s) => s,
            None => {
                let cm: Vec<hall_material> = mats.iter().copied().filter(|m| rust_material(m).is_ok()).collect();
                let cl: Vec<hall_light> = lights.iter().copied().filter(|l| rust_light(l).is_ok()).collect();
                let d = desc(user, Some(fake_intersect), occlusion, bg, &cm, &cl, ambient, background);
                let (st, err, s) = new_scene(&d);
                prop_assert_eq!((st, err), (hall_status::Ok, NO_ERROR));
                s.unwrap()
            }
        };
        // SAFETY: a live scene.
        let scene_bytes = unsafe { hall_scene_bytes(scene.0) };
        prop_assert!(scene_bytes >= rmats.len() * size_of::<Material>() + rlights.len() * size_of::<Light>());
        let twin = Twin {
            host: &host,
            materials: Materials::new(rmats).unwrap(),
            lights: Lights::new(rlights).unwrap(),
            ambient: ambient.into(),
            background: background.into(),
            latched: Cell::new(None),
        };

        // One ray: the C result is the Rust trace's, every byte, or its error.
        let ray = hall_ray { origin: hall_vec3 { x: origin.x, y: origin.y, z: 10.0 }, direction: dir, t_max: f32::INFINITY, ..hall_ray::default() };
        // The padding (`reserved`) starts as garbage: a written result has it 0.
        let sentinel = hall_trace_result { color: hall_rgb { r: 5.0, g: 5.0, b: 5.0 }, reserved: [0xABAB_ABAB; 3], ..hall_trace_result::default() };
        let (st, err, out) = trace(&tracer, &scene, &ray, sentinel);
        prop_assert!(st != hall_status::Panic);
        let (o, dv) = (Vec3::from(ray.origin), Vec3::from(ray.direction));
        match twin.run(|| rt.trace(&twin, o, dv)) {
            Ok(t) => {
                prop_assert_eq!(st, hall_status::Ok);
                prop_assert_eq!(err, NO_ERROR);
                let want = c_result(&t);
                prop_assert!(bytes(&out) == bytes(&want), "c {out:?}\nrust {want:?}");
                let c = out.color;
                prop_assert!(!c.r.is_nan() && !c.g.is_nan() && !c.b.is_nan(), "{out:?}");
                prop_assert_eq!(out.counters.primary, 1);
                prop_assert_eq!(out.reserved, [0; 3]);
                // The color alone is the same, bit for bit.
                let color = twin.run(|| rt.trace_color(&twin, o, dv)).unwrap();
                prop_assert_eq!(rgb_bits(color.into()), rgb_bits(out.color));
            }
            Err(e) => {
                prop_assert_eq!(st, e.status);
                prop_assert_eq!(err, e);
                prop_assert!(bytes(&out) == bytes(&sentinel), "a failed hall_trace wrote {out:?}");
            }
        }

        // The same ray in a batch of three between two good rays: every ray gets its own
        // result, the call the first failure.
        let good = hall_ray { origin: hall_vec3 { x: 0.0, y: 0.0, z: 10.0 }, direction: hall_vec3 { x: 0.0, y: 0.0, z: -1.0 }, t_max: f32::INFINITY, ..hall_ray::default() };
        let rays = [good, ray, good];
        let (bst, berr, results) = trace_batch(&tracer, &scene, &rays, sentinel);
        let (want_st, want_err, want) = twin_batch(&rt, &twin, &rays);
        prop_assert_eq!(bst, want_st);
        prop_assert_eq!(berr, want_err);
        for (i, (r, w)) in results.iter().zip(&want).enumerate() {
            prop_assert!(bytes(r) == bytes(w), "result {i}: c {r:?}\nrust {w:?}");
            prop_assert_eq!(r.reserved, [0; 3], "every byte of every result is written");
            if r.status != hall_status::Ok {
                prop_assert_eq!(r.color, hall_rgb::default());
            }
        }
        if results[0].status == hall_status::CallbackFailed {
            // A callback failure stops the batch: every later ray reports it.
            prop_assert!(results.iter().all(|r| r.status == hall_status::CallbackFailed));
        } else {
            prop_assert!(bytes(&results[1]) == bytes(&match st {
                hall_status::Ok => out,
                _ => c_failure(&err),
            }), "a ray's result in a batch is its result alone");
        }
        // The colors alone: the batch's colors and statuses, bit for bit.
        let (cst, cerr, colors, statuses) = trace_colors(&tracer, &scene, &rays);
        prop_assert_eq!((cst, cerr), (bst, berr));
        for i in 0..3 {
            prop_assert_eq!(rgb_bits(colors[i]), rgb_bits(results[i].color));
            prop_assert_eq!(statuses[i], results[i].status);
        }
    }
}
