// host.cpp: hall from C++17, C ABI version 2. Calls every layer of the C ABI (the helpers,
// materials and lights, local shading, the prepared tracer and scene over a tiny world whose
// callbacks are static member functions, one-ray, batch and colors-only tracing, per-hit diffuse
// colors, the errors with their details, status and detail strings, the versions), checks the
// results and the struct layouts, and exits non-zero on any mismatch. hall_tracer and
// hall_scene are owned by hall.hpp's hall::tracer and hall::scene (the optional C++17 wrapper
// over hall.h), whose exceptions, results, spans and initialisers are checked too
// (cpp_wrapper()).
//
// Build (see README.md):
//   c++ -std=c++17 -Iinclude examples/c/host.cpp target/release/libhall.a -lpthread -ldl -lm

#include "hall.hpp"  // includes hall.h

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

// The layouts hall's Rust side asserts too (src/ffi).
static_assert(sizeof(hall_vec3) == 12, "hall_vec3");
static_assert(sizeof(hall_rgb) == 12, "hall_rgb");
static_assert(sizeof(hall_fresnel) == 40, "hall_fresnel");
static_assert(sizeof(hall_attenuation) == 16, "hall_attenuation");
static_assert(sizeof(hall_material) == 156, "hall_material");
static_assert(sizeof(hall_light) == 32, "hall_light");
static_assert(sizeof(hall_ray) == 40, "hall_ray");
static_assert(sizeof(hall_hit) == 80, "hall_hit");
static_assert(sizeof(hall_settings) == 68, "hall_settings");
static_assert(sizeof(hall_error) == 40, "hall_error");
static_assert(alignof(hall_error) == 8, "hall_error alignment");
static_assert(sizeof(hall_counters) == 104, "hall_counters");
static_assert(alignof(hall_counters) == 8, "hall_counters alignment");
static_assert(sizeof(hall_trace_result) == 344, "hall_trace_result");
static_assert(sizeof(hall_terms) == 84, "hall_terms");
static_assert(sizeof(hall_shading_geometry) == 32, "hall_shading_geometry");
static_assert(sizeof(hall_status) == 4, "hall_status");
// Where ABI 1's new fields sit.
static_assert(offsetof(hall_hit, flags) == 48 && offsetof(hall_hit, diffuse) == 52, "hall_hit");
static_assert(offsetof(hall_trace_result, first_distance) == 296, "hall_trace_result AOVs");
static_assert(offsetof(hall_trace_result, status) == 316, "hall_trace_result status");
static_assert(sizeof(void *) != 8 || sizeof(hall_scene_desc) == 104, "hall_scene_desc (LP64)");

