// host.cpp: hall from C++17. Calls every layer of the C ABI (the helpers, materials, local
// shading, the ray tree through a tiny scene whose callbacks are static member functions, the
// batch entry point, status strings and the version), checks the results and the struct layouts,
// and exits non-zero on any mismatch.
//
// Build (see README.md):
//   c++ -std=c++17 -Iinclude examples/c/host.cpp target/release/libhall.a -lpthread -ldl -lm

#include "hall.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

// The layouts hall's Rust side asserts too (src/ffi).
static_assert(sizeof(hall_vec3) == 12, "hall_vec3");
static_assert(sizeof(hall_rgb) == 12, "hall_rgb");
static_assert(sizeof(hall_fresnel) == 40, "hall_fresnel");
static_assert(sizeof(hall_attenuation) == 16, "hall_attenuation");
static_assert(sizeof(hall_material) == 156, "hall_material");
static_assert(sizeof(hall_light) == 32, "hall_light");
static_assert(sizeof(hall_ray) == 28, "hall_ray");
static_assert(sizeof(hall_hit) == 48, "hall_hit");
static_assert(sizeof(hall_settings) == 48, "hall_settings");
static_assert(sizeof(hall_counters) == 72, "hall_counters");
static_assert(sizeof(hall_trace_result) == 272, "hall_trace_result");
static_assert(sizeof(hall_terms) == 84, "hall_terms");
static_assert(sizeof(hall_shading_geometry) == 32, "hall_shading_geometry");
static_assert(sizeof(hall_status) == 4, "hall_status");
static_assert(alignof(hall_counters) == 8, "hall_counters alignment");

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

// A unit sphere at the origin over a matte white material, as a C++ class: hall sees only the
// static member functions and `this` as user_data.
class OneSphere {
  public:
    explicit OneSphere(const hall_material &m) : material_(m) {
        light_.kind = HALL_LIGHT_KIND_POINT;
        light_.vector = {0.0f, 0.0f, 10.0f};
        light_.intensity = {1.0f, 1.0f, 1.0f};
        light_.falloff = HALL_FALLOFF_NONE;
    }

    hall_scene scene() {
        hall_scene s{};
        s.user_data = this;
        s.intersect = &OneSphere::intersect;
        s.occlusion = &OneSphere::occlusion;
        s.background_fn = &OneSphere::background;
        s.materials = &material_;
        s.material_count = 1;
        s.lights = &light_;
        s.light_count = 1;
        s.ambient = {0.1f, 0.1f, 0.1f};
        s.background = {0.0f, 0.0f, 0.0f};
        return s;
    }

    long calls() const { return calls_; }

  private:
    // The callbacks must not throw or unwind into hall: nothing here throws.
    static int32_t intersect(void *user_data, const hall_ray *ray, hall_hit *hit) noexcept {
        auto *self = static_cast<OneSphere *>(user_data);
        ++self->calls_;  // single-threaded here; a threaded host would use an atomic
        float t;
        if (!self->sphere(*ray, &t)) {
            return 0;
        }
        hall_vec3 p{ray->origin.x + t * ray->direction.x, ray->origin.y + t * ray->direction.y,
                    ray->origin.z + t * ray->direction.z};
        float inv = 1.0f / length(p);
        hall_vec3 n{p.x * inv, p.y * inv, p.z * inv};
        hit->t = t;
        hit->point = n;  // reprojected onto the unit sphere
        hit->geometric_normal = n;
        hit->shading_normal = n;
        hit->material = 0;
        hit->error = 0.0f;  // unknown: hall uses its ulp offset
        return 1;
    }

    static int32_t occlusion(void *user_data, const hall_ray *ray, hall_rgb *tr) noexcept {
        auto *self = static_cast<OneSphere *>(user_data);
        float t;
        bool blocked = self->sphere(*ray, &t);  // the sphere is opaque
        *tr = blocked ? hall_rgb{0.0f, 0.0f, 0.0f} : hall_rgb{1.0f, 1.0f, 1.0f};
        return 0;
    }

