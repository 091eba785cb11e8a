/*
 * bad_input.c: every bad input of the C ABI gets its documented status or value, and every
 * fallible call leaves its outputs untouched on failure (checked by filling them with a sentinel
 * byte pattern first). Exits non-zero on any failure. Run by tests/capi.rs.
 */

#include "hall.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* _Static_assert is C11; under -std=c99 -pedantic use the negative-array-size trick. */
#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define STATIC_ASSERT(cond, name) _Static_assert(cond, #name)
#else
#define STATIC_ASSERT(cond, name) typedef char static_assert_##name[(cond) ? 1 : -1]
#endif

STATIC_ASSERT(sizeof(hall_vec3) == 12, vec3);
STATIC_ASSERT(sizeof(hall_rgb) == 12, rgb);
STATIC_ASSERT(sizeof(hall_fresnel) == 40, fresnel);
STATIC_ASSERT(sizeof(hall_attenuation) == 16, attenuation);
STATIC_ASSERT(sizeof(hall_material) == 156, material);
STATIC_ASSERT(sizeof(hall_light) == 32, light);
STATIC_ASSERT(sizeof(hall_ray) == 28, ray);
STATIC_ASSERT(sizeof(hall_hit) == 48, hit);
STATIC_ASSERT(sizeof(hall_settings) == 48, settings);
STATIC_ASSERT(sizeof(hall_counters) == 72, counters);
STATIC_ASSERT(sizeof(hall_trace_result) == 272, trace_result);
STATIC_ASSERT(sizeof(hall_terms) == 84, terms);
STATIC_ASSERT(sizeof(hall_shading_geometry) == 32, shading_geometry);
STATIC_ASSERT(sizeof(hall_status) == 4, status);

/* hall.h declares only hall_ and HALL_ names: a host may use any other, even the names of
 * hall's Rust types (cbindgen once leaked `typedef struct Medium Medium;`). */
typedef struct Medium {
    float ior;
} Medium;
typedef float Attenuation;

static int passed, failed;

#define CHECK(cond)                                                                            \
    do {                                                                                       \
        if (cond) {                                                                            \
            passed++;                                                                          \
        } else {                                                                               \
            failed++;                                                                          \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);           \
        }                                                                                      \
    } while (0)

/* Checks that `call` returns status `want`. */
#define CHECK_STATUS(call, want)                                                               \
    do {                                                                                       \
        hall_status got_ = (call);                                                             \
        if (got_ == (hall_status)(want)) {                                                     \
            passed++;                                                                          \
        } else {                                                                               \
            failed++;                                                                          \
            fprintf(stderr, "%s:%d: %s returned \"%s\" (%u), want %s\n", __FILE__, __LINE__,   \
                    #call, hall_status_str(got_), (unsigned)got_, #want);                      \
        }                                                                                      \
    } while (0)

#define SENTINEL 0xA5

static void fill(void *p, size_t n) { memset(p, SENTINEL, n); }

static int untouched(const void *p, size_t n) {
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++) {
        if (b[i] != SENTINEL) {
            return 0;
        }
    }
    return 1;
}

/* Runs `call` on an output `obj` filled with the sentinel; checks the status and that `obj`
 * kept the sentinel. */
#define CHECK_FAILS(obj, call, want)                                                           \
    do {                                                                                       \
        fill(&(obj), sizeof(obj));                                                             \
        CHECK_STATUS(call, want);                                                              \
        CHECK(untouched(&(obj), sizeof(obj)));                                                 \
    } while (0)