namespace {

int g_passed = 0;
int g_failed = 0;

void check(bool ok, const char *what, int line) {
    if (ok) {
        ++g_passed;
    } else {
        ++g_failed;
        std::fprintf(stderr, "host.cpp:%d: check failed: %s\n", line, what);
    }
}
#define CHECK(cond) check((cond), #cond, __LINE__)

bool near(float a, float b, float tol = 1e-5f) { return std::fabs(a - b) <= tol; }
bool near(hall_vec3 a, hall_vec3 b, float tol = 1e-5f) {
    return near(a.x, b.x, tol) && near(a.y, b.y, tol) && near(a.z, b.z, tol);
}
bool near(hall_rgb a, hall_rgb b, float tol = 1e-5f) {
    return near(a.r, b.r, tol) && near(a.g, b.g, tol) && near(a.b, b.b, tol);
}
float length(hall_vec3 v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
float dot(hall_vec3 a, hall_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
bool positive(hall_rgb c) { return c.r > 0.0f && c.g > 0.0f && c.b > 0.0f; }
bool black(hall_rgb c) { return c.r == 0.0f && c.g == 0.0f && c.b == 0.0f; }
bool same(hall_rgb a, hall_rgb b) { return std::memcmp(&a, &b, sizeof a) == 0; }
std::string detail(uint32_t d) { return hall_detail_str(d); }

// --- Owners for hall's two prepared objects (hall.hpp) -----------------------------------------

using Tracer = hall::tracer;
using Scene = hall::scene;

// A tracer from `settings` (nullptr: the defaults), or an empty owner with *err filled.
Tracer make_tracer(const hall_settings *settings, hall_error *err = nullptr) {
    hall::result<Tracer> t = hall::tracer::make(settings);
    if (err) {
        *err = t.error();
    }
    return t ? std::move(t).value() : Tracer::adopt(nullptr);
}

Scene make_scene(const hall_scene_desc &desc, hall_error *err = nullptr) {
    hall::result<Scene> s = hall::scene::make(desc);
    if (err) {
        *err = s.error();
    }
    return s ? std::move(s).value() : Scene::adopt(nullptr);
}

// kind, depth, primary: filled by hall for the callbacks, ignored here.
hall_ray make_ray(hall_vec3 origin, hall_vec3 direction) { return hall::ray(origin, direction); }

hall_light point_light(hall_vec3 position, hall_rgb intensity) {
    return hall::point_light(position, intensity);
}

// --- A tiny world -------------------------------------------------------------------------------

// How a OneSphere misbehaves, on purpose.
struct SphereOptions {
    bool textured = false;        // give every hit the diffuse color `diffuse`
    hall_rgb diffuse{0, 0, 0};    //
    uint32_t extra_flags = 0;     // OR these into the hit's flags (unknown bits: invalid)
    long fail_from_primary = -1;  // return -1 for primary rays of this batch index and later
    bool bad_shadow = false;      // answer shadow rays with a negative transmittance
};

// A unit sphere at the origin over one material, as a C++ class: hall sees only the static
// member functions and `this` as user_data.
class OneSphere {
  public:
    using Options = SphereOptions;

    explicit OneSphere(const hall_material &m, Options o = Options{})
        : material_(m), options_(o), light_(point_light({0.0f, 0.0f, 10.0f}, {1, 1, 1})) {}

    hall_scene_desc desc() {
        hall_scene_desc d{};
        d.size = sizeof d;
        d.reserved = 0;
        d.user_data = this;
        d.intersect = &OneSphere::intersect;
        d.occlusion = &OneSphere::occlusion;
        d.background_fn = &OneSphere::background;
        d.materials = &material_;
        d.material_count = 1;
        d.lights = &light_;
        d.light_count = 1;
        d.ambient = {0.1f, 0.1f, 0.1f};
        d.background = {0.0f, 0.0f, 0.0f};
        return d;
    }

    // What the callbacks saw (single-threaded here; a threaded host would use atomics).
    long calls = 0;
    long dirty_hits = 0;        // hits not zeroed by hall before the call
    unsigned kinds_seen = 0;    // bit k: a ray of hall_ray_kind k was seen
    uint32_t deepest = 0;       // the deepest ray depth seen
    uint32_t last_primary = 0;  // ray->primary of the last call

  private:
    // The callbacks must not throw or unwind into hall: nothing here throws.
    static int32_t intersect(void *user_data, const hall_ray *ray, hall_hit *hit) noexcept {
        auto *self = static_cast<OneSphere *>(user_data);
        self->saw(*ray);
        static const hall_hit zero{};
        if (std::memcmp(hit, &zero, sizeof zero) != 0) {
            ++self->dirty_hits;
        }
        const Options &o = self->options_;
        if (o.fail_from_primary >= 0 && ray->primary >= o.fail_from_primary) {
            return -1;  // "my BVH is gone": HALL_STATUS_CALLBACK_FAILED
        }
        float t;
        if (!sphere(*ray, &t)) {
            return 0;
        }
        hall_vec3 p{ray->origin.x + t * ray->direction.x, ray->origin.y + t * ray->direction.y,
                    ray->origin.z + t * ray->direction.z};
        float inv = 1.0f / length(p);
        hall_vec3 n{p.x * inv, p.y * inv, p.z * inv};
        // Reprojected onto the unit sphere; error 0: unknown, hall derives a bound from the ray.
        *hit = hall::hit(t, n, n, 0);
        if (o.textured) {
            hit->flags = HALL_HIT_FLAG_DIFFUSE;  // this point's color, instead of material fdr
            hit->diffuse = o.diffuse;
        }
        hit->flags |= o.extra_flags;
        return 1;
    }

    static int32_t occlusion(void *user_data, const hall_ray *ray, hall_rgb *tr) noexcept {
        auto *self = static_cast<OneSphere *>(user_data);
        self->saw(*ray);
        if (self->options_.bad_shadow) {
            *tr = {-1.0f, 0.0f, 0.0f};
            return 0;
        }
        float t;
        bool blocked = sphere(*ray, &t);  // the sphere is opaque
        *tr = blocked ? hall_rgb{0.0f, 0.0f, 0.0f} : hall_rgb{1.0f, 1.0f, 1.0f};
        return 0;
    }

    static void background(void *, hall_vec3 d, hall_rgb *radiance) noexcept {
        *radiance = {0.2f, 0.3f, d.y >= 0.0f ? 0.5f : 0.4f};
    }

    void saw(const hall_ray &r) {
        ++calls;
        if (r.kind < 32) {
            kinds_seen |= 1u << r.kind;
        }
        if (r.depth > deepest) {
            deepest = r.depth;
        }
        last_primary = r.primary;
    }

    // The nearest t in (0, t_max) where the ray meets the unit sphere.
    static bool sphere(const hall_ray &r, float *t) {
        float b = dot(r.origin, r.direction);
        float c = dot(r.origin, r.origin) - 1.0f;
        float disc = b * b - c;
        if (!(disc >= 0.0f)) {
            return false;
        }
        float s = std::sqrt(disc);
        float t0 = -b - s, t1 = -b + s;
        float tt = t0 > 0.0f ? t0 : t1;
        if (tt > 0.0f && tt < r.t_max) {
            *t = tt;
            return true;
        }
        return false;
    }

    hall_material material_;
    Options options_;
    hall_light light_;
};

hall_material preset(uint32_t p, hall_rgb color = {1, 1, 1}) {
    hall_material m{};
    CHECK(hall_material_preset(p, color, &m) == HALL_STATUS_OK);
    return m;
}

// --- The layers ---------------------------------------------------------------------------------

void versions() {
    CHECK(hall_abi_version() == HALL_ABI_VERSION);
    std::string want = std::to_string(HALL_VERSION_MAJOR) + "." +
                       std::to_string(HALL_VERSION_MINOR) + "." +
                       std::to_string(HALL_VERSION_PATCH);
    CHECK(want == hall_version());
}

void helpers() {
    const hall_vec3 z{0.0f, 0.0f, 1.0f}, x{1.0f, 0.0f, 0.0f};
    hall_vec3 h = hall_half_vector(z, x);
    CHECK(near(h, {0.70710678f, 0.0f, 0.70710678f}));
    CHECK(near(length(h), 1.0f));
    // The inputs are normalized first: any lengths give the same H.
    CHECK(near(hall_half_vector({0.0f, 0.0f, 3.0f}, {0.5f, 0.0f, 0.0f}), h));
    // No half vector: the zero vector.
    CHECK(near(hall_half_vector(z, {0.0f, 0.0f, -1.0f}), {0, 0, 0}));
    CHECK(near(hall_half_vector(z, {0.0f, 0.0f, 0.0f}), {0, 0, 0}));

    hall_vec3 r = hall_reflect({0.6f, 0.0f, 0.8f}, {0.0f, 0.0f, 2.0f});
    CHECK(near(r, {-0.6f, 0.0f, 0.8f}));

    hall_vec3 t{};
    CHECK(hall_refract(z, z, 1.0f, 1.5f, &t));
    CHECK(near(t, {0.0f, 0.0f, -1.0f}));
    // Snell: sin θt = sin θi · ηi/ηt.
    hall_vec3 v{0.6f, 0.0f, 0.8f};
    CHECK(hall_refract(v, z, 1.0f, 1.5f, &t));
    CHECK(near(t.x, -0.6f / 1.5f) && t.z < 0.0f && near(length(t), 1.0f));
    // Total internal reflection from the dense side at a grazing angle: false, t untouched.
    hall_vec3 before = t;
    CHECK(!hall_refract({0.99f, 0.0f, 0.141f}, z, 1.5f, 1.0f, &t));
    CHECK(std::memcmp(&t, &before, sizeof t) == 0);

    hall_vec3 ht{};
    CHECK(hall_transmission_half_vector(z, {0.0f, 0.0f, -1.0f}, 1.0f, 1.5f, &ht));
    CHECK(near(ht, {0.0f, 0.0f, -1.0f}));
    CHECK(!hall_transmission_half_vector(z, {0.0f, 0.0f, -1.0f}, 1.0f, 1.0f, &ht));

    CHECK(near(hall_fresnel_dielectric(1.0f, 1.0f, 1.5f), 0.04f));
    CHECK(hall_fresnel_dielectric(0.1f, 1.5f, 1.0f) == 1.0f);  // TIR
    CHECK(near(hall_fresnel_schlick(1.0f, 0.04f), 0.04f));
    CHECK(near(hall_fresnel_schlick(0.0f, 0.04f), 1.0f));
    CHECK(near(hall_fresnel_schlick_dielectric(1.0f, 1.0f, 1.5f), 0.04f));
    float eta = 0.18f, k = 3.42f;
    float f0 = ((eta - 1) * (eta - 1) + k * k) / ((eta + 1) * (eta + 1) + k * k);
    CHECK(near(hall_fresnel_conductor(1.0f, 1.0f, eta, k), f0, 1e-4f));

    uint8_t px[3] = {1, 2, 3};
    hall_rgb_to_srgb8({0.0f, 1.0f, 0.5f}, px);
    CHECK(px[0] == 0 && px[1] == 255 && px[2] == 188);
    hall_rgb_to_srgb8({2.0f, -1.0f, 0.0031308f * 0.5f}, px);
    CHECK(px[0] == 255 && px[1] == 0 && px[2] == 5);  // clipped, clipped, linear segment
}

void materials_lights_and_shading() {
    const uint32_t presets[] = {HALL_PRESET_MATTE,  HALL_PRESET_PLASTIC, HALL_PRESET_MIRROR,
                                HALL_PRESET_GLASS,  HALL_PRESET_WATER,   HALL_PRESET_DIAMOND,
                                HALL_PRESET_GOLD,   HALL_PRESET_ALUMINIUM};
    for (uint32_t p : presets) {
        hall_material m = preset(p, {0.5f, 0.5f, 0.5f});
        hall_error err{};
        CHECK(hall_material_validate(&m, &err) == HALL_STATUS_OK);
        CHECK(err.status == HALL_STATUS_OK && err.detail == 0);
        CHECK(hall_material_validate(&m, nullptr) == HALL_STATUS_OK);  // the detail is optional
    }
    hall_material glass = preset(HALL_PRESET_GLASS);
    CHECK(near(glass.ior, HALL_IOR_GLASS) && glass.kst > 0.0f);
    CHECK(glass.fst.kind == HALL_FRESNEL_KIND_DIELECTRIC);
    hall_material matte = preset(HALL_PRESET_MATTE);
    CHECK(matte.kdr == 1.0f && matte.ksr == 0.0f && matte.kst == 0.0f);

    // A bad material: the status and, in the hall_error, which check failed.
    {
        hall_error err{};
        hall_material bad = matte;
        bad.kdr = -1.0f;
        CHECK(hall_material_validate(&bad, &err) == HALL_STATUS_INVALID_MATERIAL);
        CHECK(err.status == HALL_STATUS_INVALID_MATERIAL);
        CHECK(err.detail == HALL_DETAIL_MATERIAL_COEFFICIENT);
        bad = matte;
        bad.fsr.kind = 99;
        CHECK(hall_material_validate(&bad, &err) == HALL_STATUS_INVALID_MATERIAL);
        CHECK(err.detail == HALL_DETAIL_MATERIAL_VALUE);
        CHECK(hall_material_validate(nullptr, &err) == HALL_STATUS_NULL_ARGUMENT);
        CHECK(err.detail == 0);
    }

    // Lights are checked the same way.
    {
        hall_error err{};
        hall_light l = point_light({0, 0, 10}, {1, 1, 1});
        CHECK(hall_light_validate(&l, &err) == HALL_STATUS_OK);
        l.vector.y = NAN;
        CHECK(hall_light_validate(&l, &err) == HALL_STATUS_INVALID_ARGUMENT);
        CHECK(err.detail == HALL_DETAIL_LIGHT_POSITION);
        l = point_light({0, 0, 10}, {1, -1, 1});
        CHECK(hall_light_validate(&l, &err) == HALL_STATUS_INVALID_ARGUMENT);
        CHECK(err.detail == HALL_DETAIL_LIGHT_INTENSITY);
        l = point_light({0, 0, 10}, {1, 1, 1});
        l.kind = 7;
        CHECK(hall_light_validate(&l, &err) == HALL_STATUS_INVALID_ARGUMENT);
        CHECK(err.detail == HALL_DETAIL_LIGHT_VALUE);
        hall_light sun{};
        sun.kind = HALL_LIGHT_KIND_DIRECTIONAL;  // direction zero: no light
        sun.intensity = {1, 1, 1};
        CHECK(hall_light_validate(&sun, &err) == HALL_STATUS_INVALID_ARGUMENT);
        CHECK(err.detail == HALL_DETAIL_LIGHT_DIRECTION);
    }

    // A viewer inside the surface: N flips toward it and the indices swap.
    hall_shading_geometry g{};
    CHECK(hall_shading_geometry_facing({0, 0, 1}, {0, 0, -3}, 1.0f, 1.5f, &g) ==
          HALL_STATUS_OK);
    CHECK(near(g.n, {0, 0, 1}) && near(g.v, {0, 0, 1}));
    CHECK(g.eta_v == 1.5f && g.eta_t == 1.0f);

    // Matte white lit head-on by a white light, ambient 0.1: diffuse 1, ambient 0.1.
    CHECK(hall_shading_geometry_facing({0, 0, 1}, {0, 0, 1}, 1.0f, 1.5f, &g) == HALL_STATUS_OK);
    hall_light light = point_light({0.0f, 0.0f, 10.0f}, {1.0f, 1.0f, 1.0f});
    hall_terms terms{};
    CHECK(hall_shade_local(&matte, &g, {0, 0, 0}, &light, 1, nullptr, {0.1f, 0.1f, 0.1f},
                           &terms) == HALL_STATUS_OK);
    CHECK(near(terms.diffuse_lights, {1, 1, 1}));
    CHECK(near(terms.ambient, {0.1f, 0.1f, 0.1f}));
    CHECK(near(terms.total, {1.1f, 1.1f, 1.1f}));
    // Half the light gets through a filter: half the diffuse term.
    hall_rgb vis{0.5f, 0.5f, 0.5f};
    CHECK(hall_shade_local(&matte, &g, {0, 0, 0}, &light, 1, &vis, {0, 0, 0}, &terms) ==
          HALL_STATUS_OK);
    CHECK(near(terms.total, {0.5f, 0.5f, 0.5f}));

    hall_rgb filter{};
    CHECK(hall_shadow_filter(&glass, -1.0f, 1, &filter) == HALL_STATUS_OK);  // entering
    // kst·(1 − F) at normal incidence, F = ((1.52 − 1)/(1.52 + 1))² ≈ 0.0426.
    CHECK(near(filter, {0.9574f, 0.9574f, 0.9574f}, 1e-3f));
    CHECK(hall_shadow_filter(&glass, 1.0f, 0, &filter) == HALL_STATUS_OK);  // leaving
    CHECK(near(filter, {0.9574f, 0.9574f, 0.9574f}, 1e-3f));
    CHECK(hall_shadow_filter(&matte, -1.0f, 1, &filter) == HALL_STATUS_OK);
    CHECK(near(filter, {0, 0, 0}));
    // `entering` is 0 or 1, nothing else; *out untouched on failure.
    hall_rgb kept = filter;
    CHECK(hall_shadow_filter(&glass, -1.0f, 2, &filter) == HALL_STATUS_INVALID_ARGUMENT);
    CHECK(same(filter, kept));
}

void settings_and_tracers() {
    hall_settings settings;
    CHECK(hall_settings_init(&settings, sizeof settings) == HALL_STATUS_OK);
    CHECK(settings.size == sizeof(hall_settings));
    CHECK(settings.bands == 12 && settings.light_epsilon == HALL_DEFAULT_LIGHT_EPSILON);
    CHECK(settings.max_depth == 12 && settings.offset == HALL_OFFSET_ROBUST);
    CHECK(settings.bottom == HALL_BOTTOM_BLACK && settings.shader == HALL_SHADER_HALL);
    CHECK(near(settings.outside_ior, HALL_IOR_AIR));

    hall_error err{};
    CHECK(bool(make_tracer(&settings, &err)) && err.status == HALL_STATUS_OK);
    CHECK(bool(make_tracer(nullptr)));  // NULL settings: the defaults
    hall_settings zeroed{};                  // size 0: the defaults too
    CHECK(bool(make_tracer(&zeroed)));

    // Rejected settings: no tracer, and the detail says why.
    hall_settings bad = settings;
    bad.size = sizeof(hall_settings) + 4;  // a host built against another hall.h
    CHECK(!make_tracer(&bad, &err));
    CHECK(err.status == HALL_STATUS_INVALID_ARGUMENT && err.detail == HALL_DETAIL_STRUCT_SIZE);
    bad = settings;
    bad.epsilon = -1.0f;
    CHECK(!make_tracer(&bad, &err) && err.detail == HALL_DETAIL_EPSILON);
    bad = settings;
    bad.shader = 9;
    CHECK(!make_tracer(&bad, &err) && err.detail == HALL_DETAIL_SETTINGS_VALUE);
    bad = settings;
    bad.outside_ior = -1.0f;
    CHECK(!make_tracer(&bad, &err) && err.detail == HALL_DETAIL_OUTSIDE_INDEX);
    hall_tracer *raw = nullptr;
    CHECK(hall_tracer_new(&settings, nullptr, &err) == HALL_STATUS_NULL_ARGUMENT);
    CHECK(hall_tracer_new(&bad, &raw, nullptr) == HALL_STATUS_INVALID_ARGUMENT && !raw);
    hall_tracer_free(nullptr);  // ignored
    hall_scene_free(nullptr);
}

void scenes() {
    hall_material matte = preset(HALL_PRESET_MATTE);
    OneSphere world(matte);
    hall_error err{};
    Scene scene = make_scene(world.desc(), &err);
    CHECK(scene && err.status == HALL_STATUS_OK);
    CHECK(hall_scene_bytes(scene.get()) > 0 && hall_scene_bytes(nullptr) == 0);

    // A bad table entry: the scene is refused, and err.index says which entry.
    hall_material table[3] = {matte, matte, matte};
    table[1].ksr = NAN;
    hall_scene_desc d = world.desc();
    d.materials = table;
    d.material_count = 3;
    CHECK(!make_scene(d, &err));
    CHECK(err.status == HALL_STATUS_INVALID_MATERIAL);
    CHECK(err.detail == HALL_DETAIL_MATERIAL_COEFFICIENT && err.index == 1);

    hall_light lights[2] = {point_light({0, 0, 10}, {1, 1, 1}), point_light({0, 0, 10}, {1, 1, 1})};
    lights[1].falloff = 5;
    d = world.desc();
    d.lights = lights;
    d.light_count = 2;
    CHECK(!make_scene(d, &err));
    CHECK(err.status == HALL_STATUS_INVALID_ARGUMENT);
    CHECK(err.detail == HALL_DETAIL_LIGHT_VALUE && err.index == 1);

    d = world.desc();
    d.ambient = {0.1f, INFINITY, 0.1f};
    CHECK(!make_scene(d, &err) && err.detail == HALL_DETAIL_AMBIENT);
    d = world.desc();
    d.size = 0;  // not allowed here: a scene has no defaults
    CHECK(!make_scene(d, &err) && err.detail == HALL_DETAIL_STRUCT_SIZE);
    d = world.desc();
    d.intersect = nullptr;
    CHECK(!make_scene(d, &err) && err.status == HALL_STATUS_NULL_ARGUMENT);

    // hall copied the table: the host's arrays may go once the scene is made.
    hall_material scratch = matte;
    d = world.desc();
    d.materials = &scratch;
    Scene copied = make_scene(d);
    scratch.kdr = -5.0f;  // too late to matter
    Tracer tracer = make_tracer(nullptr);
    hall_ray ray = make_ray({0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, -1.0f});
    hall_trace_result a{}, b{};
    CHECK(hall_trace(tracer.get(), copied.get(), &ray, &a, nullptr) == HALL_STATUS_OK);
    CHECK(hall_trace(tracer.get(), scene.get(), &ray, &b, nullptr) == HALL_STATUS_OK);
    CHECK(same(a.color, b.color));
}

void tracing() {
    Tracer tracer = make_tracer(nullptr);
    hall_material matte = preset(HALL_PRESET_MATTE);
    OneSphere world(matte);
    Scene scene = make_scene(world.desc());
    CHECK(tracer && scene);
    hall_error err{};

    // Head-on at the lit pole: diffuse 1 (N·L = 1) plus ambient 0.1.
    hall_ray ray = make_ray({0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, -2.0f});
    hall_trace_result hit{};
    CHECK(hall_trace(tracer.get(), scene.get(), &ray, &hit, &err) == HALL_STATUS_OK);
    CHECK(err.status == HALL_STATUS_OK && err.index == UINT64_MAX);
    CHECK(hit.status == HALL_STATUS_OK && hit.detail == 0);
    CHECK(near(hit.color, {1.1f, 1.1f, 1.1f}, 1e-4f));
    CHECK(near(hit.first_hit.diffuse_lights, {1, 1, 1}, 1e-4f));
    CHECK(hit.counters.primary == 1 && hit.counters.shadow == 1 && hit.counters.nodes == 1);
    CHECK(hit.counters.reflection == 0 && hit.counters.transmission == 0);
    // The first-hit outputs (AOVs): a depth, a normal and a material id pass.
    CHECK(near(hit.first_distance, 4.0f, 1e-5f));
    CHECK(near(hit.first_normal, {0, 0, 1}));
    CHECK(hit.first_material == 0);
    CHECK(hit.reserved[0] == 0 && hit.reserved[1] == 0 && hit.reserved[2] == 0);
    // What the callbacks were told: a primary ray and a shadow ray at depth 0, zeroed hits.
    CHECK(world.kinds_seen == ((1u << HALL_RAY_KIND_PRIMARY) | (1u << HALL_RAY_KIND_SHADOW)));
    CHECK(world.deepest == 0 && world.dirty_hits == 0);

    // A miss sees the background callback's sky.
    hall_ray up = make_ray({0.0f, 0.0f, 5.0f}, {0.0f, 1.0f, 0.0f});
    hall_trace_result miss{};
    CHECK(hall_trace(tracer.get(), scene.get(), &up, &miss, &err) == HALL_STATUS_OK);
    CHECK(near(miss.color, {0.2f, 0.3f, 0.5f}) && near(miss.background, {0.2f, 0.3f, 0.5f}));
    CHECK(miss.counters.nodes == 0);
    CHECK(miss.first_material == UINT32_MAX && miss.first_distance == 0.0f);

    // A batch gives what one-ray calls give, ray for ray; the callbacks see each ray's index.
    std::vector<hall_ray> rays{ray, up, make_ray({0.3f, 0.2f, 5.0f}, {0.0f, 0.0f, -1.0f})};
    std::vector<hall_trace_result> results(rays.size());
    CHECK(hall_trace_batch(tracer.get(), scene.get(), rays.data(), rays.size(), results.data(),
                           &err) == HALL_STATUS_OK);
    CHECK(world.last_primary == 2);
    for (size_t i = 0; i < rays.size(); ++i) {
        hall_trace_result one{};
        CHECK(hall_trace(tracer.get(), scene.get(), &rays[i], &one, nullptr) == HALL_STATUS_OK);
        CHECK(results[i].status == HALL_STATUS_OK);
        // Every byte of a result is written: whole results compare.
        CHECK(std::memcmp(&results[i], &one, sizeof one) == 0);
    }
    CHECK(positive(results[2].color));

    // Colors alone: the same colors, bit for bit, 12 bytes a ray, with optional statuses.
    std::vector<hall_rgb> colors(rays.size());
    std::vector<hall_status> statuses(rays.size(), HALL_STATUS_PANIC);
    CHECK(hall_trace_colors(tracer.get(), scene.get(), rays.data(), rays.size(), colors.data(),
                            statuses.data(), &err) == HALL_STATUS_OK);
    CHECK(hall_trace_colors(tracer.get(), scene.get(), rays.data(), rays.size(), colors.data(),
                            nullptr, nullptr) == HALL_STATUS_OK);
    for (size_t i = 0; i < rays.size(); ++i) {
        CHECK(same(colors[i], results[i].color));
        CHECK(statuses[i] == HALL_STATUS_OK);
    }
    CHECK(hall_trace_batch(tracer.get(), scene.get(), nullptr, 0, nullptr, &err) ==
          HALL_STATUS_OK);  // an empty batch

    // The Phong shader traces too.
    hall_settings phong;
    hall_settings_init(&phong, sizeof phong);
    phong.shader = HALL_SHADER_PHONG;
    Tracer phong_tracer = make_tracer(&phong);
    hall_trace_result ph{};
    CHECK(hall_trace(phong_tracer.get(), scene.get(), &ray, &ph, nullptr) == HALL_STATUS_OK);
    CHECK(positive(ph.color));

    // A mirror: the callbacks see the reflected ray, at depth 1.
    OneSphere mirror_world(preset(HALL_PRESET_MIRROR));
    Scene mirror = make_scene(mirror_world.desc());
    hall_trace_result m{};
    CHECK(hall_trace(tracer.get(), mirror.get(), &ray, &m, nullptr) == HALL_STATUS_OK);
    CHECK(m.counters.reflection == 1);
    CHECK((mirror_world.kinds_seen & (1u << HALL_RAY_KIND_REFLECTION)) != 0);
    CHECK(mirror_world.deepest == 1);
}

// A per-hit diffuse color replaces the material's fdr there: a texture without a material per
// texel.
void diffuse_override() {
    Tracer tracer = make_tracer(nullptr);
    OneSphere::Options o;
    o.textured = true;
    o.diffuse = {0.5f, 0.25f, 1.0f};
    OneSphere world(preset(HALL_PRESET_MATTE), o);  // the material's own fdr is white
    Scene scene = make_scene(world.desc());
    hall_ray ray = make_ray({0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, -1.0f});
    hall_trace_result r{};
    CHECK(hall_trace(tracer.get(), scene.get(), &ray, &r, nullptr) == HALL_STATUS_OK);
    // Lit head-on: (1 + ambient 0.1) × the hit's color, not white.
    CHECK(near(r.first_hit.diffuse_lights, o.diffuse, 1e-4f));
    CHECK(near(r.color, {0.55f, 0.275f, 1.1f}, 1e-4f));

    // A negative diffuse color is an invalid hit, with its own detail.
    o.diffuse = {0.5f, -0.25f, 1.0f};
    OneSphere bad_world(preset(HALL_PRESET_MATTE), o);
    Scene bad = make_scene(bad_world.desc());
    hall_error err{};
    CHECK(hall_trace(tracer.get(), bad.get(), &ray, &r, &err) == HALL_STATUS_INVALID_HIT);
    CHECK(err.detail == HALL_DETAIL_DIFFUSE_OVERRIDE);
}

// How failures are reported: the status, the detail, the ray's kind and depth, the index.
void failures() {
    Tracer tracer = make_tracer(nullptr);
    hall_material matte = preset(HALL_PRESET_MATTE);
    OneSphere world(matte);
    Scene scene = make_scene(world.desc());
    hall_error err{};
    const hall_ray good = make_ray({0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, -1.0f});
    const hall_ray zero = make_ray({0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, 0.0f});

    // One bad ray: hall_trace fails and writes nothing.
    hall_trace_result out{};
    out.color = {7, 7, 7};
    CHECK(hall_trace(tracer.get(), scene.get(), &zero, &out, &err) ==
          HALL_STATUS_INVALID_ARGUMENT);
    CHECK(err.detail == HALL_DETAIL_RAY_DIRECTION);
    CHECK(near(out.color, {7, 7, 7}));
    CHECK(hall_trace(nullptr, scene.get(), &good, &out, &err) == HALL_STATUS_NULL_ARGUMENT);

    // ...in a batch, the others are traced: RAYS_FAILED, and each result has its status.
    std::vector<hall_ray> rays{good, zero, good};
    std::vector<hall_trace_result> results(rays.size());
    CHECK(hall_trace_batch(tracer.get(), scene.get(), rays.data(), rays.size(), results.data(),
                           &err) == HALL_STATUS_RAYS_FAILED);
    CHECK(err.status == HALL_STATUS_INVALID_ARGUMENT && err.index == 1);  // the ray's own status
    CHECK(err.detail == HALL_DETAIL_RAY_DIRECTION);
    CHECK(results[0].status == HALL_STATUS_OK && results[2].status == HALL_STATUS_OK);
    CHECK(results[1].status == HALL_STATUS_INVALID_ARGUMENT);
    CHECK(results[1].detail == HALL_DETAIL_RAY_DIRECTION && black(results[1].color));
    CHECK(results[1].first_material == UINT32_MAX);
    CHECK(positive(results[0].color) && same(results[0].color, results[2].color));
    std::vector<hall_rgb> colors(rays.size());
    std::vector<hall_status> statuses(rays.size());
    CHECK(hall_trace_colors(tracer.get(), scene.get(), rays.data(), rays.size(), colors.data(),
                            statuses.data(), &err) == HALL_STATUS_RAYS_FAILED);
    CHECK(err.index == 1 && statuses[1] == HALL_STATUS_INVALID_ARGUMENT);
    CHECK(statuses[0] == HALL_STATUS_OK && black(colors[1]) && same(colors[2], results[2].color));

    // A hit with a flag this library does not know.
    {
        OneSphere::Options o;
        o.extra_flags = 1u << 7;
        OneSphere w(matte, o);
        Scene s = make_scene(w.desc());
        CHECK(hall_trace(tracer.get(), s.get(), &good, &out, &err) == HALL_STATUS_INVALID_HIT);
        CHECK(err.detail == HALL_DETAIL_HIT_FLAGS);
        CHECK(err.ray_kind == HALL_RAY_KIND_PRIMARY && err.depth == 0);
    }
    // A bad answer to a shadow ray: the error names the shadow ray.
    {
        OneSphere::Options o;
        o.bad_shadow = true;
        OneSphere w(matte, o);
        Scene s = make_scene(w.desc());
        CHECK(hall_trace(tracer.get(), s.get(), &good, &out, &err) == HALL_STATUS_INVALID_HIT);
        CHECK(err.detail == HALL_DETAIL_TRANSMITTANCE);
        CHECK(err.ray_kind == HALL_RAY_KIND_SHADOW && err.depth == 0);
        std::printf("host.cpp: a bad shadow answer reads: %s: %s\n",
                    hall_status_str(err.status), hall_detail_str(err.detail));
    }
    // A callback that fails stops the batch: that ray and every later one fail, untraced.
    {
        OneSphere::Options o;
        o.fail_from_primary = 1;
        OneSphere w(matte, o);
        Scene s = make_scene(w.desc());
        const hall_ray three[3] = {good, good, good};
        CHECK(hall_trace_batch(tracer.get(), s.get(), three, 3, results.data(), &err) ==
              HALL_STATUS_RAYS_FAILED);
        CHECK(err.index == 1 && err.detail == 0);
        CHECK(results[0].status == HALL_STATUS_OK);
        CHECK(results[1].status == HALL_STATUS_CALLBACK_FAILED);
        CHECK(results[2].status == HALL_STATUS_CALLBACK_FAILED && black(results[2].color));
        CHECK(w.last_primary == 1);  // ray 2 was never traced
    }
}

void strings() {
    CHECK(std::string(hall_status_str(HALL_STATUS_OK)) == "ok");
    for (uint32_t s = 0; s <= HALL_STATUS_RAYS_FAILED; ++s) {
        CHECK(hall_status_str(s) != nullptr);
        CHECK(std::string(hall_status_str(s)) != "unknown status");
    }
    CHECK(std::string(hall_status_str(99)) == "unknown status");
    CHECK(detail(0) == "no detail");
    CHECK(detail(9999) == "unknown detail");
    const uint32_t details[] = {HALL_DETAIL_EPSILON, HALL_DETAIL_STRUCT_SIZE,
                                HALL_DETAIL_RAY_DIRECTION, HALL_DETAIL_MATERIAL_VALUE,
                                HALL_DETAIL_LIGHT_VALUE, HALL_DETAIL_TRANSMITTANCE,
                                HALL_DETAIL_DIFFUSE_OVERRIDE, HALL_DETAIL_CALLBACK_RESULT};
    for (uint32_t d : details) {
        CHECK(detail(d) != "unknown detail" && !detail(d).empty());
    }
}

// hall.hpp itself: what its owners, errors, results, spans and initialisers promise.
void cpp_wrapper() {
    // Initialisers set every field: no aggregate initialisation, no missing fields.
    hall_ray r = hall::ray({0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, -1.0f});
    CHECK(r.t_max == INFINITY && r.kind == 0 && r.depth == 0 && r.primary == 0);
    hall_hit h = hall::with_diffuse(hall::hit(2.0f, {0, 0, 1}, {0, 0, 2}, {0, 1, 1}, 3, 1e-6f),
                                    {0.5f, 0.5f, 0.5f});
    CHECK(h.t == 2.0f && h.material == 3 && h.error == 1e-6f && h.geometric_normal.z == 2.0f);
    CHECK(h.shading_normal.y == 1.0f && h.flags == HALL_HIT_FLAG_DIFFUSE && h.diffuse.r == 0.5f);
    CHECK(h.reserved[0] == 0 && h.reserved[3] == 0);
    hall_settings defaults = hall::default_settings();
    CHECK(defaults.size == sizeof(hall_settings) && defaults.max_depth == 12);
    CHECK(hall::scene_desc().size == sizeof(hall_scene_desc));

    // A bad setting: the constructor throws hall::error, carrying the C call's hall_error.
    hall_settings bad = defaults;
    bad.epsilon = -1.0f;
    bool threw = false;
    try {
        hall::tracer t(bad);
    } catch (const hall::error &e) {
        threw = true;
        CHECK(e.status() == HALL_STATUS_INVALID_ARGUMENT && e.detail() == HALL_DETAIL_EPSILON);
        CHECK(e.index() == UINT64_MAX);
        // The message names the call and the check, and no ray (not a trace failure).
        CHECK(std::string(e.what()).find("hall_tracer_new: ") == 0);
        CHECK(std::string(e.what()).find(detail(HALL_DETAIL_EPSILON)) != std::string::npos);
        CHECK(std::string(e.what()).find("ray") == std::string::npos);
    }
    CHECK(threw);
    // The same failure as a value; value() on it throws.
    hall::result<hall::tracer> made = hall::tracer::make(&bad);
    CHECK(!made && !made.ok() && made.error().detail == HALL_DETAIL_EPSILON);
    threw = false;
    try {
        (void)made.value();
    } catch (const hall::error &e) {
        threw = e.detail() == HALL_DETAIL_EPSILON;
    }
    CHECK(threw);

    // A bad table entry: hall::scene throws with the entry's index.
    hall_material matte = preset(HALL_PRESET_MATTE);
    OneSphere world(matte);
    hall_material table[2] = {matte, matte};
    table[1].kdr = -1.0f;
    hall_scene_desc d = world.desc();
    d.materials = table;
    d.material_count = 2;
    threw = false;
    try {
        hall::scene s(d);
    } catch (const hall::error &e) {
        threw = e.status() == HALL_STATUS_INVALID_MATERIAL && e.index() == 1;
        CHECK(std::string(e.what()).find("index 1") != std::string::npos);
    }
    CHECK(threw);

    hall::tracer tracer;
    hall::scene scene(world.desc());
    CHECK(tracer && scene && scene.bytes() == hall_scene_bytes(scene.get()));
    // Owners move; the moved-from one is empty.
    hall::tracer moved = std::move(tracer);
    CHECK(moved && !tracer);  // the moved-from owner is empty
    tracer = std::move(moved);
    CHECK(tracer && !moved);

    // One ray through the wrapper: the C call's result, byte for byte.
    hall_trace_result c{}, wrapped = tracer.trace(scene, r);
    CHECK(hall_trace(tracer.get(), scene.get(), &r, &c, nullptr) == HALL_STATUS_OK);
    CHECK(std::memcmp(&c, &wrapped, sizeof c) == 0);
    hall::result<hall_trace_result> tried = tracer.try_trace(scene, r);
    CHECK(tried.ok() && same(tried->color, c.color));
    const hall_ray zero_dir = hall::ray({0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, 0.0f});
    tried = tracer.try_trace(scene, zero_dir);
    CHECK(!tried && tried.error().detail == HALL_DETAIL_RAY_DIRECTION);

    // Batches from vectors, arrays and spans.
    std::vector<hall_ray> rays{r, hall::ray({0.3f, 0.2f, 5.0f}, {0.0f, 0.0f, -1.0f}), zero_dir};
    std::vector<hall_trace_result> results(rays.size());
    hall::batch_result b = tracer.trace_batch(scene, rays, results);
    CHECK(!b && b.status == HALL_STATUS_RAYS_FAILED && b.error.index == 2);
    CHECK(b.error.detail == HALL_DETAIL_RAY_DIRECTION && results[2].status == b.error.status);
    CHECK(std::memcmp(&results[0], &c, sizeof c) == 0);
    std::array<hall_rgb, 2> two{};
    hall_status statuses[2] = {HALL_STATUS_PANIC, HALL_STATUS_PANIC};
    b = tracer.trace_colors(scene, hall::span<const hall_ray>(rays).subspan(0, 2), two, statuses);
    CHECK(b.ok() && bool(b) && statuses[0] == HALL_STATUS_OK && statuses[1] == HALL_STATUS_OK);
    CHECK(same(two[0], c.color) && same(two[1], results[1].color));
    b = tracer.trace_colors(scene, hall::span<const hall_ray>(rays.data(), 1),
                            hall::span<hall_rgb>(two.data(), 1));
    CHECK(b.ok() && same(two[0], c.color));
    CHECK(hall::span<const hall_ray>(rays).subspan(5).empty());  // clamped, not out of range
    // The lean path with the batch's counters: those of the breakdowns, summed.
    hall_counters summed{};
    b = tracer.trace_colors(scene, hall::span<const hall_ray>(rays).subspan(0, 2), two, {},
                            &summed);
    CHECK(b.ok() && summed.primary == 2 && same(two[1], results[1].color));
    CHECK(summed.shadow == results[0].counters.shadow + results[1].counters.shadow);
    CHECK(summed.nodes == results[0].counters.nodes + results[1].counters.nodes);
    // Trees from the host's own first hits (what the intersect callback answers for each
    // ray, and one miss): the colors of tracing the rays, bit for bit.
    hall_scene_desc own = world.desc();
    std::vector<hall_ray> firsts{r, hall::ray({0.3f, 0.2f, 5.0f}, {0.0f, 0.0f, -1.0f}),
                                 hall::ray({0.0f, 0.0f, 5.0f}, {0.0f, 1.0f, 0.0f})};
    std::vector<hall_hit> hits(firsts.size());
    std::vector<uint32_t> found(firsts.size());
    for (size_t i = 0; i < firsts.size(); ++i) {
        found[i] = static_cast<uint32_t>(own.intersect(own.user_data, &firsts[i], &hits[i]));
    }
    CHECK(found[0] == 1 && found[1] == 1 && found[2] == 0);
    std::vector<hall_rgb> from_hits(firsts.size()), traced(firsts.size());
    hall_counters hit_counters{}, traced_counters{};
    CHECK(tracer.trace_hits(scene, firsts, hits, found, from_hits, {}, &hit_counters).ok());
    CHECK(tracer.trace_colors(scene, firsts, traced, {}, &traced_counters).ok());
    for (size_t i = 0; i < firsts.size(); ++i) {
        CHECK(same(from_hits[i], traced[i]));
    }
    CHECK(std::memcmp(&hit_counters, &traced_counters, sizeof hit_counters) == 0);
    // A host hit past the table fails that ray alone, with the check's detail.
    hits[1].material = 7;
    b = tracer.trace_hits(scene, firsts, hits, found, from_hits);
    CHECK(b.status == HALL_STATUS_RAYS_FAILED && b.error.index == 1);
    CHECK(b.error.status == HALL_STATUS_INVALID_HIT && b.error.detail == HALL_DETAIL_MATERIAL_ID);
    CHECK(same(from_hits[0], traced[0]) && black(from_hits[1]));
    // Spans of different sizes: the caller's bug, std::invalid_argument before hall is called.
    threw = false;
    try {
        (void)tracer.trace_colors(scene, rays, two);
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    CHECK(threw);
    // A call hall rejects (an empty tracer: a NULL handle) throws hall::error.
    threw = false;
    try {
        std::vector<hall_rgb> three(rays.size());
        (void)moved.trace_colors(scene, rays, three);
    } catch (const hall::error &e) {
        threw = e.status() == HALL_STATUS_NULL_ARGUMENT;
    }
    CHECK(threw);
    // describe() names the ray's kind and depth for trace failures only.
    OneSphere::Options o;
    o.bad_shadow = true;
    OneSphere shadowy(matte, o);
    hall::scene bad_scene(shadowy.desc());
    threw = false;
    try {
        (void)tracer.trace(bad_scene, r);
    } catch (const hall::error &e) {
        threw = e.status() == HALL_STATUS_INVALID_HIT;
        CHECK(std::string(e.what()).find("shadow ray, depth 0") != std::string::npos);
    }
    CHECK(threw);
    // A scene's shadow filter through the wrapper equals the C call's.
    hall_rgb f{}, g{};
    CHECK(hall_scene_shadow_filter(scene.get(), 0, -1.0f, 1, &f) == HALL_STATUS_OK);
    g = scene.shadow_filter(0, -1.0f, true);
    CHECK(same(f, g));
}

}  // namespace

int main() {
    if (hall_abi_version() != HALL_ABI_VERSION) {
        std::fprintf(stderr, "host.cpp: libhall implements C ABI %u, hall.h is ABI %u\n",
                     static_cast<unsigned>(hall_abi_version()), HALL_ABI_VERSION);
        return 1;
    }
    versions();
    helpers();
    materials_lights_and_shading();
    settings_and_tracers();
    scenes();
    tracing();
    diffuse_override();
    failures();
    strings();
    cpp_wrapper();
    std::printf("host.cpp: hall %s (C ABI %u), %d checks passed, %d failed\n", hall_version(),
                static_cast<unsigned>(hall_abi_version()), g_passed, g_failed);
    return g_failed == 0 ? 0 : 1;
}