    static void background(void *, hall_vec3 d, hall_rgb *radiance) noexcept {
        *radiance = {0.2f, 0.3f, d.y >= 0.0f ? 0.5f : 0.4f};
    }

    // The nearest t in (0, t_max) where the ray meets the unit sphere.
    bool sphere(const hall_ray &r, float *t) const {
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
    hall_light light_{};
    long calls_ = 0;
};

void helpers() {
    const hall_vec3 z{0.0f, 0.0f, 1.0f}, x{1.0f, 0.0f, 0.0f};
    hall_vec3 h = hall_half_vector(z, x);
    CHECK(near(h, {0.70710678f, 0.0f, 0.70710678f}));
    CHECK(near(length(h), 1.0f));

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

void materials_and_shading() {
    const uint32_t presets[] = {HALL_PRESET_MATTE,  HALL_PRESET_PLASTIC, HALL_PRESET_MIRROR,
                                HALL_PRESET_GLASS,  HALL_PRESET_WATER,   HALL_PRESET_DIAMOND,
                                HALL_PRESET_GOLD,   HALL_PRESET_ALUMINIUM};
    for (uint32_t p : presets) {
        hall_material m{};
        CHECK(hall_material_preset(p, {0.5f, 0.5f, 0.5f}, &m) == HALL_STATUS_OK);
        CHECK(hall_material_validate(&m) == HALL_STATUS_OK);
    }
    hall_material glass{};
    CHECK(hall_material_preset(HALL_PRESET_GLASS, {0, 0, 0}, &glass) == HALL_STATUS_OK);
    CHECK(near(glass.ior, HALL_IOR_GLASS) && glass.kst > 0.0f);
    CHECK(glass.fst.kind == HALL_FRESNEL_KIND_DIELECTRIC);
    hall_material matte{};
    CHECK(hall_material_preset(HALL_PRESET_MATTE, {1, 1, 1}, &matte) == HALL_STATUS_OK);
    CHECK(matte.kdr == 1.0f && matte.ksr == 0.0f && matte.kst == 0.0f);

    // A viewer inside the surface: N flips toward it and the indices swap.
    hall_shading_geometry g{};
    CHECK(hall_shading_geometry_facing({0, 0, 1}, {0, 0, -3}, 1.0f, 1.5f, &g) ==
          HALL_STATUS_OK);
    CHECK(near(g.n, {0, 0, 1}) && near(g.v, {0, 0, 1}));
    CHECK(g.eta_v == 1.5f && g.eta_t == 1.0f);

    // Matte white lit head-on by a white light, ambient 0.1: diffuse 1, ambient 0.1.
    CHECK(hall_shading_geometry_facing({0, 0, 1}, {0, 0, 1}, 1.0f, 1.5f, &g) == HALL_STATUS_OK);
    hall_light light{};
    light.kind = HALL_LIGHT_KIND_POINT;
    light.vector = {0.0f, 0.0f, 10.0f};
    light.intensity = {1.0f, 1.0f, 1.0f};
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
    CHECK(hall_shadow_filter(&glass, -1.0f, true, &filter) == HALL_STATUS_OK);
    // kst·(1 − F) at normal incidence, F = ((1.52 − 1)/(1.52 + 1))² ≈ 0.0426.
    CHECK(near(filter, {0.9574f, 0.9574f, 0.9574f}, 1e-3f));
    CHECK(hall_shadow_filter(&matte, -1.0f, true, &filter) == HALL_STATUS_OK);
    CHECK(near(filter, {0, 0, 0}));
}

void tracing() {
    hall_settings settings = hall_settings_default();
    CHECK(settings.max_depth == 12 && settings.offset == HALL_OFFSET_ROBUST);
    CHECK(settings.bottom == HALL_BOTTOM_BLACK && settings.shader == HALL_SHADER_HALL);
    CHECK(near(settings.outside_ior, HALL_IOR_AIR));

    hall_material matte{};
    CHECK(hall_material_preset(HALL_PRESET_MATTE, {1, 1, 1}, &matte) == HALL_STATUS_OK);
    OneSphere world(matte);
    hall_scene scene = world.scene();

    // Head-on at the lit pole: diffuse 1 (N·L = 1) plus ambient 0.1.
    hall_ray ray{{0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, -2.0f}, INFINITY};
    hall_trace_result hit{};
    CHECK(hall_trace(&settings, &scene, &ray, &hit) == HALL_STATUS_OK);
    CHECK(hit.status == HALL_STATUS_OK);
    CHECK(near(hit.color, {1.1f, 1.1f, 1.1f}, 1e-4f));
    CHECK(near(hit.first_hit.diffuse_lights, {1, 1, 1}, 1e-4f));
    CHECK(hit.counters.primary == 1 && hit.counters.shadow == 1 && hit.counters.nodes == 1);
    CHECK(hit.counters.reflection == 0 && hit.counters.transmission == 0);

    // A miss sees the background callback's sky.
    hall_ray up{{0.0f, 0.0f, 5.0f}, {0.0f, 1.0f, 0.0f}, INFINITY};
    hall_trace_result miss{};
    CHECK(hall_trace(&settings, &scene, &up, &miss) == HALL_STATUS_OK);
    CHECK(near(miss.color, {0.2f, 0.3f, 0.5f}) && near(miss.background, {0.2f, 0.3f, 0.5f}));
    CHECK(miss.counters.nodes == 0);

    // Without the six terms: the same color and counters, bit for bit, and zero terms.
    hall_settings color_only = settings;
    CHECK(settings.color_only == 0);
    color_only.color_only = 1;
    for (const hall_ray& r : {ray, up}) {
        hall_trace_result full{}, bare{};
        CHECK(hall_trace(&settings, &scene, &r, &full) == HALL_STATUS_OK);
        CHECK(hall_trace(&color_only, &scene, &r, &bare) == HALL_STATUS_OK);
        CHECK(std::memcmp(&full.color, &bare.color, sizeof full.color) == 0);
        CHECK(std::memcmp(&full.counters, &bare.counters, sizeof full.counters) == 0);
        CHECK(bare.terms.total.r == 0.0f && bare.first_hit.total.g == 0.0f);
        CHECK(bare.background.b == 0.0f);
    }

    // The lecture's Phong shader traces too.
    hall_settings phong = settings;
    phong.shader = HALL_SHADER_PHONG;
    hall_trace_result ph{};
    CHECK(hall_trace(&phong, &scene, &ray, &ph) == HALL_STATUS_OK);
    CHECK(positive(ph.color));

    // A batch gives what one-ray calls give, ray for ray.
    std::vector<hall_ray> rays{ray, up, {{0.3f, 0.2f, 5.0f}, {0.0f, 0.0f, -1.0f}, INFINITY}};
    std::vector<hall_trace_result> results(rays.size());
    CHECK(hall_trace_batch(&settings, &scene, rays.data(), rays.size(), results.data()) ==
          HALL_STATUS_OK);
    for (size_t i = 0; i < rays.size(); ++i) {
        hall_trace_result one{};
        CHECK(hall_trace(&settings, &scene, &rays[i], &one) == HALL_STATUS_OK);
        CHECK(results[i].status == HALL_STATUS_OK);
        CHECK(std::memcmp(&results[i].color, &one.color, sizeof one.color) == 0);
    }
    CHECK(positive(results[2].color));
    CHECK(world.calls() > 0);
}

void strings() {
    CHECK(std::string(hall_status_str(HALL_STATUS_OK)) == "ok");
    for (uint32_t s = 0; s <= 7; ++s) {
        CHECK(hall_status_str(s) != nullptr);
    }
    CHECK(std::string(hall_status_str(99)) == "unknown status");
    std::string want = std::to_string(HALL_VERSION_MAJOR) + "." +
                       std::to_string(HALL_VERSION_MINOR) + "." +
                       std::to_string(HALL_VERSION_PATCH);
    CHECK(want == hall_version());
}

}  // namespace

int main() {
    helpers();
    materials_and_shading();
    tracing();
    strings();
    std::printf("host.cpp: hall %s, %d checks passed, %d failed\n", hall_version(), g_passed,
                g_failed);
    return g_failed == 0 ? 0 : 1;
}