static hall_vec3 v3(float x, float y, float z) {
    hall_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

static hall_rgb rgb(float r, float g, float b) {
    hall_rgb c;
    c.r = r;
    c.g = g;
    c.b = b;
    return c;
}

static int is_zero_vec(hall_vec3 v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }

/* ------------------------------------------------------------------------------------------ */

static void statuses_and_version(void) {
    uint32_t s, t;
    for (s = 0; s <= 6; s++) {
        const char *name = hall_status_str(s);
        CHECK(name != NULL && name[0] != '\0' && strcmp(name, "unknown status") != 0);
        for (t = 0; t < s; t++) {
            CHECK(strcmp(hall_status_str(t), name) != 0);
        }
    }
    CHECK(strcmp(hall_status_str(HALL_STATUS_OK), "ok") == 0);
    CHECK(strcmp(hall_status_str(7), "unknown status") == 0);
    CHECK(strcmp(hall_status_str(1000), "unknown status") == 0);
    CHECK(strcmp(hall_status_str(UINT32_MAX), "unknown status") == 0);
    CHECK(hall_version() != NULL && strcmp(hall_version(), "0.2.0") == 0);
}

static void helpers(void) {
    const hall_vec3 z = v3(0.0f, 0.0f, 1.0f), zero = v3(0.0f, 0.0f, 0.0f);
    const hall_vec3 nan3 = v3(NAN, 0.0f, 1.0f), inf3 = v3(INFINITY, 0.0f, 1.0f);
    const float bad_eta[] = {0.0f, -1.0f, NAN, INFINITY, -INFINITY};
    hall_vec3 out, r;
    size_t i;
    uint8_t px[3];

    /* Half vector: the zero vector for no half vector and for NaN or infinite input. */
    CHECK(is_zero_vec(hall_half_vector(z, v3(0.0f, 0.0f, -1.0f))));
    CHECK(is_zero_vec(hall_half_vector(nan3, z)));
    CHECK(is_zero_vec(hall_half_vector(z, inf3)));
    CHECK(is_zero_vec(hall_half_vector(zero, zero)));

    /* Reflect: a zero or non-finite normal gives zero; NaN in v gives NaN. */
    CHECK(is_zero_vec(hall_reflect(z, zero)));
    CHECK(is_zero_vec(hall_reflect(z, nan3)));
    CHECK(is_zero_vec(hall_reflect(z, inf3)));
    r = hall_reflect(v3(NAN, NAN, NAN), z);
    CHECK(isnan(r.x) && isnan(r.y) && isnan(r.z));

    /* Refract: false and *t_out untouched on every bad input. */
    CHECK(!hall_refract(z, z, 1.0f, 1.5f, NULL));
    fill(&out, sizeof out);
    CHECK(!hall_refract(nan3, z, 1.0f, 1.5f, &out));
    CHECK(!hall_refract(z, nan3, 1.0f, 1.5f, &out));
    CHECK(!hall_refract(inf3, z, 1.0f, 1.5f, &out));
    CHECK(!hall_refract(zero, z, 1.0f, 1.5f, &out));
    CHECK(!hall_refract(z, zero, 1.0f, 1.5f, &out));
    for (i = 0; i < sizeof bad_eta / sizeof bad_eta[0]; i++) {
        CHECK(!hall_refract(z, z, bad_eta[i], 1.5f, &out));
        CHECK(!hall_refract(z, z, 1.0f, bad_eta[i], &out));
    }
    CHECK(!hall_refract(v3(0.99f, 0.0f, 0.141f), z, 1.5f, 1.0f, &out)); /* TIR */
    CHECK(untouched(&out, sizeof out));

    /* Transmission half vector: likewise. */
    CHECK(!hall_transmission_half_vector(z, v3(0, 0, -1), 1.0f, 1.5f, NULL));
    fill(&out, sizeof out);
    CHECK(!hall_transmission_half_vector(nan3, v3(0, 0, -1), 1.0f, 1.5f, &out));
    CHECK(!hall_transmission_half_vector(z, inf3, 1.0f, 1.5f, &out));
    CHECK(!hall_transmission_half_vector(zero, v3(0, 0, -1), 1.0f, 1.5f, &out));
    CHECK(!hall_transmission_half_vector(z, zero, 1.0f, 1.5f, &out));
    for (i = 0; i < sizeof bad_eta / sizeof bad_eta[0]; i++) {
        CHECK(!hall_transmission_half_vector(z, v3(0, 0, -1), bad_eta[i], 1.5f, &out));
        CHECK(!hall_transmission_half_vector(z, v3(0, 0, -1), 1.0f, bad_eta[i], &out));
    }
    CHECK(!hall_transmission_half_vector(z, v3(0, 0, -1), 1.5f, 1.5f, &out)); /* matched */
    CHECK(!hall_transmission_half_vector(z, z, 1.0f, 1.5f, &out)); /* same side */
    CHECK(untouched(&out, sizeof out));

    /* Fresnel: NaN cosine gives NaN; invalid indices give 1; equal indices 0. */
    CHECK(isnan(hall_fresnel_dielectric(NAN, 1.0f, 1.5f)));
    CHECK(hall_fresnel_dielectric(0.5f, 1.5f, 1.5f) == 0.0f);
    CHECK(isnan(hall_fresnel_schlick(NAN, 0.04f)));
    CHECK(hall_fresnel_schlick_dielectric(0.5f, 1.5f, 1.5f) == 0.0f);
    for (i = 0; i < sizeof bad_eta / sizeof bad_eta[0]; i++) {
        CHECK(hall_fresnel_dielectric(0.5f, bad_eta[i], 1.5f) == 1.0f);
        CHECK(hall_fresnel_dielectric(0.5f, 1.0f, bad_eta[i]) == 1.0f);
        CHECK(hall_fresnel_schlick_dielectric(0.5f, bad_eta[i], 1.5f) == 1.0f);
        CHECK(hall_fresnel_schlick_dielectric(0.5f, 1.0f, bad_eta[i]) == 1.0f);
        CHECK(hall_fresnel_conductor(0.5f, bad_eta[i], 0.18f, 3.42f) == 1.0f);
        CHECK(hall_fresnel_conductor(0.5f, 1.0f, bad_eta[i], 3.42f) == 1.0f);
    }
    CHECK(hall_fresnel_conductor(0.5f, 1.0f, 0.18f, -1.0f) == 1.0f);
    CHECK(hall_fresnel_conductor(0.5f, 1.0f, 0.18f, NAN) == 1.0f);
    CHECK(hall_fresnel_conductor(0.5f, 1.0f, 0.18f, INFINITY) == 1.0f);

    /* sRGB: NaN gives 0, out of range clips; NULL does nothing. */
    hall_rgb_to_srgb8(rgb(NAN, -INFINITY, INFINITY), px);
    CHECK(px[0] == 0 && px[1] == 0 && px[2] == 255);
    hall_rgb_to_srgb8(rgb(0.5f, 0.5f, 0.5f), NULL);
}

/* A valid material to break one field at a time. */
static hall_material matte(void) {
    hall_material m;
    hall_material_preset(HALL_PRESET_MATTE, rgb(0.5f, 0.5f, 0.5f), &m);
    return m;
}

static void materials(void) {
    hall_material m, good = matte(), glass;
    const float bad_coef[] = {-1.0f, NAN, INFINITY, -INFINITY};
    const float bad_ior[] = {0.0f, -1.5f, NAN, INFINITY};
    /* The first value past each enum's range, a larger one and the largest. */
    const uint32_t bad_fresnel[] = {5, 99, UINT32_MAX};
    const uint32_t bad_attenuation[] = {3, 99, UINT32_MAX};
    const uint32_t bad_lobe[] = {2, 99, UINT32_MAX};
    size_t i;

    CHECK_STATUS(hall_material_validate(&good), HALL_STATUS_OK);
    CHECK_STATUS(hall_material_preset(HALL_PRESET_GLASS, rgb(0, 0, 0), &glass), HALL_STATUS_OK);
    CHECK_STATUS(hall_material_validate(&glass), HALL_STATUS_OK);

    /* Presets. */
    CHECK_STATUS(hall_material_preset(HALL_PRESET_MATTE, rgb(1, 1, 1), NULL),
                 HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(m, hall_material_preset(8, rgb(1, 1, 1), &m), HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(m, hall_material_preset(UINT32_MAX, rgb(1, 1, 1), &m),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(m, hall_material_preset(HALL_PRESET_MATTE, rgb(NAN, 1, 1), &m),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(m, hall_material_preset(HALL_PRESET_PLASTIC, rgb(1, -0.5f, 1), &m),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(m, hall_material_preset(HALL_PRESET_MATTE, rgb(1, 1, INFINITY), &m),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(m, hall_material_preset(HALL_PRESET_GLASS, rgb(NAN, NAN, NAN), &m),
                HALL_STATUS_INVALID_ARGUMENT);

    /* Validation: NULL, enum values out of range, bad numbers. */
    CHECK_STATUS(hall_material_validate(NULL), HALL_STATUS_NULL_ARGUMENT);
    for (i = 0; i < 3; i++) {
        m = good;
        m.fsr.kind = bad_fresnel[i];
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.fst.kind = bad_fresnel[i];
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.tr.kind = bad_attenuation[i];
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.tt.kind = bad_attenuation[i];
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.specular_lobe = bad_lobe[i];
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.transmission_lobe = bad_lobe[i];
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
    }
    for (i = 0; i < sizeof bad_coef / sizeof bad_coef[0]; i++) {
        float x = bad_coef[i];
        m = good;
        m.ksr = x;
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.kst = x;
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.kdr = x;
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.fdr.g = x;
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.fsr.kind = HALL_FRESNEL_KIND_CONSTANT;
        m.fsr.color.b = x;
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.fst.kind = HALL_FRESNEL_KIND_SCHLICK_F0;
        m.fst.color.r = x;
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = glass;
        m.tt.value.g = x;
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        m = good;
        m.tr.kind = HALL_ATTENUATION_KIND_GLASSNER;
        m.tr.value = rgb(x, 1, 1);
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
    }
    /* Exponents: negative or NaN invalid, infinity allowed. */
    m = good;
    m.n = -1.0f;
    CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
    m = good;
    m.n = NAN;
    CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
    m = good;
    m.n_t = -INFINITY;
    CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
    m = good;
    m.n = INFINITY;
    CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_OK);
    for (i = 0; i < sizeof bad_ior / sizeof bad_ior[0]; i++) {
        m = good;
        m.ior = bad_ior[i];
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
        /* A conductor's index must be positive and finite, its k ≥ 0 and finite. */
        m = good;
        m.fsr.kind = HALL_FRESNEL_KIND_CONDUCTOR;
        m.fsr.eta = rgb(1.0f, bad_ior[i], 1.0f);
        m.fsr.k = rgb(1.0f, 1.0f, 1.0f);
        CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
    }
    m = good;
    m.fsr.kind = HALL_FRESNEL_KIND_CONDUCTOR;
    m.fsr.eta = rgb(1, 1, 1);
    m.fsr.k = rgb(1, -1, 1);
    CHECK_STATUS(hall_material_validate(&m), HALL_STATUS_INVALID_MATERIAL);
}

static void shading(void) {
    const hall_vec3 z = v3(0, 0, 1), zero = v3(0, 0, 0);
    const float bad_eta[] = {0.0f, -1.0f, NAN, INFINITY};
    hall_material m = matte(), bad = matte();
    hall_shading_geometry g, gg;
    hall_light light, lights[2];
    hall_terms out;
    hall_rgb vis, filter;
    size_t i;

    /* Shading geometry. */
    CHECK_STATUS(hall_shading_geometry_facing(z, z, 1.0f, 1.5f, NULL), HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(g, hall_shading_geometry_facing(zero, z, 1.0f, 1.5f, &g),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(g, hall_shading_geometry_facing(z, zero, 1.0f, 1.5f, &g),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(g, hall_shading_geometry_facing(v3(NAN, 0, 1), z, 1.0f, 1.5f, &g),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(g, hall_shading_geometry_facing(z, v3(0, INFINITY, 1), 1.0f, 1.5f, &g),
                HALL_STATUS_INVALID_ARGUMENT);
    for (i = 0; i < sizeof bad_eta / sizeof bad_eta[0]; i++) {
        CHECK_FAILS(g, hall_shading_geometry_facing(z, z, bad_eta[i], 1.5f, &g),
                    HALL_STATUS_INVALID_ARGUMENT);
        CHECK_FAILS(g, hall_shading_geometry_facing(z, z, 1.0f, bad_eta[i], &g),
                    HALL_STATUS_INVALID_ARGUMENT);
    }
    CHECK_STATUS(hall_shading_geometry_facing(z, z, 1.0f, 1.5f, &g), HALL_STATUS_OK);

    memset(&light, 0, sizeof light);
    light.kind = HALL_LIGHT_KIND_POINT;
    light.vector = v3(0, 0, 10);
    light.intensity = rgb(1, 1, 1);
    light.falloff = HALL_FALLOFF_NONE;
    vis = rgb(1, 1, 1);

    CHECK_STATUS(hall_shade_local(&m, &g, zero, &light, 1, &vis, rgb(0, 0, 0), &out),
                 HALL_STATUS_OK);
    CHECK_STATUS(hall_shade_local(&m, &g, zero, NULL, 0, NULL, rgb(0, 0, 0), &out),
                 HALL_STATUS_OK);

    /* NULL pointers. */
    CHECK_FAILS(out, hall_shade_local(NULL, &g, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(out, hall_shade_local(&m, NULL, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, NULL, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_NULL_ARGUMENT);
    CHECK_STATUS(hall_shade_local(&m, &g, zero, &light, 1, NULL, rgb(0, 0, 0), NULL),
                 HALL_STATUS_NULL_ARGUMENT);

    /* Counts that do not fit. */
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, &light, SIZE_MAX, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(out,
                hall_shade_local(&m, &g, zero, &light, PTRDIFF_MAX / sizeof(hall_light) + 1,
                                 NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);

    /* A bad material. */
    bad.kdr = -1.0f;
    CHECK_FAILS(out, hall_shade_local(&bad, &g, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_MATERIAL);
    bad = matte();
    bad.specular_lobe = 2;
    CHECK_FAILS(out, hall_shade_local(&bad, &g, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_MATERIAL);

    /* Bad geometry: zero, NaN, facing away from the viewer, bad indices. */
    gg = g;
    gg.n = zero;
    CHECK_FAILS(out, hall_shade_local(&m, &gg, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    gg = g;
    gg.v = v3(NAN, 0, 1);
    CHECK_FAILS(out, hall_shade_local(&m, &gg, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    gg = g;
    gg.n = v3(0, 0, -1);
    CHECK_FAILS(out, hall_shade_local(&m, &gg, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    for (i = 0; i < sizeof bad_eta / sizeof bad_eta[0]; i++) {
        gg = g;
        gg.eta_v = bad_eta[i];
        CHECK_FAILS(out, hall_shade_local(&m, &gg, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                    HALL_STATUS_INVALID_ARGUMENT);
        gg = g;
        gg.eta_t = bad_eta[i];
        CHECK_FAILS(out, hall_shade_local(&m, &gg, zero, &light, 1, NULL, rgb(0, 0, 0), &out),
                    HALL_STATUS_INVALID_ARGUMENT);
    }

    /* Bad point, ambient, visibility. */
    CHECK_FAILS(out,
                hall_shade_local(&m, &g, v3(0, NAN, 0), &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(out,
                hall_shade_local(&m, &g, v3(0, 0, INFINITY), &light, 1, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, &light, 1, NULL, rgb(NAN, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, &light, 1, NULL, rgb(0, -1, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    vis = rgb(1, NAN, 1);
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, &light, 1, &vis, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    vis = rgb(1, 1, -0.5f);
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, &light, 1, &vis, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);

    /* Bad lights: unknown kind or falloff, non-finite or negative values, zero direction. The
     * second light is the bad one, so the first is already converted when it is rejected. */
    lights[0] = light;
    lights[1] = light;
    lights[1].kind = 2;
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, lights, 2, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    lights[1] = light;
    lights[1].falloff = 2;
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, lights, 2, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    lights[1] = light;
    lights[1].intensity = rgb(NAN, 1, 1);
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, lights, 2, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    lights[1] = light;
    lights[1].intensity = rgb(1, -1, 1);
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, lights, 2, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    lights[1] = light;
    lights[1].vector = v3(INFINITY, 0, 0);
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, lights, 2, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);
    lights[1] = light;
    lights[1].kind = HALL_LIGHT_KIND_DIRECTIONAL;
    lights[1].vector = zero;
    CHECK_FAILS(out, hall_shade_local(&m, &g, zero, lights, 2, NULL, rgb(0, 0, 0), &out),
                HALL_STATUS_INVALID_ARGUMENT);

    /* Shadow filter. */
    CHECK_STATUS(hall_shadow_filter(&m, -1.0f, true, NULL), HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(filter, hall_shadow_filter(NULL, -1.0f, true, &filter),
                HALL_STATUS_NULL_ARGUMENT);
    bad = matte();
    bad.ior = 0.0f;
    CHECK_FAILS(filter, hall_shadow_filter(&bad, -1.0f, true, &filter),
                HALL_STATUS_INVALID_MATERIAL);
    CHECK_FAILS(filter, hall_shadow_filter(&m, NAN, true, &filter),
                HALL_STATUS_INVALID_ARGUMENT);
}

/* ------------------------------------------------------------------------------------------ */
/* Scenes whose callbacks misbehave on purpose.                                                 */

/* What the intersect callback does for a ray; chosen per "column": a ray whose origin has
 * x ≈ i follows modes[i] (secondary rays keep their primary's column). */
typedef enum {
    HIT_GOOD,
    HIT_MISS,
    HIT_NAN_T,
    HIT_NEGATIVE_T,
    HIT_ZERO_T,
    HIT_INFINITE_T,
    HIT_INFINITE_POINT,
    HIT_NAN_POINT,
    HIT_ZERO_NORMAL,
    HIT_ZERO_SHADING_NORMAL,
    HIT_NAN_NORMAL,
    HIT_MATERIAL_PAST_TABLE,
    HIT_MATERIAL_INVALID,
    HIT_NAN_ERROR,
    HIT_NEGATIVE_ERROR,
    HIT_RETURN_7,
    HIT_AT_T_MAX,
    HIT_PAST_T_MAX,
    HIT_FAIL
} hit_mode;

typedef enum { OCC_GOOD, OCC_NAN, OCC_NEGATIVE, OCC_FAIL, OCC_RETURN_1 } occlusion_mode;
typedef enum { BG_GOOD, BG_NAN, BG_NEGATIVE } background_mode;

#define COLUMNS 8

typedef struct {
    hit_mode modes[COLUMNS];
    occlusion_mode occlusion;
    background_mode background;
    long calls[COLUMNS]; /* intersect calls per column */
} test_world;

static int column(const hall_ray *ray) {
    int c = (int)floorf(ray->origin.x + 0.5f);
    return c < 0 ? 0 : c >= COLUMNS ? COLUMNS - 1 : c;
}

/* The plane z = 0, facing +z, material 0; or misbehaving as the column's mode says. */
static int32_t world_intersect(void *user_data, const hall_ray *ray, hall_hit *hit) {
    test_world *w = (test_world *)user_data;
    int c = column(ray);
    hit_mode mode = w->modes[c];
    float t;
    w->calls[c]++;
    if (mode == HIT_FAIL) {
        return -1;
    }
    if (mode == HIT_RETURN_7) {
        return 7;
    }
    if ((mode == HIT_AT_T_MAX || mode == HIT_PAST_T_MAX) && isfinite(ray->t_max)) {
        /* A hit at the far end of a finite interval (a shadow ray walked with intersect), or
           one float past it. */
        t = mode == HIT_AT_T_MAX ? ray->t_max : nextafterf(ray->t_max, INFINITY);
        hit->t = t;
        hit->point = v3(ray->origin.x + t * ray->direction.x, ray->origin.y + t * ray->direction.y,
                        ray->origin.z + t * ray->direction.z);
        hit->geometric_normal = v3(0, 0, 1);
        hit->shading_normal = v3(0, 0, 1);
        hit->material = 0;
        hit->error = 0.0f;
        return 1;
    }
    if (mode == HIT_MISS || !(ray->direction.z < 0.0f)) {
        return 0;
    }
    t = -ray->origin.z / ray->direction.z;
    if (!(t > 0.0f && t < ray->t_max)) {
        return 0;
    }
    hit->t = t;
    hit->point = v3(ray->origin.x + t * ray->direction.x, ray->origin.y + t * ray->direction.y,
                    0.0f);
    hit->geometric_normal = v3(0, 0, 1);
    hit->shading_normal = v3(0, 0, 1);
    hit->material = 0;
    hit->error = 0.0f;
    switch (mode) {
    case HIT_NAN_T: hit->t = NAN; break;
    case HIT_NEGATIVE_T: hit->t = -1.0f; break;
    case HIT_ZERO_T: hit->t = 0.0f; break;
    case HIT_INFINITE_T: hit->t = INFINITY; break;
    case HIT_INFINITE_POINT: hit->point.y = INFINITY; break;
    case HIT_NAN_POINT: hit->point.x = NAN; break;
    case HIT_ZERO_NORMAL: hit->geometric_normal = v3(0, 0, 0); break;
    case HIT_ZERO_SHADING_NORMAL: hit->shading_normal = v3(0, 0, 0); break;
    case HIT_NAN_NORMAL: hit->geometric_normal.y = NAN; break;
    case HIT_MATERIAL_PAST_TABLE: hit->material = 2; break;
    case HIT_MATERIAL_INVALID: hit->material = 1; break;
    case HIT_NAN_ERROR: hit->error = NAN; break;
    case HIT_NEGATIVE_ERROR: hit->error = -1e-3f; break;
    default: break;
    }
    return 1;
}

static int32_t world_occlusion(void *user_data, const hall_ray *ray, hall_rgb *transmittance) {
    test_world *w = (test_world *)user_data;
    (void)ray;
    switch (w->occlusion) {
    case OCC_NAN: *transmittance = rgb(1, NAN, 1); break;
    case OCC_NEGATIVE: *transmittance = rgb(1, 1, -1); break;
    case OCC_FAIL: return -3;
    case OCC_RETURN_1: *transmittance = rgb(0, 0, 0); return 1;
    default: *transmittance = rgb(1, 1, 1); break;
    }
    return 0;
}

static void world_background(void *user_data, hall_vec3 d, hall_rgb *radiance) {
    test_world *w = (test_world *)user_data;
    (void)d;
    switch (w->background) {
    case BG_NAN: *radiance = rgb(NAN, 0, 0); break;
    case BG_NEGATIVE: *radiance = rgb(0, -1, 0); break;
    default: *radiance = rgb(0.2f, 0.3f, 0.4f); break;
    }
}

typedef struct {
    test_world world;
    hall_material table[2]; /* [0] valid, [1] invalid */
    hall_light lights[2];
    hall_scene scene;
    hall_settings settings;
} fixture;

static void fixture_init(fixture *f) {
    memset(f, 0, sizeof *f);
    f->table[0] = matte();
    f->table[1] = matte();
    f->table[1].kdr = -1.0f;
    f->lights[0].kind = HALL_LIGHT_KIND_POINT;
    f->lights[0].vector = v3(3.0f, 0.0f, 10.0f);
    f->lights[0].intensity = rgb(1, 1, 1);
    f->lights[0].falloff = HALL_FALLOFF_NONE;
    f->lights[1].kind = HALL_LIGHT_KIND_DIRECTIONAL;
    f->lights[1].vector = v3(0.0f, 0.5f, 1.0f);
    f->lights[1].intensity = rgb(0.5f, 0.5f, 0.5f);
    f->scene.user_data = &f->world;
    f->scene.intersect = world_intersect;
    f->scene.occlusion = world_occlusion;
    f->scene.background_fn = world_background;
    f->scene.materials = f->table;
    f->scene.material_count = 2;
    f->scene.lights = f->lights;
    f->scene.light_count = 2;
    f->scene.ambient = rgb(0.1f, 0.1f, 0.1f);
    f->scene.background = rgb(0, 0, 0);
    f->settings = hall_settings_default();
}

/* The primary ray of column c: straight down onto the plane. */
static hall_ray down(int c) {
    hall_ray r;
    r.origin = v3((float)c, 0.0f, 5.0f);
    r.direction = v3(0.0f, 0.0f, -1.0f);
    r.t_max = INFINITY;
    return r;
}

static int black(hall_rgb c) { return c.r == 0.0f && c.g == 0.0f && c.b == 0.0f; }
static int lit(hall_rgb c) { return c.r > 0.0f && c.g > 0.0f && c.b > 0.0f; }

/* A failed batch entry: all zero but its status. */
static int zeroed_failure(const hall_trace_result *r, hall_status want) {
    hall_trace_result z;
    memset(&z, 0, sizeof z);
    z.status = want;
    return r->status == want && black(r->color) &&
           memcmp(&r->counters, &z.counters, sizeof z.counters) == 0 &&
           memcmp(&r->terms, &z.terms, sizeof z.terms) == 0;
}

static void trace_arguments(void) {
    fixture f;
    hall_trace_result out;
    hall_ray ray;
    hall_scene sc;
    hall_settings st;
    const float bad_eps[] = {-1.0f, NAN, INFINITY};
    size_t i;

    fixture_init(&f);
    ray = down(0);
    CHECK_STATUS(hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_OK);
    CHECK(out.status == HALL_STATUS_OK && lit(out.color));

    /* NULL for every pointer. */
    CHECK_FAILS(out, hall_trace(NULL, &f.scene, &ray, &out), HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(out, hall_trace(&f.settings, NULL, &ray, &out), HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, NULL, &out), HALL_STATUS_NULL_ARGUMENT);
    CHECK_STATUS(hall_trace(&f.settings, &f.scene, &ray, NULL), HALL_STATUS_NULL_ARGUMENT);

    /* The scene: a NULL intersect callback, NULL tables with counts, counts that do not fit. */
    sc = f.scene;
    sc.intersect = NULL;
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_NULL_ARGUMENT);
    sc = f.scene;
    sc.materials = NULL;
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_NULL_ARGUMENT);
    sc = f.scene;
    sc.lights = NULL;
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_NULL_ARGUMENT);
    sc = f.scene;
    sc.light_count = SIZE_MAX;
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    sc = f.scene;
    sc.light_count = PTRDIFF_MAX / sizeof(hall_light) + 1;
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    sc = f.scene;
    sc.material_count = SIZE_MAX;
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    /* Optional callbacks may be NULL. */
    sc = f.scene;
    sc.occlusion = NULL;
    sc.background_fn = NULL;
    CHECK_STATUS(hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_OK);

    /* Ambient and background colors. */
    sc = f.scene;
    sc.ambient = rgb(NAN, 0, 0);
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    sc = f.scene;
    sc.ambient = rgb(0, -0.1f, 0);
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    sc = f.scene;
    sc.background = rgb(0, 0, INFINITY);
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    sc = f.scene;
    sc.background = rgb(-1, 0, 0);
    CHECK_FAILS(out, hall_trace(&f.settings, &sc, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);

    /* Lights: unknown kind and falloff, bad numbers, a zero direction. */
    fixture_init(&f);
    f.lights[1].kind = 2;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    fixture_init(&f);
    f.lights[0].falloff = 7;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    fixture_init(&f);
    f.lights[0].vector.z = NAN;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    fixture_init(&f);
    f.lights[0].intensity.g = -1.0f;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    fixture_init(&f);
    f.lights[1].vector = v3(0, 0, 0);
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);

    /* Settings: out-of-range enums and bad numbers. */
    fixture_init(&f);
    st = f.settings;
    st.offset = 2;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    st = f.settings;
    st.bottom = 3;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    st = f.settings;
    st.shader = 2;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    st = f.settings;
    st.color_only = 2;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    st = f.settings;
    st.outside_attenuation.kind = 3;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    for (i = 0; i < sizeof bad_eps / sizeof bad_eps[0]; i++) {
        st = f.settings;
        st.epsilon = bad_eps[i];
        CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
        st = f.settings;
        st.offset = HALL_OFFSET_FIXED;
        st.fixed_offset = bad_eps[i];
        CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
        st = f.settings;
        st.outside_attenuation.kind = HALL_ATTENUATION_KIND_EXPONENTIAL;
        st.outside_attenuation.value = rgb(1, bad_eps[i], 1);
        CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    }
    st = f.settings;
    st.outside_ior = 0.0f;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    st.outside_ior = -1.0f;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    st.outside_ior = NAN;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    st.outside_ior = INFINITY;
    CHECK_FAILS(out, hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    /* max_depth past the cap is clamped, not an error. */
    st = f.settings;
    st.max_depth = UINT32_MAX;
    CHECK_STATUS(hall_trace(&st, &f.scene, &ray, &out), HALL_STATUS_OK);

    /* The primary ray: a non-finite origin, a zero or non-finite direction. */
    ray = down(0);
    ray.origin.x = NAN;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    ray = down(0);
    ray.origin.z = INFINITY;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    ray = down(0);
    ray.direction = v3(0, 0, 0);
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    ray = down(0);
    ray.direction.y = NAN;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
    ray = down(0);
    ray.direction.y = -INFINITY;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_ARGUMENT);
}

static void trace_callbacks(void) {
    static const struct {
        hit_mode mode;
        hall_status want;
    } cases[] = {
        {HIT_NAN_T, HALL_STATUS_INVALID_HIT},
        {HIT_NEGATIVE_T, HALL_STATUS_INVALID_HIT},
        {HIT_ZERO_T, HALL_STATUS_INVALID_HIT},
        {HIT_INFINITE_T, HALL_STATUS_INVALID_HIT},
        {HIT_INFINITE_POINT, HALL_STATUS_INVALID_HIT},
        {HIT_NAN_POINT, HALL_STATUS_INVALID_HIT},
        {HIT_ZERO_NORMAL, HALL_STATUS_INVALID_HIT},
        {HIT_ZERO_SHADING_NORMAL, HALL_STATUS_INVALID_HIT},
        {HIT_NAN_NORMAL, HALL_STATUS_INVALID_HIT},
        {HIT_MATERIAL_PAST_TABLE, HALL_STATUS_INVALID_HIT},
        {HIT_MATERIAL_INVALID, HALL_STATUS_INVALID_MATERIAL},
        {HIT_NAN_ERROR, HALL_STATUS_INVALID_HIT},
        {HIT_NEGATIVE_ERROR, HALL_STATUS_INVALID_HIT},
        {HIT_RETURN_7, HALL_STATUS_INVALID_HIT},
        {HIT_FAIL, HALL_STATUS_CALLBACK_FAILED},
    };
    fixture f;
    hall_trace_result out;
    hall_ray ray = down(0);
    size_t i;

    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        fixture_init(&f);
        f.world.modes[0] = cases[i].mode;
        fill(&out, sizeof out);
        CHECK_STATUS(hall_trace(&f.settings, &f.scene, &ray, &out), cases[i].want);
        CHECK(untouched(&out, sizeof out));
        /* Without an occlusion callback hall walks shadow rays with intersect: same answer. */
        f.scene.occlusion = NULL;
        fill(&out, sizeof out);
        CHECK_STATUS(hall_trace(&f.settings, &f.scene, &ray, &out), cases[i].want);
        CHECK(untouched(&out, sizeof out));
    }

    /* Occlusion: NaN or negative transmittance, failure. */
    fixture_init(&f);
    f.world.occlusion = OCC_NAN;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_HIT);
    f.world.occlusion = OCC_NEGATIVE;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_HIT);
    f.world.occlusion = OCC_FAIL;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_CALLBACK_FAILED);
    /* A positive return is outside the contract (0 or negative), not a way to say "occluded". */
    f.world.occlusion = OCC_RETURN_1;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_HIT);

    /* The far end of the interval: a hit at exactly t_max is accepted (intersectors such as
       Embree treat it as inclusive) and blocks the point light; one float past it is invalid.
       Shadow rays walked with intersect carry the finite t_max (the distance to the light). */
    fixture_init(&f);
    f.scene.occlusion = NULL;
    CHECK_STATUS(hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_OK);
    {
        hall_rgb lit_by_both = out.color;
        f.world.modes[0] = HIT_AT_T_MAX;
        CHECK_STATUS(hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_OK);
        CHECK(out.color.r < lit_by_both.r && out.color.g < lit_by_both.g);
        CHECK(lit(out.color));
    }
    f.world.modes[0] = HIT_PAST_T_MAX;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_HIT);

    /* Background: a ray that misses sees NaN or negative radiance. */
    fixture_init(&f);
    f.world.modes[0] = HIT_MISS;
    CHECK_STATUS(hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_OK);
    CHECK(lit(out.color) && lit(out.background));
    f.world.background = BG_NAN;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_HIT);
    f.world.background = BG_NEGATIVE;
    CHECK_FAILS(out, hall_trace(&f.settings, &f.scene, &ray, &out), HALL_STATUS_INVALID_HIT);
}

static void batches(void) {
    fixture f;
    hall_ray rays[4];
    hall_trace_result results[4];
    int i;

    /* One ray with an unusable hit, one invalid ray, two good ones: every ray is traced, the bad
     * ones get their own status and a zero result, the call returns the first failure. */
    fixture_init(&f);
    for (i = 0; i < 4; i++) {
        rays[i] = down(i);
    }
    f.world.modes[1] = HIT_NAN_T;
    rays[2].direction = v3(0, 0, 0);
    fill(results, sizeof results);
    CHECK_STATUS(hall_trace_batch(&f.settings, &f.scene, rays, 4, results),
                 HALL_STATUS_INVALID_HIT);
    CHECK(results[0].status == HALL_STATUS_OK && lit(results[0].color));
    CHECK(zeroed_failure(&results[1], HALL_STATUS_INVALID_HIT));
    CHECK(zeroed_failure(&results[2], HALL_STATUS_INVALID_ARGUMENT));
    CHECK(results[3].status == HALL_STATUS_OK && lit(results[3].color));
    CHECK(f.world.calls[3] > 0);
    {
        /* The good rays get what one-ray calls give. */
        hall_trace_result one;
        CHECK_STATUS(hall_trace(&f.settings, &f.scene, &rays[3], &one), HALL_STATUS_OK);
        CHECK(memcmp(&results[3].color, &one.color, sizeof one.color) == 0);
    }

    /* The invalid ray first: the call returns its status. */
    fixture_init(&f);
    for (i = 0; i < 4; i++) {
        rays[i] = down(i);
    }
    rays[0].origin.y = INFINITY;
    f.world.modes[2] = HIT_MATERIAL_INVALID;
    CHECK_STATUS(hall_trace_batch(&f.settings, &f.scene, rays, 4, results),
                 HALL_STATUS_INVALID_ARGUMENT);
    CHECK(zeroed_failure(&results[0], HALL_STATUS_INVALID_ARGUMENT));
    CHECK(results[1].status == HALL_STATUS_OK && lit(results[1].color));
    CHECK(zeroed_failure(&results[2], HALL_STATUS_INVALID_MATERIAL));
    CHECK(results[3].status == HALL_STATUS_OK && lit(results[3].color));

    /* A callback failure stops the batch: that ray and every later one get CALLBACK_FAILED,
     * and the later rays are not traced. */
    fixture_init(&f);
    for (i = 0; i < 4; i++) {
        rays[i] = down(i);
    }
    f.world.modes[1] = HIT_FAIL;
    fill(results, sizeof results);
    CHECK_STATUS(hall_trace_batch(&f.settings, &f.scene, rays, 4, results),
                 HALL_STATUS_CALLBACK_FAILED);
    CHECK(results[0].status == HALL_STATUS_OK && lit(results[0].color));
    CHECK(zeroed_failure(&results[1], HALL_STATUS_CALLBACK_FAILED));
    CHECK(zeroed_failure(&results[2], HALL_STATUS_CALLBACK_FAILED));
    CHECK(zeroed_failure(&results[3], HALL_STATUS_CALLBACK_FAILED));
    CHECK(f.world.calls[1] == 1 && f.world.calls[2] == 0 && f.world.calls[3] == 0);

    /* An unusable hit before the callback failure: the call returns the first failure. */
    fixture_init(&f);
    for (i = 0; i < 4; i++) {
        rays[i] = down(i);
    }
    f.world.modes[1] = HIT_NAN_T;
    f.world.modes[2] = HIT_FAIL;
    CHECK_STATUS(hall_trace_batch(&f.settings, &f.scene, rays, 4, results),
                 HALL_STATUS_INVALID_HIT);
    CHECK(results[0].status == HALL_STATUS_OK && lit(results[0].color));
    CHECK(zeroed_failure(&results[1], HALL_STATUS_INVALID_HIT));
    CHECK(zeroed_failure(&results[2], HALL_STATUS_CALLBACK_FAILED));
    CHECK(zeroed_failure(&results[3], HALL_STATUS_CALLBACK_FAILED));
    CHECK(f.world.calls[3] == 0);

    /* An occlusion failure stops it too. */
    fixture_init(&f);
    for (i = 0; i < 4; i++) {
        rays[i] = down(i);
    }
    f.world.occlusion = OCC_FAIL;
    CHECK_STATUS(hall_trace_batch(&f.settings, &f.scene, rays, 4, results),
                 HALL_STATUS_CALLBACK_FAILED);
    for (i = 0; i < 4; i++) {
        CHECK(zeroed_failure(&results[i], HALL_STATUS_CALLBACK_FAILED));
    }
    CHECK(f.world.calls[1] == 0);

    /* An invalid call writes nothing. */
    fixture_init(&f);
    for (i = 0; i < 4; i++) {
        rays[i] = down(i);
    }
    CHECK_FAILS(results, hall_trace_batch(NULL, &f.scene, rays, 4, results),
                HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(results, hall_trace_batch(&f.settings, NULL, rays, 4, results),
                HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(results, hall_trace_batch(&f.settings, &f.scene, NULL, 4, results),
                HALL_STATUS_NULL_ARGUMENT);
    CHECK_STATUS(hall_trace_batch(&f.settings, &f.scene, rays, 4, NULL),
                 HALL_STATUS_NULL_ARGUMENT);
    CHECK_STATUS(hall_trace_batch(&f.settings, &f.scene, NULL, 0, NULL), HALL_STATUS_OK);
    CHECK_FAILS(results, hall_trace_batch(&f.settings, &f.scene, rays, SIZE_MAX, results),
                HALL_STATUS_INVALID_ARGUMENT);
    /* A count whose rays fit in memory but whose results do not. */
    CHECK_FAILS(results,
                hall_trace_batch(&f.settings, &f.scene, rays,
                                 PTRDIFF_MAX / sizeof(hall_trace_result) + 1, results),
                HALL_STATUS_INVALID_ARGUMENT);
    f.settings.bottom = 9;
    CHECK_FAILS(results, hall_trace_batch(&f.settings, &f.scene, rays, 4, results),
                HALL_STATUS_INVALID_ARGUMENT);
    fixture_init(&f);
    f.scene.intersect = NULL;
    CHECK_FAILS(results, hall_trace_batch(&f.settings, &f.scene, rays, 4, results),
                HALL_STATUS_NULL_ARGUMENT);
    fixture_init(&f);
    f.lights[0].kind = 5;
    CHECK_FAILS(results, hall_trace_batch(&f.settings, &f.scene, rays, 4, results),
                HALL_STATUS_INVALID_ARGUMENT);
}

int main(void) {
    statuses_and_version();
    helpers();
    materials();
    shading();
    trace_arguments();
    trace_callbacks();
    batches();
    printf("bad_input: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
