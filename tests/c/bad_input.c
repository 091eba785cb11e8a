/*
 * bad_input.c: every bad input of the C ABI (version 2) gets its documented status, and, for
 * the entry points that take a hall_error, its documented detail (hall_detail), ray kind, depth
 * and index; every fallible call leaves its outputs untouched on failure (checked by filling
 * them with a sentinel byte pattern first). The scene callbacks also check what hall hands
 * them (unit directions, ray->primary, zeroed hits) on every call.
 *
 * Prints one line per group and a final "N passed, M failed" line; exits non-zero on any
 * failure. Run by tests/capi.rs (c_bad_input_program_gets_the_documented_statuses).
 *
 * A check that fails because the library does not do what hall.h says is kept, and marked
 * with a comment starting with "BUG:".
 */

#include "hall.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* _Static_assert is C11; under -std=c99 -pedantic use the negative-array-size trick. */
#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define STATIC_ASSERT(cond, name) _Static_assert(cond, #name)
#else
#define STATIC_ASSERT(cond, name) typedef char static_assert_##name[(cond) ? 1 : -1]
#endif

/* The layouts of ABI version 2 (src/ffi asserts the same numbers). */
STATIC_ASSERT(HALL_ABI_VERSION == 2, abi_version);
STATIC_ASSERT(sizeof(hall_vec3) == 12, vec3);
STATIC_ASSERT(sizeof(hall_rgb) == 12, rgb);
STATIC_ASSERT(sizeof(hall_fresnel) == 40, fresnel);
STATIC_ASSERT(sizeof(hall_attenuation) == 16, attenuation);
STATIC_ASSERT(sizeof(hall_material) == 156, material);
STATIC_ASSERT(sizeof(hall_light) == 32, light);
STATIC_ASSERT(sizeof(hall_ray) == 40, ray);
STATIC_ASSERT(sizeof(hall_hit) == 80, hit);
STATIC_ASSERT(sizeof(hall_settings) == 68, settings);
STATIC_ASSERT(sizeof(hall_dispersion) == 40, dispersion);
STATIC_ASSERT(offsetof(hall_settings, size) == 0, settings_size_first);
STATIC_ASSERT(offsetof(hall_scene_desc, size) == 0, scene_desc_size_first);
STATIC_ASSERT(sizeof(hall_error) == 40, error);
STATIC_ASSERT(sizeof(hall_counters) == 104, counters);
STATIC_ASSERT(sizeof(hall_trace_result) == 344, trace_result);
STATIC_ASSERT(sizeof(hall_terms) == 84, terms);
STATIC_ASSERT(sizeof(hall_shading_geometry) == 32, shading_geometry);
STATIC_ASSERT(sizeof(hall_status) == 4, status);
#if UINTPTR_MAX == 0xFFFFFFFFFFFFFFFFu
STATIC_ASSERT(sizeof(hall_scene_desc) == 104, scene_desc);
#endif

/* hall.h declares only hall_ and HALL_ names: a host may use any other, even the names of
 * hall's Rust types (cbindgen once leaked `typedef struct Medium Medium;`). */
typedef struct Medium {
    float ior;
} Medium;
typedef float Attenuation;
typedef int Problem;
typedef int Fail;

/* ------------------------------------------------------------------------------------------ */
/* Checking and reporting.                                                                      */

static int passed, failed;
static const char *g_case = ""; /* what is being checked, printed with a failure */

static void failure_at(const char *file, int line) {
    failed++;
    fprintf(stderr, "%s:%d: %s%s", file, line, g_case, g_case[0] ? ": " : "");
}

#define CHECK(cond)                                                                            \
    do {                                                                                       \
        if (cond) {                                                                            \
            passed++;                                                                          \
        } else {                                                                               \
            failure_at(__FILE__, __LINE__);                                                    \
            fprintf(stderr, "CHECK failed: %s\n", #cond);                                      \
        }                                                                                      \
    } while (0)

/* Checks that `call` returns status `want` (for the entry points without a hall_error). */
#define CHECK_STATUS(call, want)                                                               \
    do {                                                                                       \
        hall_status got_ = (call);                                                             \
        if (got_ == (hall_status)(want)) {                                                     \
            passed++;                                                                          \
        } else {                                                                               \
            failure_at(__FILE__, __LINE__);                                                    \
            fprintf(stderr, "%s returned \"%s\" (%u), want %s\n", #call, hall_status_str(got_), \
                    (unsigned)got_, #want);                                                    \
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

static int all_zero(const void *p, size_t n) {
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++) {
        if (b[i] != 0) {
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

/* `ANY` in an expected detail, kind or depth: the contract does not say which (the detail must
 * still be one hall_detail_str knows). */
#define ANY 0xFFFFFFFFu
#define NO_INDEX UINT64_MAX

static int known_detail(uint32_t d) { return strcmp(hall_detail_str(d), "unknown detail") != 0; }

static const char *kind_name(uint32_t k) {
    switch (k) {
    case HALL_RAY_KIND_PRIMARY: return "primary";
    case HALL_RAY_KIND_REFLECTION: return "reflection";
    case HALL_RAY_KIND_TRANSMISSION: return "transmission";
    case HALL_RAY_KIND_SHADOW: return "shadow";
    default: return "?";
    }
}

/* What a hall_error holds beside its detail, ray and index: the field the check is about, and
 * for HALL_DETAIL_MATERIAL_ID the index the hit named and the table's size. */
typedef struct {
    uint32_t field, material, material_count;
} extra_t;
static const extra_t NO_EXTRA = {0, 0, 0};

static extra_t at_field(uint32_t field) {
    extra_t x = NO_EXTRA;
    x.field = field;
    return x;
}

/* What HALL_DETAIL_MATERIAL_ID reports: the hit's material field, its index, the table's size. */
static extra_t material_past(uint32_t index, uint32_t count) {
    extra_t x = at_field(HALL_FIELD_HIT_MATERIAL);
    x.material = index;
    x.material_count = count;
    return x;
}

/* Compares a call's status and its hall_error with what is wanted. One check per call. */
static void expect_error(const char *file, int line, const char *call, hall_status got,
                         const hall_error *e, hall_status want, uint32_t detail, uint32_t kind,
                         uint32_t depth, uint64_t index, extra_t x) {
    /* A batch that returns RAYS_FAILED describes its first failed ray in *e, with that ray's
     * own status (checked exactly where the caller knows it). */
    int status_ok = want == HALL_STATUS_RAYS_FAILED
                        ? e->status != HALL_STATUS_OK && e->status != HALL_STATUS_RAYS_FAILED
                        : e->status == want;
    int ok = got == want && status_ok &&
             (detail == ANY ? known_detail(e->detail) : e->detail == detail) &&
             (kind == ANY ? e->ray_kind <= HALL_RAY_KIND_SHADOW : e->ray_kind == kind) &&
             (depth == ANY || e->depth == depth) && e->index == index &&
             (x.field == ANY ? strcmp(hall_field_str(e->field), "unknown field") != 0
                             : e->field == x.field) &&
             e->material == x.material && e->material_count == x.material_count &&
             e->reserved == 0;
    if (ok) {
        passed++;
        return;
    }
    failure_at(file, line);
    fprintf(stderr, "%s\n", call);
    fprintf(stderr,
            "    got:  %s (%u); error {status %u, detail %u \"%s\", ray_kind %u (%s), depth %u, "
            "index %llu, field %u \"%s\", material %u of %u, reserved %u}\n",
            hall_status_str(got), (unsigned)got, (unsigned)e->status, (unsigned)e->detail,
            hall_detail_str(e->detail), (unsigned)e->ray_kind, kind_name(e->ray_kind),
            (unsigned)e->depth, (unsigned long long)e->index, (unsigned)e->field,
            hall_field_str(e->field), (unsigned)e->material, (unsigned)e->material_count,
            (unsigned)e->reserved);
    fprintf(stderr, "    want: %s (%u); error {detail ", hall_status_str(want), (unsigned)want);
    if (detail == ANY) {
        fprintf(stderr, "any");
    } else {
        fprintf(stderr, "%u \"%s\"", (unsigned)detail, hall_detail_str(detail));
    }
    fprintf(stderr, ", ray_kind ");
    if (kind == ANY) {
        fprintf(stderr, "any");
    } else {
        fprintf(stderr, "%u (%s)", (unsigned)kind, kind_name(kind));
    }
    fprintf(stderr, ", depth ");
    if (depth == ANY) {
        fprintf(stderr, "any");
    } else {
        fprintf(stderr, "%u", (unsigned)depth);
    }
    fprintf(stderr, ", index %llu, field ", (unsigned long long)index);
    if (x.field == ANY) {
        fprintf(stderr, "any");
    } else {
        fprintf(stderr, "%u \"%s\"", (unsigned)x.field, hall_field_str(x.field));
    }
    fprintf(stderr, ", material %u of %u}\n", (unsigned)x.material,
            (unsigned)x.material_count);
}

/* Fills `err` with the sentinel, runs `call` and checks its status and every field of `err`
 * (`x`: the field, material and material count wanted). */
#define EXPECT_ALL(err, call, st, det, kind, depth, index, x)                                  \
    do {                                                                                       \
        hall_status got_;                                                                      \
        fill(&(err), sizeof(err));                                                             \
        got_ = (call);                                                                         \
        expect_error(__FILE__, __LINE__, #call, got_, &(err), (hall_status)(st), (det),        \
                     (kind), (depth), (index), (x));                                           \
    } while (0)
#define EXPECT_FULL(err, call, st, det, kind, depth, index)                                    \
    EXPECT_ALL(err, call, st, det, kind, depth, index, NO_EXTRA)
#define EXPECT(err, call, st, det) EXPECT_FULL(err, call, st, det, 0u, 0u, NO_INDEX)
#define EXPECT_AT(err, call, st, det, index) EXPECT_FULL(err, call, st, det, 0u, 0u, index)
/* As EXPECT and EXPECT_AT, for a check about the field `fld` (a hall_field value). */
#define EXPECT_FIELD(err, call, st, det, fld)                                                  \
    EXPECT_ALL(err, call, st, det, 0u, 0u, NO_INDEX, at_field(fld))
#define EXPECT_FIELD_AT(err, call, st, det, fld, index)                                        \
    EXPECT_ALL(err, call, st, det, 0u, 0u, index, at_field(fld))
#define EXPECT_OK(err, call) EXPECT(err, call, HALL_STATUS_OK, 0u)
/* As EXPECT_FIELD, with the output `obj` filled with the sentinel first and checked untouched. */
#define EXPECT_UNTOUCHED_FIELD(obj, err, call, st, det, fld)                                   \
    do {                                                                                       \
        fill(&(obj), sizeof(obj));                                                             \
        EXPECT_FIELD(err, call, st, det, fld);                                                 \
        CHECK(untouched(&(obj), sizeof(obj)));                                                 \
    } while (0)
/* As EXPECT, with the output `obj` filled with the sentinel first and checked untouched. */
#define EXPECT_UNTOUCHED(obj, err, call, st, det)                                              \
    do {                                                                                       \
        fill(&(obj), sizeof(obj));                                                             \
        EXPECT(err, call, st, det);                                                            \
        CHECK(untouched(&(obj), sizeof(obj)));                                                 \
    } while (0)

/* The defaults, as hall_settings_init writes them. */
static hall_settings default_settings(void) {
    hall_settings s;
    memset(&s, 0, sizeof s);
    CHECK(hall_settings_init(&s, sizeof s) == HALL_STATUS_OK);
    return s;
}

/* ------------------------------------------------------------------------------------------ */
/* Small values.                                                                                */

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

static hall_vec3 scale(hall_vec3 v, float s) { return v3(v.x * s, v.y * s, v.z * s); }

static double length(hall_vec3 v) {
    double x = v.x, y = v.y, z = v.z;
    return sqrt(x * x + y * y + z * z);
}

static int is_zero_vec(hall_vec3 v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }
static int black(hall_rgb c) { return c.r == 0.0f && c.g == 0.0f && c.b == 0.0f; }
static int lit(hall_rgb c) { return c.r > 0.0f && c.g > 0.0f && c.b > 0.0f; }
static int same_rgb(hall_rgb a, hall_rgb b) { return memcmp(&a, &b, sizeof a) == 0; }

static int close_rgb(hall_rgb a, hall_rgb b, float rel) {
    return fabsf(a.r - b.r) <= rel * fabsf(b.r) + 1e-7f &&
           fabsf(a.g - b.g) <= rel * fabsf(b.g) + 1e-7f &&
           fabsf(a.b - b.b) <= rel * fabsf(b.b) + 1e-7f;
}

/* A valid material to break one field at a time. */
static hall_material preset(uint32_t p, hall_rgb c) {
    hall_material m;
    hall_material_preset(p, c, &m);
    return m;
}
static hall_material matte(void) { return preset(HALL_PRESET_MATTE, rgb(0.5f, 0.5f, 0.5f)); }

static hall_light point_light(void) {
    hall_light l;
    memset(&l, 0, sizeof l);
    l.kind = HALL_LIGHT_KIND_POINT;
    l.vector = v3(3.0f, 0.0f, 10.0f);
    l.intensity = rgb(1, 1, 1);
    l.falloff = HALL_FALLOFF_NONE;
    return l;
}

static hall_light directional_light(void) {
    hall_light l;
    memset(&l, 0, sizeof l);
    l.kind = HALL_LIGHT_KIND_DIRECTIONAL;
    l.vector = v3(0.0f, 0.5f, 1.0f);
    l.intensity = rgb(0.5f, 0.5f, 0.5f);
    l.falloff = HALL_FALLOFF_NONE;
    return l;
}

/* ------------------------------------------------------------------------------------------ */
/* A world whose callbacks misbehave on purpose, and check what hall hands them.               */

/* What the intersect callback answers for the targeted ray (see test_world). */
typedef enum {
    HIT_GOOD, /* the scene's answer (the floor, the ceiling or a miss) */
    HIT_MISS,
    /* Accepted oddities. */
    HIT_AT_T_MAX,          /* exactly at a finite t_max (else a miss) */
    HIT_LONG_NORMALS,      /* normals of length 1.004 */
    HIT_DIFFUSE,           /* a valid diffuse override (1, 0, 0) */
    HIT_UNFLAGGED_DIFFUSE, /* garbage in `diffuse` without the flag */
    HIT_ERROR_1E_3,        /* a small error bound */
    HIT_ERROR_20,          /* an error bound larger than the distance to the light */
        HIT_ERROR_3E38,        /* a finite error bound whose offset overflows */
    /* Invalid hits, in check order (combined faults apply in this order). */
    HIT_T_NAN,
    HIT_T_ZERO,
    HIT_T_NEGATIVE_ZERO,
    HIT_T_NEGATIVE,
    HIT_T_INFINITE,
    HIT_T_PAST_T_MAX, /* one float past a finite t_max (else a miss) */
    HIT_POINT_NAN,
    HIT_POINT_INFINITE,
    HIT_POINT_NEGATIVE_INFINITE,
    HIT_ERROR_NAN,
    HIT_ERROR_NEGATIVE,
    HIT_ERROR_INFINITE,
    HIT_GN_ZERO,
    HIT_GN_NAN,
    HIT_GN_INFINITE,
    HIT_SN_ZERO,
    HIT_SN_NAN,
    HIT_SN_INFINITE,
    HIT_MATERIAL_PAST_TABLE,
    HIT_MATERIAL_MAX,
    HIT_FLAGS_2,
    HIT_FLAGS_HIGH,
    HIT_FLAGS_DIFFUSE_AND_2,
    HIT_RESERVED_FIRST, /* reserved[0] set */
    HIT_RESERVED_LAST,  /* reserved[3] set */
    HIT_DIFFUSE_NAN,
    HIT_DIFFUSE_NEGATIVE,
    HIT_DIFFUSE_INFINITE,
    HIT_RETURN_2,
    HIT_RETURN_7,
    HIT_RETURN_INT32_MAX,
    HIT_FAIL,
    HIT_FAIL_INT32_MIN
} hit_mode;

typedef enum {
    OCC_GOOD,
    OCC_NAN,
    OCC_NEGATIVE,
    OCC_INFINITE,
    OCC_ABOVE_ONE,
    OCC_FAIL,
    OCC_RETURN_1
} occlusion_mode;
typedef enum { BG_GOOD, BG_NAN, BG_NEGATIVE, BG_INFINITE } background_mode;

#define COLUMNS 8
#define CEILING 20.0f
enum { MAT_MATTE = 0, MAT_MIRROR = 1, MAT_PLASTIC = 2, MAT_GLASS = 3, MATERIALS = 4 };

/* The floor z = 0 (facing +z, material floor[c]) and, when `ceiling` is set, the ceiling
 * z = CEILING (facing -z, material ceiling_material); when `pane` is set, shadow rays from below
 * z = 0.5 cross a glass pane at z = 1 (seen by shadow rays only). A ray's column c is its
 * origin's x rounded: primary rays of column c start at x = c and every ray of their tree stays
 * in it. In column c, the ray of kind target_kind[c] and depth target_depth[c] (and an origin
 * at z >= target_min_z) gets the answer modes[c] (and modes2[c]). */
typedef struct {
    hit_mode modes[COLUMNS], modes2[COLUMNS];
    uint32_t target_kind[COLUMNS], target_depth[COLUMNS];
    uint32_t floor[COLUMNS];
    hall_vec3 floor_normal;
    int ceiling;
    uint32_t ceiling_material;
    float ceiling_z; /* CEILING */
    int pane;
    float target_min_z;
    hall_rgb background_in; /* what the background callback must find in *radiance */
    uint32_t material_count;
    occlusion_mode occlusion;
    int occlusion_depth; /* the occlusion mode applies at this depth only, or at all if < 0 */
    background_mode background;
    int expect_primary; /* what ray->primary must be: this, or the column when < 0 (batches) */
    /* What happened. */
    long calls[COLUMNS];    /* intersect calls per column */
    long targeted[COLUMNS]; /* intersect calls for the targeted ray, per column */
    long odd_answers;       /* answers from `modes` given */
    long occlusion_calls, background_calls;
    long bad_direction, bad_primary, bad_origin, bad_t_max, bad_ray, dirty_hit;
    uint32_t deepest;     /* the largest ray->depth seen */
    uint32_t odd_material; /* the material of the odd answer */
    int own_tally;        /* its group checks these counts itself: not in the g_ totals */
} test_world;

/* Over the whole program (but own_tally worlds), every callback call. */
static long g_rays_checked, g_bad_direction, g_bad_primary, g_bad_origin, g_bad_t_max, g_bad_ray,
    g_dirty_hit;

/* Counts one contract violation in the world and, unless it tallies its own, the totals. */
#define VIOLATION(w, counter)                                                                      do {                                                                                               (w)->counter++;                                                                                if (!(w)->own_tally) {                                                                             g_##counter++;                                                                             }                                                                                          } while (0)

static int column(const hall_ray *ray) {
    int c = (int)floorf(ray->origin.x + 0.5f);
    return c < 0 ? 0 : c >= COLUMNS ? COLUMNS - 1 : c;
}

static void check_direction(test_world *w, hall_vec3 d) {
    g_rays_checked++;
    if (!(fabs(length(d) - 1.0) < 1e-6)) {
        VIOLATION(w, bad_direction);
    }
}

/* What every ray handed to a callback must be: a unit direction, a finite origin, a positive
 * t_max (infinite for primary rays), a known kind with a consistent depth, and the index of its
 * primary ray. */
static void check_ray(test_world *w, const hall_ray *ray, int shadow_query) {
    uint32_t want_primary =
        w->expect_primary < 0 ? (uint32_t)column(ray) : (uint32_t)w->expect_primary;
    int bad = 0;
    check_direction(w, ray->direction);
    if (ray->primary != want_primary) {
        VIOLATION(w, bad_primary);
    }
    if (!isfinite(ray->origin.x) || !isfinite(ray->origin.y) || !isfinite(ray->origin.z)) {
        VIOLATION(w, bad_origin);
    }
    /* (0, t_max] must be an interval: "the distance to a light for shadow rays". */
    if (!(ray->t_max > 0.0f)) {
        VIOLATION(w, bad_t_max);
    }
    if (ray->kind > HALL_RAY_KIND_SHADOW || ray->depth > HALL_MAX_DEPTH_CAP) {
        bad = 1;
    }
    if (ray->kind == HALL_RAY_KIND_PRIMARY && (ray->depth != 0 || ray->t_max != INFINITY)) {
        bad = 1;
    }
    if ((ray->kind == HALL_RAY_KIND_REFLECTION || ray->kind == HALL_RAY_KIND_TRANSMISSION) &&
        ray->depth == 0) {
        bad = 1;
    }
    if (shadow_query && ray->kind != HALL_RAY_KIND_SHADOW) {
        bad = 1;
    }
    if (bad) {
        VIOLATION(w, bad_ray);
    }
    if (ray->depth > w->deepest) {
        w->deepest = ray->depth;
    }
}

static hall_vec3 at(const hall_ray *ray, float t) {
    return v3(ray->origin.x + t * ray->direction.x, ray->origin.y + t * ray->direction.y,
              ray->origin.z + t * ray->direction.z);
}

static void set_t(hall_hit *hit, const hall_ray *ray, float t) {
    hit->t = t;
    hit->point = at(ray, t);
}

/* The scene's own answer. */
static int32_t scene_hit(const test_world *w, int c, const hall_ray *ray, hall_hit *hit) {
    float t;
    if (w->pane && ray->kind == HALL_RAY_KIND_SHADOW && ray->origin.z < 0.5f &&
        ray->direction.z > 0.0f) {
        t = (1.0f - ray->origin.z) / ray->direction.z;
        if (!(t > 0.0f && t < ray->t_max)) {
            return 0;
        }
        set_t(hit, ray, t);
        hit->point.z = 1.0f;
        hit->geometric_normal = v3(0, 0, 1);
        hit->shading_normal = v3(0, 0, 1);
        hit->material = MAT_GLASS;
        return 1;
    }
    if (ray->direction.z < 0.0f) {
        t = -ray->origin.z / ray->direction.z;
        if (!(t > 0.0f && t < ray->t_max)) {
            return 0;
        }
        set_t(hit, ray, t);
        hit->point.z = 0.0f;
        hit->geometric_normal = w->floor_normal;
        hit->shading_normal = w->floor_normal;
        hit->material = w->floor[c];
        return 1;
    }
    if (ray->direction.z > 0.0f && w->ceiling) {
        t = (w->ceiling_z - ray->origin.z) / ray->direction.z;
        if (!(t > 0.0f && t < ray->t_max)) {
            return 0;
        }
        set_t(hit, ray, t);
        hit->point.z = w->ceiling_z;
        hit->geometric_normal = v3(0, 0, -1);
        hit->shading_normal = v3(0, 0, -1);
        hit->material = w->ceiling_material;
        return 1;
    }
    return 0;
}

/* Applies one mode to the odd answer; returns the callback's return value. */
static int32_t corrupt(const test_world *w, const hall_ray *ray, hall_hit *hit, hit_mode mode,
                       int32_t rc) {
    switch (mode) {
    case HIT_GOOD: break;
    case HIT_MISS: return 0;
    case HIT_AT_T_MAX:
        if (!isfinite(ray->t_max)) {
            return 0;
        }
        set_t(hit, ray, ray->t_max);
        break;
    case HIT_LONG_NORMALS:
        hit->geometric_normal = scale(hit->geometric_normal, 1.004f);
        hit->shading_normal = scale(hit->shading_normal, 1.004f);
        break;
    case HIT_DIFFUSE:
        hit->flags = HALL_HIT_FLAG_DIFFUSE;
        hit->diffuse = rgb(1, 0, 0);
        break;
    case HIT_UNFLAGGED_DIFFUSE: hit->diffuse = rgb(NAN, -1.0f, INFINITY); break;
    case HIT_ERROR_1E_3: hit->error = 1e-3f; break;
    case HIT_ERROR_20: hit->error = 20.0f; break;
    case HIT_ERROR_3E38: hit->error = 3e38f; break;
    case HIT_T_NAN: hit->t = NAN; break;
    case HIT_T_ZERO: hit->t = 0.0f; break;
    case HIT_T_NEGATIVE_ZERO: hit->t = -0.0f; break;
    case HIT_T_NEGATIVE: hit->t = -1.0f; break;
    case HIT_T_INFINITE: hit->t = INFINITY; break;
    case HIT_T_PAST_T_MAX:
        if (!isfinite(ray->t_max)) {
            return 0;
        }
        set_t(hit, ray, nextafterf(ray->t_max, INFINITY));
        break;
    case HIT_POINT_NAN: hit->point.x = NAN; break;
    case HIT_POINT_INFINITE: hit->point.y = INFINITY; break;
    case HIT_POINT_NEGATIVE_INFINITE: hit->point.z = -INFINITY; break;
    case HIT_ERROR_NAN: hit->error = NAN; break;
    case HIT_ERROR_NEGATIVE: hit->error = -1e-3f; break;
    case HIT_ERROR_INFINITE: hit->error = INFINITY; break;
    case HIT_GN_ZERO: hit->geometric_normal = v3(0, 0, 0); break;
    case HIT_GN_NAN: hit->geometric_normal.y = NAN; break;
    case HIT_GN_INFINITE: hit->geometric_normal.x = INFINITY; break;
    case HIT_SN_ZERO: hit->shading_normal = v3(0, 0, 0); break;
    case HIT_SN_NAN: hit->shading_normal.z = NAN; break;
    case HIT_SN_INFINITE: hit->shading_normal.y = -INFINITY; break;
    case HIT_MATERIAL_PAST_TABLE: hit->material = w->material_count; break;
    case HIT_MATERIAL_MAX: hit->material = UINT32_MAX; break;
    case HIT_FLAGS_2: hit->flags = 2; break;
    case HIT_FLAGS_HIGH: hit->flags = 0x80000000u; break;
    case HIT_FLAGS_DIFFUSE_AND_2:
        hit->flags = HALL_HIT_FLAG_DIFFUSE | 2u;
        hit->diffuse = rgb(0.5f, 0.5f, 0.5f);
        break;
    case HIT_RESERVED_FIRST: hit->reserved[0] = 1; break;
    case HIT_RESERVED_LAST: hit->reserved[3] = UINT32_MAX; break;
    case HIT_DIFFUSE_NAN:
        hit->flags = HALL_HIT_FLAG_DIFFUSE;
        hit->diffuse = rgb(0.5f, NAN, 0.5f);
        break;
    case HIT_DIFFUSE_NEGATIVE:
        hit->flags = HALL_HIT_FLAG_DIFFUSE;
        hit->diffuse = rgb(-0.5f, 0.5f, 0.5f);
        break;
    case HIT_DIFFUSE_INFINITE:
        hit->flags = HALL_HIT_FLAG_DIFFUSE;
        hit->diffuse = rgb(0.5f, 0.5f, INFINITY);
        break;
    case HIT_RETURN_2: return 2;
    case HIT_RETURN_7: return 7;
    case HIT_RETURN_INT32_MAX: return INT32_MAX;
    case HIT_FAIL: return -1;
    case HIT_FAIL_INT32_MIN: return INT32_MIN;
    }
    return rc;
}

/* The odd answer for the targeted ray: a proper hit (facing the ray, matte, at half a finite
 * t_max or at t = 1) changed by modes[c], then modes2[c], in check order. */
static int32_t odd_hit(test_world *w, int c, const hall_ray *ray, hall_hit *hit) {
    hit_mode a = w->modes[c], b = w->modes2[c];
    int32_t rc = 1;
    w->odd_answers++;
    set_t(hit, ray, isfinite(ray->t_max) ? 0.5f * ray->t_max : 1.0f);
    hit->geometric_normal = scale(ray->direction, -1.0f);
    hit->shading_normal = hit->geometric_normal;
    hit->material = w->odd_material;
    if (b != HIT_GOOD && b < a) {
        hit_mode x = a;
        a = b;
        b = x;
    }
    rc = corrupt(w, ray, hit, a, rc);
    if (rc == 1 && b != HIT_GOOD) {
        rc = corrupt(w, ray, hit, b, rc);
    }
    return rc;
}

static int32_t world_intersect(void *user_data, const hall_ray *ray, hall_hit *hit) {
    test_world *w = (test_world *)user_data;
    int c = column(ray);
    check_ray(w, ray, 0);
    /* hall zeroes the hit before each call. */
    if (!all_zero(hit, sizeof *hit)) {
        VIOLATION(w, dirty_hit);
    }
    w->calls[c]++;
    if (ray->kind == w->target_kind[c] && ray->depth == w->target_depth[c] &&
        ray->origin.z >= w->target_min_z) {
        w->targeted[c]++;
        if (w->modes[c] != HIT_GOOD) {
            return odd_hit(w, c, ray, hit);
        }
    }
    return scene_hit(w, c, ray, hit);
}

static int32_t world_occlusion(void *user_data, const hall_ray *ray, hall_rgb *transmittance) {
    test_world *w = (test_world *)user_data;
    occlusion_mode mode = w->occlusion;
    check_ray(w, ray, 1);
    w->occlusion_calls++;
    if (w->occlusion_depth >= 0 && ray->depth != (uint32_t)w->occlusion_depth) {
        mode = OCC_GOOD;
    }
    /* hall passes in white. */
    if (!(transmittance->r == 1.0f && transmittance->g == 1.0f && transmittance->b == 1.0f)) {
        VIOLATION(w, bad_ray);
    }
    switch (mode) {
    case OCC_NAN: *transmittance = rgb(1, NAN, 1); break;
    case OCC_NEGATIVE: *transmittance = rgb(1, 1, -1); break;
    case OCC_INFINITE: *transmittance = rgb(INFINITY, 1, 1); break;
    case OCC_ABOVE_ONE: *transmittance = rgb(5, 5, 5); break;
    case OCC_FAIL: return -3;
    case OCC_RETURN_1: *transmittance = rgb(0, 0, 0); return 1;
    case OCC_GOOD: *transmittance = rgb(1, 1, 1); break;
    }
    return 0;
}

static void world_background(void *user_data, hall_vec3 d, hall_rgb *radiance) {
    test_world *w = (test_world *)user_data;
    check_direction(w, d);
    w->background_calls++;
    if (!same_rgb(*radiance, w->background_in)) {
        VIOLATION(w, bad_ray);
    }
    switch (w->background) {
    case BG_NAN: *radiance = rgb(NAN, 0, 0); break;
    case BG_NEGATIVE: *radiance = rgb(0, -1, 0); break;
    case BG_INFINITE: *radiance = rgb(0, 0, INFINITY); break;
    case BG_GOOD: *radiance = rgb(0.2f, 0.3f, 0.4f); break;
    }
}

static void world_init(test_world *w) {
    int c;
    memset(w, 0, sizeof *w);
    for (c = 0; c < COLUMNS; c++) {
        w->modes[c] = HIT_GOOD;
        w->modes2[c] = HIT_GOOD;
        w->target_kind[c] = HALL_RAY_KIND_PRIMARY;
        w->target_depth[c] = 0;
        w->floor[c] = MAT_MATTE;
    }
    w->floor_normal = v3(0, 0, 1);
    w->ceiling_material = MAT_MATTE;
    w->ceiling_z = CEILING;
    w->odd_material = MAT_MATTE;
    w->target_min_z = -INFINITY;
    w->background_in = rgb(0.01f, 0.02f, 0.03f);
    w->material_count = MATERIALS;
    w->occlusion_depth = -1;
}

/* The scene description, the materials and lights it points to, and what they make. */
typedef struct {
    test_world world;
    hall_material table[MATERIALS]; /* matte, mirror, plastic, glass */
    hall_light lights[2];           /* a point light, then a directional one */
    hall_scene_desc desc;
    hall_settings settings;
    hall_tracer *tracer;
    hall_scene *scene;
} fixture;

static void desc_init(hall_scene_desc *d, test_world *w, const hall_material *table,
                      size_t material_count, const hall_light *lights, size_t light_count) {
    memset(d, 0, sizeof *d);
    d->size = (uint32_t)sizeof *d;
    d->user_data = w;
    d->intersect = world_intersect;
    d->occlusion = world_occlusion;
    d->background_fn = world_background;
    d->materials = table;
    d->material_count = material_count;
    d->lights = lights;
    d->light_count = light_count;
    d->ambient = rgb(0.1f, 0.1f, 0.1f);
    d->background = w->background_in;
}

static void fixture_init(fixture *f) {
    memset(f, 0, sizeof *f);
    world_init(&f->world);
    f->table[MAT_MATTE] = matte();
    f->table[MAT_MIRROR] = preset(HALL_PRESET_MIRROR, rgb(0, 0, 0));
    f->table[MAT_PLASTIC] = preset(HALL_PRESET_PLASTIC, rgb(0.2f, 0.4f, 0.6f));
    f->table[MAT_GLASS] = preset(HALL_PRESET_GLASS, rgb(0, 0, 0));
    f->lights[0] = point_light();
    f->lights[1] = directional_light();
    desc_init(&f->desc, &f->world, f->table, MATERIALS, f->lights, 2);
    f->settings = default_settings();
    f->tracer = NULL;
    f->scene = NULL;
}

static void fixture_free(fixture *f) {
    hall_scene_free(f->scene);
    hall_tracer_free(f->tracer);
    f->scene = NULL;
    f->tracer = NULL;
}

/* (Re)makes the tracer and the scene from f->settings and f->desc; returns 1 when both made. */
static int fixture_build(fixture *f) {
    hall_status a, b;
    fixture_free(f);
    a = hall_tracer_new(&f->settings, &f->tracer, NULL);
    b = hall_scene_new(&f->desc, &f->scene, NULL);
    CHECK(a == HALL_STATUS_OK && b == HALL_STATUS_OK);
    if (a != HALL_STATUS_OK || b != HALL_STATUS_OK) {
        fixture_free(f);
        return 0;
    }
    return 1;
}

static void world_reset_counts(test_world *w) {
    memset(w->calls, 0, sizeof w->calls);
    memset(w->targeted, 0, sizeof w->targeted);
    w->odd_answers = 0;
    w->occlusion_calls = 0;
    w->background_calls = 0;
}

/* The primary ray of column c: straight down onto the floor, with a direction of length 2.5
 * (hall normalizes it). */
static hall_ray down(int c) {
    hall_ray r;
    memset(&r, 0, sizeof r);
    r.origin = v3((float)c, 0.0f, 5.0f);
    r.direction = v3(0.0f, 0.0f, -2.5f);
    r.t_max = INFINITY;
    return r;
}

/* A successful result: status OK, no detail, reserved zero. */
static int ok_result(const hall_trace_result *r) {
    return r->status == HALL_STATUS_OK && r->detail == 0 && r->ray_kind == 0 && r->depth == 0 &&
           r->reserved[0] == 0 && r->reserved[1] == 0 && r->reserved[2] == 0;
}

/* A failed ray's result: zero (black) with its own status, detail, ray kind and depth (ANY:
 * not checked). first_material may be UINT32_MAX ("hit nothing") or 0. */
static int failed_result(const hall_trace_result *r, hall_status status, uint32_t detail,
                         uint32_t kind, uint32_t depth) {
    hall_trace_result z;
    memset(&z, 0, sizeof z);
    z.first_material = r->first_material;
    z.status = status;
    z.detail = detail;
    z.ray_kind = kind == ANY ? r->ray_kind : kind;
    z.depth = depth == ANY ? r->depth : depth;
    return (r->first_material == UINT32_MAX || r->first_material == 0) &&
           memcmp(r, &z, sizeof z) == 0;
}

/* ------------------------------------------------------------------------------------------ */
/* Groups.                                                                                      */

static void statuses_and_versions(void) {
    uint32_t s, t;
    char want[64];
    for (s = 0; s <= 7; s++) {
        const char *name = hall_status_str(s);
        CHECK(name != NULL && name[0] != '\0' && strcmp(name, "unknown status") != 0);
        for (t = 0; t < s; t++) {
            CHECK(strcmp(hall_status_str(t), name) != 0);
        }
    }
    CHECK(strcmp(hall_status_str(HALL_STATUS_OK), "ok") == 0);
    CHECK(strcmp(hall_status_str(8), "unknown status") == 0);
    CHECK(strcmp(hall_status_str(1000), "unknown status") == 0);
    CHECK(strcmp(hall_status_str(UINT32_MAX), "unknown status") == 0);
    sprintf(want, "%d.%d.%d", HALL_VERSION_MAJOR, HALL_VERSION_MINOR, HALL_VERSION_PATCH);
    CHECK(hall_version() != NULL && strcmp(hall_version(), want) == 0);
    CHECK(hall_abi_version() == HALL_ABI_VERSION);
    CHECK(hall_abi_version() == 2);
}

static const uint32_t KNOWN_DETAILS[] = {
    HALL_DETAIL_EPSILON,
    HALL_DETAIL_FIXED_OFFSET,
    HALL_DETAIL_OUTSIDE_INDEX,
    HALL_DETAIL_OUTSIDE_ATTENUATION,
    HALL_DETAIL_SETTINGS_VALUE,
    HALL_DETAIL_STRUCT_SIZE,
    HALL_DETAIL_RESERVED,
    HALL_DETAIL_COUNT,
    HALL_DETAIL_BANDS,
    HALL_DETAIL_RAY_ORIGIN,
    HALL_DETAIL_RAY_DIRECTION,
    HALL_DETAIL_LIGHT_EPSILON,
    HALL_DETAIL_SIZE_NOT_SET,
    HALL_DETAIL_SETTINGS_NOT_INITIALIZED,
    HALL_DETAIL_MISALIGNED,
    HALL_DETAIL_ERROR_BUDGET,
    HALL_DETAIL_MATERIAL_COEFFICIENT,
    HALL_DETAIL_MATERIAL_COLOR,
    HALL_DETAIL_MATERIAL_EXPONENT,
    HALL_DETAIL_MATERIAL_INDEX,
    HALL_DETAIL_MATERIAL_VALUE,
    HALL_DETAIL_MATERIAL_REFLECTANCE,
    HALL_DETAIL_MATERIAL_DISPERSION,
    HALL_DETAIL_LIGHT_POSITION,
    HALL_DETAIL_LIGHT_DIRECTION,
    HALL_DETAIL_LIGHT_INTENSITY,
    HALL_DETAIL_LIGHT_VALUE,
    HALL_DETAIL_AMBIENT,
    HALL_DETAIL_BACKGROUND,
    HALL_DETAIL_TRANSMITTANCE,
    HALL_DETAIL_HIT_DISTANCE,
    HALL_DETAIL_HIT_BEYOND_T_MAX,
    HALL_DETAIL_HIT_POINT,
    HALL_DETAIL_HIT_ERROR_BOUND,
    HALL_DETAIL_GEOMETRIC_NORMAL,
    HALL_DETAIL_SHADING_NORMAL,
    HALL_DETAIL_MATERIAL_ID,
    HALL_DETAIL_DIFFUSE_OVERRIDE,
    HALL_DETAIL_HIT_FLAGS,
    HALL_DETAIL_CALLBACK_RESULT,
};
#define KNOWN_DETAIL_COUNT (sizeof KNOWN_DETAILS / sizeof KNOWN_DETAILS[0])

static void details(void) {
    static const uint32_t unknown[] = {17, 19, 27, 29, 34,  39,   43,        49,
                                       59, 61, 62, 99, 100, 1000, UINT32_MAX};
    size_t i, j;
    CHECK(hall_detail_str(0) != NULL && strcmp(hall_detail_str(0), "no detail") == 0);
    for (i = 0; i < sizeof unknown / sizeof unknown[0]; i++) {
        CHECK(hall_detail_str(unknown[i]) != NULL &&
              strcmp(hall_detail_str(unknown[i]), "unknown detail") == 0);
    }
    for (i = 0; i < KNOWN_DETAIL_COUNT; i++) {
        const char *s = hall_detail_str(KNOWN_DETAILS[i]);
        CHECK(s != NULL && s[0] != '\0' && strcmp(s, "unknown detail") != 0 &&
              strcmp(s, "no detail") != 0);
        for (j = 0; j < i; j++) {
            CHECK(KNOWN_DETAILS[j] != KNOWN_DETAILS[i] &&
                  strcmp(hall_detail_str(KNOWN_DETAILS[j]), s) != 0);
        }
    }
    /* Fields: named as C writes them; 0 is none. */
    CHECK(strcmp(hall_field_str(0), "no field") == 0);
    CHECK(strcmp(hall_field_str(8), "unknown field") == 0);
    CHECK(strcmp(hall_field_str(UINT32_MAX), "unknown field") == 0);
    CHECK(strcmp(hall_field_str(HALL_FIELD_HIT_RESERVED), "hall_hit.reserved") == 0);
    CHECK(strcmp(hall_field_str(HALL_FIELD_MATERIAL_TT_KIND), "hall_material.tt.kind") == 0);
}

static void helpers(void) {
    const hall_vec3 z = v3(0.0f, 0.0f, 1.0f), zero = v3(0.0f, 0.0f, 0.0f);
    const hall_vec3 nan3 = v3(NAN, 0.0f, 1.0f), inf3 = v3(INFINITY, 0.0f, 1.0f);
    const float bad_eta[] = {0.0f, -1.0f, NAN, INFINITY, -INFINITY};
    hall_vec3 out, r, h;
    size_t i;
    uint8_t px[3];

    /* Half vector: the inputs are normalized first (any non-zero length). */
    h = hall_half_vector(v3(0, 0, 5), v3(0, 1, 0));
    CHECK(fabsf(h.x) < 1e-6f && fabsf(h.y - 0.70710678f) < 1e-6f &&
          fabsf(h.z - 0.70710678f) < 1e-6f);
    h = hall_half_vector(v3(0, 0, 1e-3f), v3(0, 40, 0));
    CHECK(fabsf(h.x) < 1e-6f && fabsf(h.y - 0.70710678f) < 1e-6f &&
          fabsf(h.z - 0.70710678f) < 1e-6f);
    /* The zero vector for no half vector and for NaN or infinite input. */
    CHECK(is_zero_vec(hall_half_vector(z, v3(0.0f, 0.0f, -1.0f))));
    CHECK(is_zero_vec(hall_half_vector(v3(0, 0, 3), v3(0.0f, 0.0f, -0.5f))));
    CHECK(is_zero_vec(hall_half_vector(nan3, z)));
    CHECK(is_zero_vec(hall_half_vector(z, inf3)));
    CHECK(is_zero_vec(hall_half_vector(zero, z)));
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
    CHECK(!hall_transmission_half_vector(z, z, 1.0f, 1.5f, &out));             /* same side */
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

/* A bad material: hall_material_validate gives INVALID_MATERIAL with `detail` about `field` (0:
 * none), and hall_scene_new rejects it at index 2 of a table of 3 that no ray uses. */
static void bad_material_field(const hall_material *m, uint32_t detail, uint32_t field,
                               const char *what) {
    hall_error err;
    hall_material table[3];
    hall_light lights[2];
    hall_scene_desc d;
    hall_scene *s;
    test_world w;
    g_case = what;
    EXPECT_FIELD(err, hall_material_validate(m, &err), HALL_STATUS_INVALID_MATERIAL, detail, field);
    CHECK_STATUS(hall_material_validate(m, NULL), HALL_STATUS_INVALID_MATERIAL);
    world_init(&w);
    table[0] = matte();
    table[1] = preset(HALL_PRESET_MIRROR, rgb(0, 0, 0));
    table[2] = *m;
    lights[0] = point_light();
    lights[1] = directional_light();
    desc_init(&d, &w, table, 3, lights, 2);
    fill(&s, sizeof s);
    EXPECT_FIELD_AT(err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_MATERIAL, detail, field,
                    2);
    CHECK(untouched(&s, sizeof s));
    CHECK(w.calls[0] == 0);
    g_case = "";
}

static void bad_material(const hall_material *m, uint32_t detail, const char *what) {
    bad_material_field(m, detail, 0u, what);
}

static void materials(void) {
    hall_material m, good = matte(), glass;
    hall_error err;
    const float bad_coef[] = {-1.0f, NAN, INFINITY, -INFINITY};
    const float bad_ior[] = {0.0f, -1.5f, NAN, INFINITY};
    /* The first value past each enum's range, a larger one and the largest. */
    const uint32_t bad_fresnel[] = {5, 99, UINT32_MAX};
    const uint32_t bad_attenuation[] = {3, 99, UINT32_MAX};
    const uint32_t bad_lobe[] = {2, 99, UINT32_MAX};
    size_t i;
    uint32_t p;

    EXPECT_OK(err, hall_material_validate(&good, &err));
    CHECK_STATUS(hall_material_validate(&good, NULL), HALL_STATUS_OK);
    CHECK_STATUS(hall_material_preset(HALL_PRESET_GLASS, rgb(0, 0, 0), &glass), HALL_STATUS_OK);
    for (p = HALL_PRESET_MATTE; p <= HALL_PRESET_ALUMINIUM; p++) {
        m = preset(p, rgb(0.3f, 0.6f, 0.9f));
        EXPECT_OK(err, hall_material_validate(&m, &err));
    }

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

    /* Validation: NULL (no detail), enum values out of range, bad numbers. */
    EXPECT(err, hall_material_validate(NULL, &err), HALL_STATUS_NULL_ARGUMENT, 0u);
    CHECK_STATUS(hall_material_validate(NULL, NULL), HALL_STATUS_NULL_ARGUMENT);
    for (i = 0; i < 3; i++) {
        m = good;
        m.fsr.kind = bad_fresnel[i];
        bad_material_field(&m, HALL_DETAIL_MATERIAL_VALUE, HALL_FIELD_MATERIAL_FSR_KIND,
                           "fsr.kind out of range");
        m = good;
        m.fst.kind = bad_fresnel[i];
        bad_material_field(&m, HALL_DETAIL_MATERIAL_VALUE, HALL_FIELD_MATERIAL_FST_KIND,
                           "fst.kind out of range");
        m = good;
        m.tr.kind = bad_attenuation[i];
        bad_material_field(&m, HALL_DETAIL_MATERIAL_VALUE, HALL_FIELD_MATERIAL_TR_KIND,
                           "tr.kind out of range");
        m = good;
        m.tt.kind = bad_attenuation[i];
        bad_material_field(&m, HALL_DETAIL_MATERIAL_VALUE, HALL_FIELD_MATERIAL_TT_KIND,
                           "tt.kind out of range");
        m = good;
        m.specular_lobe = bad_lobe[i];
        bad_material_field(&m, HALL_DETAIL_MATERIAL_VALUE, HALL_FIELD_MATERIAL_SPECULAR_LOBE,
                           "specular_lobe out of range");
        m = good;
        m.transmission_lobe = bad_lobe[i];
        bad_material_field(&m, HALL_DETAIL_MATERIAL_VALUE, HALL_FIELD_MATERIAL_TRANSMISSION_LOBE,
                           "transmission_lobe out of range");
    }
    for (i = 0; i < sizeof bad_coef / sizeof bad_coef[0]; i++) {
        float x = bad_coef[i];
        m = good;
        m.ksr = x;
        bad_material(&m, HALL_DETAIL_MATERIAL_COEFFICIENT, "ksr bad");
        m = good;
        m.kst = x;
        bad_material(&m, HALL_DETAIL_MATERIAL_COEFFICIENT, "kst bad");
        m = good;
        m.kdr = x;
        bad_material(&m, HALL_DETAIL_MATERIAL_COEFFICIENT, "kdr bad");
        m = good;
        m.fdr.g = x;
        bad_material(&m, HALL_DETAIL_MATERIAL_COLOR, "fdr bad");
        m = good;
        m.fsr.kind = HALL_FRESNEL_KIND_CONSTANT;
        m.fsr.color.b = x;
        bad_material(&m, HALL_DETAIL_MATERIAL_COLOR, "constant Fresnel color bad");
        m = good;
        m.fst.kind = HALL_FRESNEL_KIND_SCHLICK_F0;
        m.fst.color.r = x;
        bad_material(&m, HALL_DETAIL_MATERIAL_COLOR, "Schlick F0 bad");
        m = glass;
        m.tt.value.g = x;
        bad_material(&m, HALL_DETAIL_MATERIAL_COLOR, "glass tt value bad");
        m = good;
        m.tr.kind = HALL_ATTENUATION_KIND_GLASSNER;
        m.tr.value = rgb(x, 1, 1);
        bad_material(&m, HALL_DETAIL_MATERIAL_COLOR, "Glassner tr value bad");
    }
    /* Exponents: negative or NaN invalid, infinity allowed. */
    m = good;
    m.n = -1.0f;
    bad_material(&m, HALL_DETAIL_MATERIAL_EXPONENT, "n = -1");
    m = good;
    m.n = NAN;
    bad_material(&m, HALL_DETAIL_MATERIAL_EXPONENT, "n = NaN");
    m = good;
    m.n_t = -INFINITY;
    bad_material(&m, HALL_DETAIL_MATERIAL_EXPONENT, "n_t = -inf");
    m = good;
    m.n_t = NAN;
    bad_material(&m, HALL_DETAIL_MATERIAL_EXPONENT, "n_t = NaN");
    m = good;
    m.n = INFINITY;
    EXPECT_OK(err, hall_material_validate(&m, &err));
    for (i = 0; i < sizeof bad_ior / sizeof bad_ior[0]; i++) {
        m = good;
        m.ior = bad_ior[i];
        bad_material(&m, HALL_DETAIL_MATERIAL_INDEX, "ior bad");
        /* A conductor's index must be positive and finite, its k >= 0 and finite. */
        m = good;
        m.fsr.kind = HALL_FRESNEL_KIND_CONDUCTOR;
        m.fsr.eta = rgb(1.0f, bad_ior[i], 1.0f);
        m.fsr.k = rgb(1.0f, 1.0f, 1.0f);
        bad_material(&m, HALL_DETAIL_MATERIAL_INDEX, "conductor eta bad");
    }
    m = good;
    m.fsr.kind = HALL_FRESNEL_KIND_CONDUCTOR;
    m.fsr.eta = rgb(1, 1, 1);
    m.fsr.k = rgb(1, -1, 1);
    bad_material(&m, HALL_DETAIL_MATERIAL_INDEX, "conductor k negative");
    m.fsr.k = rgb(1, 1, NAN);
    bad_material(&m, HALL_DETAIL_MATERIAL_INDEX, "conductor k NaN");
}

/* A bad light: hall_light_validate gives INVALID_ARGUMENT with `detail` about `field` (0: none); hall_scene_new rejects
 * it at its index (1 after a good light, 0 before one); hall_shade_local rejects it too. */
static void bad_light_field(const hall_light *l, uint32_t detail, uint32_t field,
                            const char *what) {
    hall_error err;
    hall_light lights[2];
    hall_material table[1];
    hall_scene_desc d;
    hall_scene *s;
    test_world w;
    hall_shading_geometry g;
    hall_terms out;
    g_case = what;
    EXPECT_FIELD(err, hall_light_validate(l, &err), HALL_STATUS_INVALID_ARGUMENT, detail, field);
    CHECK_STATUS(hall_light_validate(l, NULL), HALL_STATUS_INVALID_ARGUMENT);
    world_init(&w);
    table[0] = matte();
    lights[0] = point_light();
    lights[1] = *l;
    desc_init(&d, &w, table, 1, lights, 2);
    fill(&s, sizeof s);
    EXPECT_FIELD_AT(err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT, detail, field,
                    1);
    CHECK(untouched(&s, sizeof s));
    lights[0] = *l;
    lights[1] = directional_light();
    fill(&s, sizeof s);
    EXPECT_FIELD_AT(err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT, detail, field,
                    0);
    CHECK(untouched(&s, sizeof s));
    CHECK(w.calls[0] == 0);
    /* hall_shade_local, the second light bad (the first is already converted). */
    CHECK_STATUS(hall_shading_geometry_facing(v3(0, 0, 1), v3(0, 0, 1), 1.0f, 1.5f, &g),
                 HALL_STATUS_OK);
    lights[0] = point_light();
    lights[1] = *l;
    CHECK_FAILS(out, hall_shade_local(&table[0], &g, v3(0, 0, 0), lights, 2, NULL, rgb(0, 0, 0),
                                      &out),
                HALL_STATUS_INVALID_ARGUMENT);
    g_case = "";
}

static void bad_light(const hall_light *l, uint32_t detail, const char *what) {
    bad_light_field(l, detail, 0u, what);
}

static void lights(void) {
    const float bad[] = {NAN, INFINITY, -INFINITY};
    hall_light l;
    hall_error err;
    size_t i;

    /* Good lights, the edge of good. */
    l = point_light();
    EXPECT_OK(err, hall_light_validate(&l, &err));
    l.vector = v3(0, 0, 0);
    l.intensity = rgb(0, 0, 0);
    l.falloff = HALL_FALLOFF_INVERSE_SQUARE;
    EXPECT_OK(err, hall_light_validate(&l, &err));
    l = directional_light();
    EXPECT_OK(err, hall_light_validate(&l, &err));
    l.vector = v3(0, 7, 0); /* any non-zero length */
    EXPECT_OK(err, hall_light_validate(&l, &err));
    l.vector = v3(0, 0, 1e-30f);
    EXPECT_OK(err, hall_light_validate(&l, &err));
    CHECK_STATUS(hall_light_validate(&l, NULL), HALL_STATUS_OK);
    EXPECT(err, hall_light_validate(NULL, &err), HALL_STATUS_NULL_ARGUMENT, 0u);

    /* Unknown kind and falloff, each named (the kind first when both are unknown). */
    l = point_light();
    l.kind = 2;
    bad_light_field(&l, HALL_DETAIL_LIGHT_VALUE, HALL_FIELD_LIGHT_KIND, "light kind 2");
    l.kind = UINT32_MAX;
    bad_light_field(&l, HALL_DETAIL_LIGHT_VALUE, HALL_FIELD_LIGHT_KIND, "light kind UINT32_MAX");
    l.falloff = 9;
    bad_light_field(&l, HALL_DETAIL_LIGHT_VALUE, HALL_FIELD_LIGHT_KIND, "kind and falloff bad");
    l = point_light();
    l.falloff = 2;
    bad_light_field(&l, HALL_DETAIL_LIGHT_VALUE, HALL_FIELD_LIGHT_FALLOFF, "falloff 2");
    l.falloff = 7;
    bad_light_field(&l, HALL_DETAIL_LIGHT_VALUE, HALL_FIELD_LIGHT_FALLOFF, "falloff 7");
    l.falloff = UINT32_MAX;
    bad_light_field(&l, HALL_DETAIL_LIGHT_VALUE, HALL_FIELD_LIGHT_FALLOFF, "falloff UINT32_MAX");
    l = directional_light();
    l.falloff = 2;
    bad_light_field(&l, HALL_DETAIL_LIGHT_VALUE, HALL_FIELD_LIGHT_FALLOFF,
                    "directional light falloff 2");
    CHECK(strcmp(hall_field_str(HALL_FIELD_LIGHT_FALLOFF), "hall_light.falloff") == 0);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        /* A point light's position. */
        l = point_light();
        l.vector.x = bad[i];
        bad_light(&l, HALL_DETAIL_LIGHT_POSITION, "point light position x NaN/inf");
        l = point_light();
        l.vector.z = bad[i];
        bad_light(&l, HALL_DETAIL_LIGHT_POSITION, "point light position z NaN/inf");
        /* Intensities. */
        l = point_light();
        l.intensity.g = bad[i];
        bad_light(&l, HALL_DETAIL_LIGHT_INTENSITY, "point light intensity NaN/inf");
        l = directional_light();
        l.intensity.b = bad[i];
        bad_light(&l, HALL_DETAIL_LIGHT_INTENSITY, "directional light intensity NaN/inf");
        /* A directional light's direction. */
        l = directional_light();
        l.vector.y = bad[i];
        bad_light(&l, HALL_DETAIL_LIGHT_DIRECTION, "directional light direction NaN/inf");
    }
    l = point_light();
    l.intensity = rgb(1, -1, 1);
    bad_light(&l, HALL_DETAIL_LIGHT_INTENSITY, "point light intensity negative");
    l = directional_light();
    l.intensity = rgb(-0.5f, 0.5f, 0.5f);
    bad_light(&l, HALL_DETAIL_LIGHT_INTENSITY, "directional light intensity negative");
    l = directional_light();
    l.vector = v3(0, 0, 0);
    bad_light(&l, HALL_DETAIL_LIGHT_DIRECTION, "directional light zero direction");
}

static void shading(void) {
    const hall_vec3 z = v3(0, 0, 1), zero = v3(0, 0, 0);
    const float bad_eta[] = {0.0f, -1.0f, NAN, INFINITY};
    hall_material m = matte(), bad = matte(), glass;
    hall_shading_geometry g, gg;
    hall_light light;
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

    light = point_light();
    light.vector = v3(0, 0, 10);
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

    /* Bad point, ambient, visibility. (Bad lights: see the lights group.) */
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

    /* Shadow filter: `entering` is 0 or 1. */
    glass = preset(HALL_PRESET_GLASS, rgb(0, 0, 0));
    CHECK_STATUS(hall_shadow_filter(&m, -1.0f, 1u, NULL), HALL_STATUS_NULL_ARGUMENT);
    CHECK_FAILS(filter, hall_shadow_filter(NULL, -1.0f, 1u, &filter), HALL_STATUS_NULL_ARGUMENT);
    bad = matte();
    bad.ior = 0.0f;
    CHECK_FAILS(filter, hall_shadow_filter(&bad, -1.0f, 1u, &filter),
                HALL_STATUS_INVALID_MATERIAL);
    CHECK_FAILS(filter, hall_shadow_filter(&m, NAN, 1u, &filter), HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(filter, hall_shadow_filter(&m, NAN, 0u, &filter), HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(filter, hall_shadow_filter(&glass, -1.0f, 2u, &filter),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(filter, hall_shadow_filter(&glass, -1.0f, UINT32_MAX, &filter),
                HALL_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(hall_shadow_filter(&m, -1.0f, 1u, &filter), HALL_STATUS_OK);
    CHECK(black(filter)); /* opaque */
    CHECK_STATUS(hall_shadow_filter(&glass, -1.0f, 1u, &filter), HALL_STATUS_OK);
    CHECK(lit(filter));
    CHECK_STATUS(hall_shadow_filter(&glass, 1.0f, 0u, &filter), HALL_STATUS_OK);
    CHECK(lit(filter));
}

static void tracers(void) {
    const float bad[] = {-1.0f, NAN, INFINITY, -INFINITY};
    /* Not 0, not sizeof; 52 was the 0.3 header's size, which ABI 1 read and ABI 2 does not. */
    const uint32_t bad_sizes[] = {1, 4, 48, 52,
                                  (uint32_t)sizeof(hall_settings) - 2,
                                  (uint32_t)sizeof(hall_settings) + 4, UINT32_MAX};
    hall_settings def = default_settings(), st;
    hall_tracer *t;
    hall_error err;
    fixture f;
    hall_trace_result want, got;
    hall_ray ray = down(0);
    size_t i;

    /* The defaults: size set, and what hall.h says. */
    CHECK(def.size == sizeof(hall_settings));
    CHECK(def.max_depth == 12 && def.epsilon == 1.0f / 1024.0f && def.offset == HALL_OFFSET_ROBUST);
    CHECK(def.bottom == HALL_BOTTOM_BLACK && def.shader == HALL_SHADER_HALL);
    CHECK(def.outside_ior == HALL_IOR_AIR);

    /* NULL: the defaults; a NULL out. */
    t = NULL;
    EXPECT_OK(err, hall_tracer_new(NULL, &t, &err));
    CHECK(t != NULL);
    hall_tracer_free(t);
    t = NULL;
    CHECK_STATUS(hall_tracer_new(&def, &t, NULL), HALL_STATUS_OK);
    hall_tracer_free(t);
    EXPECT(err, hall_tracer_new(&def, NULL, &err), HALL_STATUS_NULL_ARGUMENT, 0u);
    EXPECT(err, hall_tracer_new(NULL, NULL, &err), HALL_STATUS_NULL_ARGUMENT, 0u);

    /* A size that is neither 0 nor sizeof: another hall.h. */
    for (i = 0; i < sizeof bad_sizes / sizeof bad_sizes[0]; i++) {
        st = def;
        st.size = bad_sizes[i];
        EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err),
                               HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_STRUCT_SIZE,
                               HALL_FIELD_SETTINGS_SIZE);
    }

    /* Size 0 with every other byte 0 (a zeroed struct): the defaults; traces as they do. */
    fixture_init(&f);
    if (fixture_build(&f)) {
        CHECK_STATUS(hall_trace(f.tracer, f.scene, &ray, &want, NULL), HALL_STATUS_OK);
        memset(&st, 0, sizeof st);
        t = NULL;
        EXPECT_OK(err, hall_tracer_new(&st, &t, &err));
        fill(&got, sizeof got);
        EXPECT_OK(err, hall_trace(t, f.scene, &ray, &got, &err));
        CHECK(ok_result(&got) && lit(got.color));
        CHECK(memcmp(&got, &want, sizeof got) == 0);
        hall_tracer_free(t);
        /* Size 0 with anything else set is not the defaults: the host forgot `size`. */
        memset(&st, 0xFF, sizeof st);
        st.size = 0;
        EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err),
                               HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_SIZE_NOT_SET,
                               HALL_FIELD_SETTINGS_SIZE);
        memset(&st, 0, sizeof st); /* epsilon and depth set, size forgotten */
        st.epsilon = 0.01f;
        st.max_depth = 4;
        EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err),
                               HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_SIZE_NOT_SET,
                               HALL_FIELD_SETTINGS_SIZE);
        CHECK(strstr(hall_detail_str(HALL_DETAIL_SIZE_NOT_SET), "hall_settings_init") != NULL);
        st = def; /* the defaults as filled in, size forgotten */
        st.size = 0;
        EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err),
                               HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_SIZE_NOT_SET,
                               HALL_FIELD_SETTINGS_SIZE);
        /* NULL settings: the defaults too. */
        t = NULL;
        EXPECT_OK(err, hall_tracer_new(NULL, &t, &err));
        fill(&got, sizeof got);
        EXPECT_OK(err, hall_trace(t, f.scene, &ray, &got, &err));
        CHECK(memcmp(&got, &want, sizeof got) == 0);
        hall_tracer_free(t);
    }

    /* Size sizeof: every field as given, so depth 0 and epsilon 0 are expressible. */
    st = def;
    st.max_depth = 0;
    st.epsilon = 0.0f;
    t = NULL;
    EXPECT_OK(err, hall_tracer_new(&st, &t, &err));
    f.world.floor[0] = MAT_MIRROR;
    if (t != NULL && f.scene != NULL) {
        world_reset_counts(&f.world);
        fill(&got, sizeof got);
        EXPECT_OK(err, hall_trace(t, f.scene, &ray, &got, &err));
        CHECK(ok_result(&got) && got.counters.reflection == 0 && got.counters.deepest == 0);
        CHECK(got.counters.cut_by_depth > 0);
    }
    hall_tracer_free(t);
    f.world.floor[0] = MAT_MATTE;
    st = def;
    st.epsilon = 0.0f;
    t = NULL;
    EXPECT_OK(err, hall_tracer_new(&st, &t, &err));
    hall_tracer_free(t);
    /* ... and so a zeroed struct with size set, where the host set only epsilon, is not the
     * defaults: it is told to start from hall_settings_init (its outside_ior is 0). */
    memset(&st, 0, sizeof st);
    st.size = sizeof st;
    st.epsilon = 0.01f;
    EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_SETTINGS_NOT_INITIALIZED, HALL_FIELD_SETTINGS_OUTSIDE_IOR);
    CHECK(strstr(hall_detail_str(HALL_DETAIL_SETTINGS_NOT_INITIALIZED), "hall_settings_init") !=
          NULL);
    CHECK(strcmp(hall_field_str(HALL_FIELD_SETTINGS_OUTSIDE_IOR), "hall_settings.outside_ior") ==
          0);
    fixture_free(&f);

    /* Enums out of range (and the outside attenuation's kind): each names its field. */
    st = def;
    st.offset = 2;
    EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_SETTINGS_VALUE, HALL_FIELD_SETTINGS_OFFSET);
    st = def;
    st.bottom = 3;
    EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_SETTINGS_VALUE, HALL_FIELD_SETTINGS_BOTTOM);
    st = def;
    st.bottom = UINT32_MAX;
    EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_SETTINGS_VALUE, HALL_FIELD_SETTINGS_BOTTOM);
    st = def;
    st.shader = 2;
    EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_SETTINGS_VALUE, HALL_FIELD_SETTINGS_SHADER);
    st = def;
    st.outside_attenuation.kind = 3;
    EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_SETTINGS_VALUE,
                           HALL_FIELD_SETTINGS_OUTSIDE_ATTENUATION_KIND);
    st = def;
    st.error_unit = 2;
    EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_SETTINGS_VALUE, HALL_FIELD_SETTINGS_ERROR_UNIT);
    CHECK(def.error_unit == HALL_ERROR_UNIT_LINEAR);
    CHECK(strcmp(hall_field_str(HALL_FIELD_SETTINGS_ERROR_UNIT), "hall_settings.error_unit") == 0);
    CHECK(strcmp(hall_field_str(HALL_FIELD_SETTINGS_BOTTOM), "hall_settings.bottom") == 0);
    /* The light epsilon defaults to 2^-24, and the bands to 12. */
    CHECK(def.light_epsilon == HALL_DEFAULT_LIGHT_EPSILON && HALL_DEFAULT_LIGHT_EPSILON == 1.0f / 16777216.0f);
    CHECK(def.bands == HALL_DEFAULT_BANDS);

    /* Bad numbers. */
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        st = def;
        st.epsilon = bad[i];
        EXPECT_UNTOUCHED(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                         HALL_DETAIL_EPSILON);
        st = def;
        st.light_epsilon = bad[i];
        EXPECT_UNTOUCHED(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                         HALL_DETAIL_LIGHT_EPSILON);
        st = def;
        st.error_budget = bad[i];
        EXPECT_UNTOUCHED(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                         HALL_DETAIL_ERROR_BUDGET);
        st = def;
        st.offset = HALL_OFFSET_FIXED;
        st.fixed_offset = bad[i];
        EXPECT_UNTOUCHED(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                         HALL_DETAIL_FIXED_OFFSET);
        st = def;
        st.outside_attenuation.kind = HALL_ATTENUATION_KIND_EXPONENTIAL;
        st.outside_attenuation.value = rgb(1, bad[i], 1);
        EXPECT_UNTOUCHED(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                         HALL_DETAIL_OUTSIDE_ATTENUATION);
        st = def;
        st.outside_attenuation.kind = HALL_ATTENUATION_KIND_GLASSNER;
        st.outside_attenuation.value = rgb(bad[i], 0.1f, 0.1f);
        EXPECT_UNTOUCHED(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                         HALL_DETAIL_OUTSIDE_ATTENUATION);
        st = def;
        st.outside_ior = bad[i];
        EXPECT_UNTOUCHED(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                         HALL_DETAIL_OUTSIDE_INDEX);
    }
    st = def;
    st.outside_ior = 0.0f; /* what a zeroed struct holds */
    EXPECT_UNTOUCHED_FIELD(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_SETTINGS_NOT_INITIALIZED, HALL_FIELD_SETTINGS_OUTSIDE_IOR);
    /* The fixed offset may be 0; max_depth past the cap is clamped, not an error. */
    st = def;
    st.offset = HALL_OFFSET_FIXED;
    st.fixed_offset = 0.0f;
    t = NULL;
    EXPECT_OK(err, hall_tracer_new(&st, &t, &err));
    hall_tracer_free(t);
    st = def;
    st.max_depth = UINT32_MAX;
    st.shader = HALL_SHADER_PHONG;
    t = NULL;
    EXPECT_OK(err, hall_tracer_new(&st, &t, &err));
    hall_tracer_free(t);
}

static void scenes(void) {
    /* Not sizeof; 96 was the 0.3 header's size (64-bit), which ABI 2 does not read. */
    const uint32_t bad_sizes[] = {0, 1, 88, 96,
                                  (uint32_t)sizeof(hall_scene_desc) - 4,
                                  (uint32_t)sizeof(hall_scene_desc) + 8, UINT32_MAX};
    fixture f;
    hall_scene_desc d;
    hall_scene *s;
    hall_error err;
    hall_trace_result want, got;
    hall_ray ray = down(0);
    size_t i;

    fixture_init(&f);
    s = NULL;
    EXPECT_OK(err, hall_scene_new(&f.desc, &s, &err));
    CHECK(s != NULL && hall_scene_bytes(s) >= MATERIALS * sizeof(hall_material));
    CHECK(hall_scene_bytes(NULL) == 0);
    hall_scene_free(s);

    /* NULL desc, NULL out. */
    EXPECT(err, hall_scene_new(NULL, &s, &err), HALL_STATUS_NULL_ARGUMENT, 0u);
    EXPECT(err, hall_scene_new(&f.desc, NULL, &err), HALL_STATUS_NULL_ARGUMENT, 0u);

    /* A size other than sizeof (0 included: there are no defaults for a scene). */
    for (i = 0; i < sizeof bad_sizes / sizeof bad_sizes[0]; i++) {
        d = f.desc;
        d.size = bad_sizes[i];
        EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                               HALL_DETAIL_STRUCT_SIZE, HALL_FIELD_SCENE_DESC_SIZE);
    }
    d = f.desc;
    d.reserved = 1;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_RESERVED, HALL_FIELD_SCENE_DESC_RESERVED);

    /* A NULL intersect callback, NULL tables with counts, counts that do not fit: each names
     * its field. */
    d = f.desc;
    d.intersect = NULL;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_NULL_ARGUMENT, 0u,
                           HALL_FIELD_SCENE_DESC_INTERSECT);
    d = f.desc;
    d.materials = NULL;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_NULL_ARGUMENT, 0u,
                           HALL_FIELD_SCENE_DESC_MATERIALS);
    d = f.desc;
    d.lights = NULL;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_NULL_ARGUMENT, 0u,
                           HALL_FIELD_SCENE_DESC_LIGHTS);
    d = f.desc;
    d.light_count = SIZE_MAX;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_COUNT, HALL_FIELD_SCENE_DESC_LIGHTS);
    d = f.desc;
    d.light_count = PTRDIFF_MAX / sizeof(hall_light) + 1;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_COUNT, HALL_FIELD_SCENE_DESC_LIGHTS);
    d = f.desc;
    d.material_count = SIZE_MAX;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_COUNT, HALL_FIELD_SCENE_DESC_MATERIAL_COUNT);
    d = f.desc;
    d.material_count = PTRDIFF_MAX / sizeof(hall_material) + 1;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_COUNT, HALL_FIELD_SCENE_DESC_MATERIAL_COUNT);
#if SIZE_MAX > UINT32_MAX
    /* More than UINT32_MAX materials (the count is rejected before the table is read). */
    d = f.desc;
    d.material_count = (size_t)UINT32_MAX + 1;
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_COUNT, HALL_FIELD_SCENE_DESC_MATERIAL_COUNT);
#endif
    /* A table pointer hall can tell is bad: misaligned (a dangling or garbage pointer that is
     * aligned cannot be told from a good one; hall.h says so). */
    d = f.desc;
    d.materials = (const hall_material *)(const void *)((const char *)f.table + 1);
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_MISALIGNED, HALL_FIELD_SCENE_DESC_MATERIALS);
    d = f.desc;
    d.dispersions = (const hall_dispersion *)(const void *)((const char *)f.table + 2);
    EXPECT_UNTOUCHED_FIELD(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                           HALL_DETAIL_MISALIGNED, HALL_FIELD_SCENE_DESC_DISPERSIONS);
    CHECK(strcmp(hall_field_str(HALL_FIELD_SCENE_DESC_DISPERSIONS), "hall_scene_desc.dispersions") ==
          0);
    /* ... and with no materials, dispersions is not read at all. */
    d = f.desc;
    d.material_count = 0;
    d.dispersions = (const hall_dispersion *)(const void *)((const char *)f.table + 2);
    s = NULL;
    EXPECT_OK(err, hall_scene_new(&d, &s, &err));
    hall_scene_free(s);

    /* Ambient and background colors. */
    d = f.desc;
    d.ambient = rgb(NAN, 0, 0);
    EXPECT_UNTOUCHED(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                     HALL_DETAIL_AMBIENT);
    d = f.desc;
    d.ambient = rgb(0, -0.1f, 0);
    EXPECT_UNTOUCHED(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                     HALL_DETAIL_AMBIENT);
    d = f.desc;
    d.ambient = rgb(0, 0, INFINITY);
    EXPECT_UNTOUCHED(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                     HALL_DETAIL_AMBIENT);
    d = f.desc;
    d.background = rgb(0, 0, INFINITY);
    EXPECT_UNTOUCHED(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                     HALL_DETAIL_BACKGROUND);
    d = f.desc;
    d.background = rgb(-1, 0, 0);
    EXPECT_UNTOUCHED(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                     HALL_DETAIL_BACKGROUND);
    d = f.desc;
    d.background = rgb(0, NAN, 0);
    d.background_fn = NULL;
    EXPECT_UNTOUCHED(s, err, hall_scene_new(&d, &s, &err), HALL_STATUS_INVALID_ARGUMENT,
                     HALL_DETAIL_BACKGROUND);

    /* An invalid material at index 2 of 3, which no hit names: rejected all the same, before
     * any callback is called. (Every material check: see the materials group.) */
    fixture_init(&f);
    f.table[2].kdr = -1.0f;
    fill(&s, sizeof s);
    EXPECT_AT(err, hall_scene_new(&f.desc, &s, &err), HALL_STATUS_INVALID_MATERIAL,
              HALL_DETAIL_MATERIAL_COEFFICIENT, 2);
    CHECK(untouched(&s, sizeof s));
    /* Two invalid entries: the first is named. */
    f.table[1].specular_lobe = 9;
    fill(&s, sizeof s);
    EXPECT_FIELD_AT(err, hall_scene_new(&f.desc, &s, &err), HALL_STATUS_INVALID_MATERIAL,
                    HALL_DETAIL_MATERIAL_VALUE, HALL_FIELD_MATERIAL_SPECULAR_LOBE, 1);
    CHECK(untouched(&s, sizeof s));
    CHECK(f.world.calls[0] == 0);

    /* Empty tables may be NULL; then every hit names a material past the table. */
    fixture_init(&f);
    f.desc.materials = NULL;
    f.desc.material_count = 0;
    f.desc.lights = NULL;
    f.desc.light_count = 0;
    f.world.material_count = 0;
    if (fixture_build(&f)) {
        EXPECT_ALL(err, hall_trace(f.tracer, f.scene, &ray, &got, &err), HALL_STATUS_INVALID_HIT,
                   HALL_DETAIL_MATERIAL_ID, HALL_RAY_KIND_PRIMARY, 0u, NO_INDEX,
                   material_past(0, 0));
        f.world.modes[0] = HIT_MISS; /* a miss needs no material */
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &got, &err));
    }
    fixture_free(&f);

    /* Optional callbacks may be NULL. */
    fixture_init(&f);
    f.desc.occlusion = NULL;
    f.desc.background_fn = NULL;
    if (fixture_build(&f)) {
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &got, &err));
    }
    fixture_free(&f);

    /* hall copies the tables: the host may change or free its arrays afterwards. */
    fixture_init(&f);
    if (fixture_build(&f)) {
        CHECK_STATUS(hall_trace(f.tracer, f.scene, &ray, &want, NULL), HALL_STATUS_OK);
        f.table[0].kdr = -1.0f;
        f.table[0].fdr = rgb(NAN, NAN, NAN);
        f.lights[0].intensity = rgb(NAN, NAN, NAN);
        f.lights[1].kind = 77;
        f.desc.ambient = rgb(NAN, 0, 0);
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &got, &err));
        CHECK(memcmp(&got, &want, sizeof got) == 0);
    }
    fixture_free(&f);
}

static void trace_arguments(void) {
    fixture f;
    hall_trace_result out, want;
    hall_ray ray;
    hall_error err;
    size_t i;
    static const struct {
        hall_vec3 origin, direction;
        uint32_t detail;
    } bad_rays[] = {
        {{NAN, 0, 5}, {0, 0, -1}, HALL_DETAIL_RAY_ORIGIN},
        {{0, 0, INFINITY}, {0, 0, -1}, HALL_DETAIL_RAY_ORIGIN},
        {{0, -INFINITY, 5}, {0, 0, -1}, HALL_DETAIL_RAY_ORIGIN},
        {{0, 0, 5}, {0, 0, 0}, HALL_DETAIL_RAY_DIRECTION},
        {{0, 0, 5}, {0, NAN, -1}, HALL_DETAIL_RAY_DIRECTION},
        {{0, 0, 5}, {0, -INFINITY, -1}, HALL_DETAIL_RAY_DIRECTION},
        {{0, 0, 5}, {INFINITY, INFINITY, INFINITY}, HALL_DETAIL_RAY_DIRECTION},
    };

    fixture_init(&f);
    if (!fixture_build(&f)) {
        return;
    }
    ray = down(0);
    fill(&out, sizeof out);
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(ok_result(&out) && lit(out.color) && out.first_material == MAT_MATTE);
    CHECK(fabsf(out.first_distance - 5.0f) < 1e-5f);
    want = out;
    CHECK_STATUS(hall_trace(f.tracer, f.scene, &ray, &out, NULL), HALL_STATUS_OK);

    /* NULL for every pointer: no detail. */
    EXPECT_UNTOUCHED(out, err, hall_trace(NULL, f.scene, &ray, &out, &err),
                     HALL_STATUS_NULL_ARGUMENT, 0u);
    EXPECT_UNTOUCHED(out, err, hall_trace(f.tracer, NULL, &ray, &out, &err),
                     HALL_STATUS_NULL_ARGUMENT, 0u);
    EXPECT_UNTOUCHED(out, err, hall_trace(f.tracer, f.scene, NULL, &out, &err),
                     HALL_STATUS_NULL_ARGUMENT, 0u);
    EXPECT(err, hall_trace(f.tracer, f.scene, &ray, NULL, &err), HALL_STATUS_NULL_ARGUMENT, 0u);
    CHECK_FAILS(out, hall_trace(NULL, NULL, NULL, &out, NULL), HALL_STATUS_NULL_ARGUMENT);

    /* The primary ray: a non-finite origin, a zero or non-finite direction. */
    for (i = 0; i < sizeof bad_rays / sizeof bad_rays[0]; i++) {
        ray = down(0);
        ray.origin = bad_rays[i].origin;
        ray.direction = bad_rays[i].direction;
        EXPECT_UNTOUCHED(out, err, hall_trace(f.tracer, f.scene, &ray, &out, &err),
                         HALL_STATUS_INVALID_ARGUMENT, bad_rays[i].detail);
    }

    /* Only origin and direction of a host's ray are read: kind, depth, primary and t_max are
     * ignored, and the callbacks see a primary ray (kind 0, depth 0, t_max infinite, primary
     * 0). */
    ray = down(0);
    ray.kind = 99;
    ray.depth = 7;
    ray.primary = 1234;
    ray.t_max = NAN;
    f.world.bad_ray = f.world.bad_primary = f.world.bad_t_max = 0;
    fill(&out, sizeof out);
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(memcmp(&out, &want, sizeof out) == 0);
    ray.t_max = -1.0f;
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(memcmp(&out, &want, sizeof out) == 0);
    CHECK(f.world.bad_ray == 0 && f.world.bad_primary == 0 && f.world.bad_t_max == 0);
    /* A primary direction of any length, down to denormals and up to overflowing |d|^2, is
     * normalized: the callbacks see unit directions (checked in them), the distance is the
     * same. */
    {
        static const hall_vec3 dirs[] = {{0.1f, 0.2f, -3.0f},     {0, 0, -1e-20f},
                                         {0, 0, -1e20f},          {0, 0, -1e-44f},
                                         {1e-38f, 0, -3e38f},     {3e38f, 3e38f, -3e38f},
                                         {-1e-3f, 1e-3f, -1e-3f}, {0, 0, -1}};
        for (i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
            ray = down(0);
            ray.direction = dirs[i];
            f.world.bad_direction = 0;
            fill(&out, sizeof out);
            EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
            CHECK(ok_result(&out) && f.world.bad_direction == 0);
        }
        ray = down(0);
        ray.direction = v3(0, 0, -1e-44f);
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
        CHECK(memcmp(&out, &want, sizeof out) == 0);
    }
    /* hall_trace's callbacks get ray->primary 0 whatever the column. */
    ray = down(5);
    f.world.bad_primary = 0;
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(f.world.calls[5] > 0 && f.world.bad_primary == 0);
    fixture_free(&f);
}

/* ------------------------------------------------------------------------------------------ */
/* Unusable answers from the callbacks.                                                         */

typedef struct {
    hit_mode mode;
    const char *name;
    hall_status status;
    uint32_t detail;
    int finite_t_max_only; /* only a shadow ray toward a point light has a finite t_max */
} bad_case;

static const bad_case BAD_HITS[] = {
    {HIT_T_NAN, "t NaN", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_DISTANCE, 0},
    {HIT_T_ZERO, "t 0", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_DISTANCE, 0},
    {HIT_T_NEGATIVE_ZERO, "t -0", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_DISTANCE, 0},
    {HIT_T_NEGATIVE, "t -1", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_DISTANCE, 0},
    {HIT_T_INFINITE, "t +inf", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_DISTANCE, 0},
    {HIT_T_PAST_T_MAX, "t one float past t_max", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_HIT_BEYOND_T_MAX, 1},
    {HIT_POINT_NAN, "point.x NaN", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_POINT, 0},
    {HIT_POINT_INFINITE, "point.y +inf", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_POINT, 0},
    {HIT_POINT_NEGATIVE_INFINITE, "point.z -inf", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_POINT,
     0},
    {HIT_ERROR_NAN, "error NaN", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_ERROR_BOUND, 0},
    {HIT_ERROR_NEGATIVE, "error -1e-3", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_ERROR_BOUND, 0},
    {HIT_ERROR_INFINITE, "error +inf", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_ERROR_BOUND, 0},
    {HIT_GN_ZERO, "geometric normal zero", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_GEOMETRIC_NORMAL, 0},
    {HIT_GN_NAN, "geometric normal NaN", HALL_STATUS_INVALID_HIT, HALL_DETAIL_GEOMETRIC_NORMAL,
     0},
    {HIT_GN_INFINITE, "geometric normal inf", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_GEOMETRIC_NORMAL, 0},
    {HIT_SN_ZERO, "shading normal zero", HALL_STATUS_INVALID_HIT, HALL_DETAIL_SHADING_NORMAL, 0},
    {HIT_SN_NAN, "shading normal NaN", HALL_STATUS_INVALID_HIT, HALL_DETAIL_SHADING_NORMAL, 0},
    {HIT_SN_INFINITE, "shading normal -inf", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_SHADING_NORMAL, 0},
    {HIT_MATERIAL_PAST_TABLE, "material = count", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_MATERIAL_ID, 0},
    {HIT_MATERIAL_MAX, "material UINT32_MAX", HALL_STATUS_INVALID_HIT, HALL_DETAIL_MATERIAL_ID,
     0},
    {HIT_FLAGS_2, "flags 2", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_FLAGS, 0},
    {HIT_FLAGS_HIGH, "flags 0x80000000", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_FLAGS, 0},
    {HIT_FLAGS_DIFFUSE_AND_2, "flags DIFFUSE|2", HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_FLAGS,
     0},
    {HIT_RESERVED_FIRST, "reserved[0] 1", HALL_STATUS_INVALID_HIT, HALL_DETAIL_RESERVED, 0},
    {HIT_RESERVED_LAST, "reserved[3] UINT32_MAX", HALL_STATUS_INVALID_HIT, HALL_DETAIL_RESERVED, 0},
    {HIT_DIFFUSE_NAN, "diffuse override NaN", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_DIFFUSE_OVERRIDE, 0},
    {HIT_DIFFUSE_NEGATIVE, "diffuse override negative", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_DIFFUSE_OVERRIDE, 0},
    {HIT_DIFFUSE_INFINITE, "diffuse override inf", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_DIFFUSE_OVERRIDE, 0},
    {HIT_RETURN_2, "intersect returns 2", HALL_STATUS_INVALID_HIT, HALL_DETAIL_CALLBACK_RESULT,
     0},
    {HIT_RETURN_7, "intersect returns 7", HALL_STATUS_INVALID_HIT, HALL_DETAIL_CALLBACK_RESULT,
     0},
    {HIT_RETURN_INT32_MAX, "intersect returns INT32_MAX", HALL_STATUS_INVALID_HIT,
     HALL_DETAIL_CALLBACK_RESULT, 0},
    {HIT_FAIL, "intersect returns -1", HALL_STATUS_CALLBACK_FAILED, 0, 0},
    {HIT_FAIL_INT32_MIN, "intersect returns INT32_MIN", HALL_STATUS_CALLBACK_FAILED, 0, 0},
};
#define BAD_HIT_COUNT (sizeof BAD_HITS / sizeof BAD_HITS[0])

/* What a hall_error holds beside the detail for an odd answer `mode`: the hit's field for the
 * checks about one (flags, reserved), and for a material past the table its index and the
 * table's size (every fixture's table has MATERIALS entries). */
static extra_t answer_extra(hit_mode mode) {
    switch (mode) {
    case HIT_FLAGS_2:
    case HIT_FLAGS_HIGH:
    case HIT_FLAGS_DIFFUSE_AND_2: return at_field(HALL_FIELD_HIT_FLAGS);
    case HIT_RESERVED_FIRST:
    case HIT_RESERVED_LAST: return at_field(HALL_FIELD_HIT_RESERVED);
    case HIT_MATERIAL_PAST_TABLE: return material_past(MATERIALS, MATERIALS);
    case HIT_MATERIAL_MAX: return material_past(UINT32_MAX, MATERIALS);
    default: return NO_EXTRA;
    }
}

/* Which ray of the tree gets the odd answer, and the scene around it. */
typedef struct {
    const char *name;
    uint32_t kind, depth;
    uint32_t floor;
    int ceiling;
    int occlusion; /* an occlusion callback, or NULL: the default walk with intersect */
    int pane;      /* the targeted shadow ray is the walk's second query, past a glass pane */
} where_t;

static const where_t WHERES[] = {
    {"primary ray", HALL_RAY_KIND_PRIMARY, 0, MAT_MATTE, 0, 1, 0},
    {"primary ray, no occlusion callback", HALL_RAY_KIND_PRIMARY, 0, MAT_MATTE, 0, 0, 0},
    {"shadow ray in the default occlusion walk", HALL_RAY_KIND_SHADOW, 0, MAT_MATTE, 0, 0, 0},
    {"reflection ray at depth 1", HALL_RAY_KIND_REFLECTION, 1, MAT_MIRROR, 0, 1, 0},
    {"shadow ray at depth 1 in the default occlusion walk", HALL_RAY_KIND_SHADOW, 1, MAT_MIRROR, 1,
     0, 0},
    {"transmission ray at depth 1", HALL_RAY_KIND_TRANSMISSION, 1, MAT_GLASS, 0, 1, 0},
    {"shadow ray past a glass pane in the default occlusion walk", HALL_RAY_KIND_SHADOW, 0,
     MAT_MATTE, 0, 0, 1},
};
#define WHERE_COUNT (sizeof WHERES / sizeof WHERES[0])

/* Sets up column c of `f` for `where`, with answer `mode` (and `mode2`). */
static void aim(fixture *f, int c, const where_t *where, hit_mode mode, hit_mode mode2) {
    f->world.modes[c] = mode;
    f->world.modes2[c] = mode2;
    f->world.target_kind[c] = where->kind;
    f->world.target_depth[c] = where->depth;
    f->world.floor[c] = where->floor;
    f->world.ceiling = where->ceiling;
    f->world.pane = where->pane;
    f->world.target_min_z = where->pane ? 0.5f : -INFINITY;
    f->desc.occlusion = where->occlusion ? world_occlusion : NULL;
}

static char g_case_buf[256];

static const char *case_name(const char *what, const char *where) {
    sprintf(g_case_buf, "%s, %s", what, where);
    return g_case_buf;
}

/* One odd answer to the targeted ray: checked through hall_trace, a batch of one and
 * hall_trace_colors. */
static void expect_answer(const where_t *where, hit_mode mode, hit_mode mode2, hall_status status,
                          uint32_t detail) {
    fixture f;
    hall_trace_result out, results[1];
    hall_rgb colors[1];
    hall_status statuses[1];
    hall_error err;
    hall_ray ray = down(0);
    uint32_t kind = where->kind, depth = where->depth;

    fixture_init(&f);
    aim(&f, 0, where, mode, mode2);
    if (!fixture_build(&f)) {
        return;
    }
    fill(&out, sizeof out);
    EXPECT_ALL(err, hall_trace(f.tracer, f.scene, &ray, &out, &err), status, detail, kind, depth,
               NO_INDEX, answer_extra(mode));
    CHECK(untouched(&out, sizeof out));
    CHECK(f.world.odd_answers > 0);
    /* Without a hall_error. */
    CHECK_FAILS(out, hall_trace(f.tracer, f.scene, &ray, &out, NULL), status);
    /* A batch of one: the call was valid, the ray failed. */
    fill(results, sizeof results);
    EXPECT_ALL(err, hall_trace_batch(f.tracer, f.scene, &ray, 1, results, &err),
               HALL_STATUS_RAYS_FAILED, detail, kind, depth, 0, answer_extra(mode));
    CHECK(err.status == status);
    CHECK(failed_result(&results[0], status, detail, kind, depth));
    fill(colors, sizeof colors);
    fill(statuses, sizeof statuses);
    EXPECT_ALL(err, hall_trace_colors(f.tracer, f.scene, &ray, 1, colors, statuses, &err),
               HALL_STATUS_RAYS_FAILED, detail, kind, depth, 0, answer_extra(mode));
    CHECK(err.status == status);
    CHECK(black(colors[0]) && statuses[0] == status);
    fixture_free(&f);
}

static void hit_problems(void) {
    size_t i, j;
    for (j = 0; j < WHERE_COUNT; j++) {
        const where_t *where = &WHERES[j];
        fixture f;
        hall_trace_result out;
        hall_error err;
        hall_ray ray = down(0);

        /* The scene is good as it is, and the targeted ray is cast. */
        g_case = case_name("no odd answer", where->name);
        fixture_init(&f);
        aim(&f, 0, where, HIT_GOOD, HIT_GOOD);
        if (fixture_build(&f)) {
            EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
            CHECK(ok_result(&out) && f.world.targeted[0] > 0);
        }
        fixture_free(&f);

        for (i = 0; i < BAD_HIT_COUNT; i++) {
            const bad_case *b = &BAD_HITS[i];
            if (b->finite_t_max_only && where->kind != HALL_RAY_KIND_SHADOW) {
                continue; /* t_max is infinite for every other ray */
            }
            g_case = case_name(b->name, where->name);
            expect_answer(where, b->mode, HIT_GOOD, b->status, b->detail);
        }
    }
    g_case = "";
}

/* Two faults in one hit: the first check in check_hit's order (src/tree/scene.rs) names it. */
static void check_order(void) {
    static const struct {
        hit_mode a, b;
        const char *name;
        uint32_t detail;
        int shadow_only;
    } pairs[] = {
        {HIT_T_NAN, HIT_POINT_NAN, "t NaN + point NaN", HALL_DETAIL_HIT_DISTANCE, 0},
        {HIT_T_INFINITE, HIT_GN_ZERO, "t inf + normal zero", HALL_DETAIL_HIT_DISTANCE, 0},
        {HIT_T_PAST_T_MAX, HIT_POINT_NAN, "t past t_max + point NaN",
         HALL_DETAIL_HIT_BEYOND_T_MAX, 1},
        {HIT_POINT_NAN, HIT_ERROR_NAN, "point NaN + error NaN", HALL_DETAIL_HIT_POINT, 0},
        {HIT_ERROR_NEGATIVE, HIT_GN_ZERO, "error negative + geometric normal zero",
         HALL_DETAIL_HIT_ERROR_BOUND, 0},
        {HIT_GN_NAN, HIT_SN_ZERO, "geometric normal NaN + shading normal zero",
         HALL_DETAIL_GEOMETRIC_NORMAL, 0},
        {HIT_SN_ZERO, HIT_MATERIAL_PAST_TABLE, "shading normal zero + material past table",
         HALL_DETAIL_SHADING_NORMAL, 0},
        {HIT_MATERIAL_MAX, HIT_DIFFUSE_NAN, "material past table + diffuse NaN",
         HALL_DETAIL_MATERIAL_ID, 0},
    };
    size_t i, j;
    for (i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
        for (j = 0; j < WHERE_COUNT; j++) {
            const where_t *where = &WHERES[j];
            if (pairs[i].shadow_only && where->kind != HALL_RAY_KIND_SHADOW) {
                continue;
            }
            g_case = case_name(pairs[i].name, where->name);
            expect_answer(where, pairs[i].a, pairs[i].b, HALL_STATUS_INVALID_HIT,
                          pairs[i].detail);
        }
    }
    g_case = "";
}

/* Odd answers that are valid. */
static void accepted_hits(void) {
    fixture f;
    hall_trace_result plain, out;
    hall_error err;
    hall_ray ray = down(0);
    size_t j;
    const hall_vec3 tilted = v3(0.6f, 0.0f, 0.8f);

    fixture_init(&f);
    if (!fixture_build(&f)) {
        return;
    }
    CHECK_STATUS(hall_trace(f.tracer, f.scene, &ray, &plain, NULL), HALL_STATUS_OK);
    CHECK(lit(plain.color));

    /* Normals of length 1.004 (and 0.996), straight and tilted: accepted, normalized. */
    g_case = "floor normal (0, 0, 1.004)";
    f.world.floor_normal = v3(0, 0, 1.004f);
    fill(&out, sizeof out);
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(fabs(length(out.first_normal) - 1.0) < 1e-6 && close_rgb(out.color, plain.color, 1e-5f));
    g_case = "floor normal (0, 0, 0.996)";
    f.world.floor_normal = v3(0, 0, 0.996f);
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(fabs(length(out.first_normal) - 1.0) < 1e-6 && close_rgb(out.color, plain.color, 1e-5f));
    g_case = "floor normal (0.6, 0, 0.8) * 1.004";
    f.world.floor_normal = tilted;
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &plain, &err));
    f.world.floor_normal = scale(tilted, 1.004f);
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(fabs(length(out.first_normal) - 1.0) < 1e-6 && close_rgb(out.color, plain.color, 1e-5f));
    CHECK(fabsf(out.first_normal.x - 0.6f) < 1e-6f && fabsf(out.first_normal.z - 0.8f) < 1e-6f);
    /* On a mirror, so the reflected ray (checked unit in the callback) leaves a long normal. */
    g_case = "mirror floor normal (0.6, 0, 0.8) * 1.004";
    f.world.floor[0] = MAT_MIRROR;
    f.world.ceiling = 1;
    f.world.bad_direction = 0;
    world_reset_counts(&f.world);
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(out.counters.reflection > 0 && f.world.bad_direction == 0);
    fixture_free(&f);

    /* Long normals on a hit of the default occlusion walk: accepted (the hit blocks). */
    for (j = 0; j < WHERE_COUNT; j++) {
        g_case = case_name("normals of length 1.004", WHERES[j].name);
        fixture_init(&f);
        aim(&f, 0, &WHERES[j], HIT_LONG_NORMALS, HIT_GOOD);
        if (fixture_build(&f)) {
            EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
            CHECK(ok_result(&out) && f.world.odd_answers > 0);
        }
        fixture_free(&f);
        /* A valid diffuse override, and garbage in `diffuse` without the flag: accepted. */
        g_case = case_name("diffuse override (1, 0, 0)", WHERES[j].name);
        fixture_init(&f);
        aim(&f, 0, &WHERES[j], HIT_DIFFUSE, HIT_GOOD);
        if (fixture_build(&f)) {
            EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
            CHECK(ok_result(&out) && f.world.odd_answers > 0);
            if (WHERES[j].kind == HALL_RAY_KIND_PRIMARY) {
                /* The matte's Fdr is replaced by red: no green or blue anywhere. */
                CHECK(out.color.r > 0.0f && out.color.g == 0.0f && out.color.b == 0.0f);
            }
        }
        fixture_free(&f);
        g_case = case_name("garbage diffuse without the flag", WHERES[j].name);
        fixture_init(&f);
        aim(&f, 0, &WHERES[j], HIT_UNFLAGGED_DIFFUSE, HIT_GOOD);
        if (fixture_build(&f)) {
            EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
            CHECK(ok_result(&out) && lit(out.color) && f.world.odd_answers > 0);
        }
        fixture_free(&f);
    }
    g_case = "";
}

/* Extreme input. hall promises the callbacks "a finite origin" and a shadow ray's t_max is a
 * positive distance to the light (t in (0, t_max]). What a hit or the settings make of the
 * offsets must keep the rays hall hands the callbacks so: an error bound absurd for the point
 * (above 1/16 of the magnitudes it was computed from), a hit point beyond 1e30 and a fixed
 * offset beyond 1e30 are rejected with their detail; a large valid fixed offset that moves the
 * origin past the light skips that shadow query (nothing between can occlude). `want` and
 * `detail` are the documented outcome of the trace; in every case no callback sees a bad ray. */
static void extreme_run(fixture *f, const char *what, hall_ray ray, hall_status want,
                        uint32_t detail) {
    hall_trace_result out;
    hall_error err;
    g_case = what;
    f->world.own_tally = 1;
    if (!fixture_build(f)) {
        return;
    }
    fill(&out, sizeof out);
    if (want == HALL_STATUS_OK) {
        EXPECT_OK(err, hall_trace(f->tracer, f->scene, &ray, &out, &err));
        CHECK(isfinite(out.color.r) && isfinite(out.color.g) && isfinite(out.color.b));
    } else {
        EXPECT_FULL(err, hall_trace(f->tracer, f->scene, &ray, &out, &err), want, detail, ANY,
                    ANY, NO_INDEX);
        CHECK(untouched(&out, sizeof out));
    }
    CHECK(f->world.bad_direction == 0 && f->world.bad_ray == 0);
    CHECK(f->world.bad_origin == 0);
    CHECK(f->world.bad_t_max == 0);
    if (f->world.bad_origin || f->world.bad_t_max) {
        fprintf(stderr, "    (%ld rays with a non-finite origin, %ld with t_max <= 0 or NaN)\n",
                f->world.bad_origin, f->world.bad_t_max);
    }
    fixture_free(f);
}

static void extreme_input(void) {
    static const struct {
        hit_mode mode;
        const char *name;
    } modes[] = {
        {HIT_ERROR_20, "hit error bound 20"},
        {HIT_ERROR_3E38, "hit error bound 3e38"},
    };
    hall_ray up;
    hall_tracer *t = NULL;
    hall_error err;
    fixture f;
    size_t i, j;

    /* The odd answer, glass (so it has shadow, reflected and transmitted children), with an
     * error bound absurd for the point, at every place in the tree: rejected there. */
    for (i = 0; i < sizeof modes / sizeof modes[0]; i++) {
        for (j = 0; j < WHERE_COUNT; j++) {
            fixture_init(&f);
            aim(&f, 0, &WHERES[j], modes[i].mode, HIT_GOOD);
            f.world.odd_material = MAT_GLASS;
            extreme_run(&f, case_name(modes[i].name, WHERES[j].name), down(0),
                        HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_ERROR_BOUND);
        }
    }
    /* A large valid fixed offset on a glass floor: the origin moves past the point lights (6.7
     * and 10.4 away), so their shadow queries are skipped, never handed over with t_max < 0. */
    fixture_init(&f);
    f.world.floor[0] = MAT_GLASS;
    f.settings.offset = HALL_OFFSET_FIXED;
    f.settings.fixed_offset = 20.0f;
    extreme_run(&f, "fixed offset 20", down(0), HALL_STATUS_OK, 0u);
    /* A fixed offset beyond 1e30 is rejected when the tracer is made. */
    g_case = "fixed offset 3e38";
    f.settings = default_settings();
    f.settings.offset = HALL_OFFSET_FIXED;
    f.settings.fixed_offset = 3e38f;
    EXPECT_UNTOUCHED(t, err, hall_tracer_new(&f.settings, &t, &err),
                     HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_FIXED_OFFSET);
    /* Small ones are fine. */
    fixture_init(&f);
    f.world.floor[0] = MAT_GLASS;
    f.world.floor_normal = v3(0.6f, 0.0f, 0.8f);
    aim(&f, 0, &WHERES[0], HIT_ERROR_1E_3, HIT_GOOD);
    f.world.odd_material = MAT_GLASS;
    extreme_run(&f, "hit error bound 1e-3", down(0), HALL_STATUS_OK, 0u);
    fixture_init(&f);
    f.world.floor[0] = MAT_GLASS;
    f.settings.offset = HALL_OFFSET_FIXED;
    f.settings.fixed_offset = 1e-3f;
    extreme_run(&f, "fixed offset 1e-3", down(0), HALL_STATUS_OK, 0u);
    /* A glass ceiling at z = FLT_MAX, seen from below: a hit point beyond 1e30 is rejected
     * (its offset origin would be 256 ulps past FLT_MAX, a NaN). */
    fixture_init(&f);
    f.world.ceiling = 1;
    f.world.ceiling_z = FLT_MAX;
    f.world.ceiling_material = MAT_GLASS;
    up = down(0);
    up.origin.z = 1.0f;
    up.direction = v3(0, 0, 1);
    extreme_run(&f, "glass ceiling at z = FLT_MAX", up, HALL_STATUS_INVALID_HIT,
                HALL_DETAIL_HIT_POINT);
    /* A point light exactly at the hit point. */
    fixture_init(&f);
    f.lights[0].vector = v3(0, 0, 0);
    f.desc.occlusion = NULL;
    extreme_run(&f, "point light at the hit point", down(0), HALL_STATUS_OK, 0u);
    g_case = "";
}

/* The far end of the interval: a hit at exactly t_max is accepted (intersectors such as Embree
 * treat it as inclusive) and blocks the point light; one float past it is invalid. Shadow rays
 * walked with intersect carry the finite t_max (the distance to the light). */
static void interval_end(void) {
    fixture f;
    hall_trace_result out;
    hall_error err;
    hall_rgb lit_by_both;
    hall_ray ray = down(0);

    fixture_init(&f);
    f.desc.occlusion = NULL;
    if (!fixture_build(&f)) {
        return;
    }
    CHECK_STATUS(hall_trace(f.tracer, f.scene, &ray, &out, NULL), HALL_STATUS_OK);
    lit_by_both = out.color;
    f.world.target_kind[0] = HALL_RAY_KIND_SHADOW;
    f.world.modes[0] = HIT_AT_T_MAX;
    EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
    CHECK(out.color.r < lit_by_both.r && out.color.g < lit_by_both.g);
    CHECK(lit(out.color));
    CHECK(f.world.odd_answers > 0);
    f.world.modes[0] = HIT_T_PAST_T_MAX;
    fill(&out, sizeof out);
    EXPECT_FULL(err, hall_trace(f.tracer, f.scene, &ray, &out, &err), HALL_STATUS_INVALID_HIT,
                HALL_DETAIL_HIT_BEYOND_T_MAX, HALL_RAY_KIND_SHADOW, 0u, NO_INDEX);
    CHECK(untouched(&out, sizeof out));
    fixture_free(&f);
}

static void occlusion_answers(void) {
    static const struct {
        occlusion_mode mode;
        const char *name;
        hall_status status;
        uint32_t detail;
    } cases[] = {
        {OCC_NAN, "transmittance NaN", HALL_STATUS_INVALID_HIT, HALL_DETAIL_TRANSMITTANCE},
        {OCC_NEGATIVE, "transmittance negative", HALL_STATUS_INVALID_HIT,
         HALL_DETAIL_TRANSMITTANCE},
        {OCC_INFINITE, "transmittance inf", HALL_STATUS_INVALID_HIT, HALL_DETAIL_TRANSMITTANCE},
        {OCC_FAIL, "occlusion returns -3", HALL_STATUS_CALLBACK_FAILED, 0},
        /* A positive return is outside the contract (0 or negative), not "occluded". */
        {OCC_RETURN_1, "occlusion returns 1", HALL_STATUS_INVALID_HIT,
         HALL_DETAIL_CALLBACK_RESULT},
    };
    fixture f;
    hall_trace_result out, plain, results[2];
    hall_error err;
    hall_ray ray = down(0);
    size_t i;
    int depth;

    for (depth = 0; depth <= 1; depth++) {
        for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
            g_case = case_name(cases[i].name, depth == 0 ? "depth 0" : "depth 1");
            fixture_init(&f);
            f.world.occlusion = cases[i].mode;
            f.world.occlusion_depth = depth;
            if (depth == 1) {
                f.world.floor[0] = MAT_MIRROR; /* the ceiling's shadow ray is at depth 1 */
                f.world.ceiling = 1;
            }
            if (fixture_build(&f)) {
                fill(&out, sizeof out);
                EXPECT_FULL(err, hall_trace(f.tracer, f.scene, &ray, &out, &err),
                            cases[i].status, cases[i].detail, HALL_RAY_KIND_SHADOW,
                            (uint32_t)depth, NO_INDEX);
                CHECK(untouched(&out, sizeof out));
                fill(results, sizeof results);
                EXPECT_FULL(err, hall_trace_batch(f.tracer, f.scene, &ray, 1, results, &err),
                            HALL_STATUS_RAYS_FAILED, cases[i].detail, HALL_RAY_KIND_SHADOW,
                            (uint32_t)depth, 0);
                CHECK(failed_result(&results[0], cases[i].status, cases[i].detail,
                                    HALL_RAY_KIND_SHADOW, (uint32_t)depth));
                CHECK(untouched(&results[1], sizeof results[1]));
            }
            fixture_free(&f);
        }
    }
    /* Channels above 1 are taken as 1. */
    g_case = "transmittance 5";
    fixture_init(&f);
    if (fixture_build(&f)) {
        CHECK_STATUS(hall_trace(f.tracer, f.scene, &ray, &plain, NULL), HALL_STATUS_OK);
        f.world.occlusion = OCC_ABOVE_ONE;
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
        CHECK(same_rgb(out.color, plain.color) && f.world.occlusion_calls > 0);
    }
    fixture_free(&f);
    g_case = "";
}

static void background_answers(void) {
    static const background_mode bad[] = {BG_NAN, BG_NEGATIVE, BG_INFINITE};
    fixture f;
    hall_trace_result out;
    hall_error err;
    hall_ray ray = down(0);
    hall_settings st;
    size_t i;

    /* A primary ray that misses sees the callback's background. */
    fixture_init(&f);
    f.world.modes[0] = HIT_MISS;
    if (fixture_build(&f)) {
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
        CHECK(lit(out.color) && lit(out.background) && f.world.background_calls > 0);
        CHECK(out.first_material == UINT32_MAX && out.first_distance == 0.0f);
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            f.world.background = bad[i];
            EXPECT_UNTOUCHED(out, err, hall_trace(f.tracer, f.scene, &ray, &out, &err),
                             HALL_STATUS_INVALID_HIT, HALL_DETAIL_BACKGROUND);
        }
    }
    fixture_free(&f);

    /* A reflected ray that misses: the reflection ray at depth 1 met it. */
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        fixture_init(&f);
        f.world.floor[0] = MAT_MIRROR;
        f.world.background = bad[i];
        if (fixture_build(&f)) {
            EXPECT_FULL(err, hall_trace(f.tracer, f.scene, &ray, &out, &err),
                        HALL_STATUS_INVALID_HIT, HALL_DETAIL_BACKGROUND,
                        HALL_RAY_KIND_REFLECTION, 1u, NO_INDEX);
        }
        fixture_free(&f);
    }

    /* A branch cut by depth with bottom = BACKGROUND asks for the background too. */
    fixture_init(&f);
    f.world.floor[0] = MAT_MIRROR;
    f.world.background = BG_NAN;
    st = default_settings();
    st.max_depth = 0;
    st.bottom = HALL_BOTTOM_BACKGROUND;
    f.settings = st;
    if (fixture_build(&f)) {
        EXPECT_FULL(err, hall_trace(f.tracer, f.scene, &ray, &out, &err),
                    HALL_STATUS_INVALID_HIT, HALL_DETAIL_BACKGROUND, ANY, ANY, NO_INDEX);
    }
    fixture_free(&f);
}

/* ------------------------------------------------------------------------------------------ */
/* Batches.                                                                                     */

static void fresh_rays(hall_ray *rays, int n) {
    int i;
    for (i = 0; i < n; i++) {
        rays[i] = down(i);
    }
}

static void batches(void) {
    fixture f;
    hall_ray rays[COLUMNS];
    hall_trace_result results[COLUMNS], one;
    hall_error err;
    int i;

    /* One ray with an unusable hit, one invalid ray, two good ones: every ray is traced, the
     * bad ones get their own status and detail and a zero result, the call RAYS_FAILED with the
     * first failed ray's detail and index. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        f.world.modes[1] = HIT_T_NAN;
        rays[2].direction = v3(0, 0, 0);
        fill(results, sizeof results);
        EXPECT_FULL(err, hall_trace_batch(f.tracer, f.scene, rays, 4, results, &err),
                    HALL_STATUS_RAYS_FAILED, HALL_DETAIL_HIT_DISTANCE, HALL_RAY_KIND_PRIMARY, 0u,
                    1);
        CHECK(ok_result(&results[0]) && lit(results[0].color));
        CHECK(failed_result(&results[1], HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_DISTANCE,
                            HALL_RAY_KIND_PRIMARY, 0));
        CHECK(failed_result(&results[2], HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_RAY_DIRECTION,
                            0, 0));
        CHECK(ok_result(&results[3]) && lit(results[3].color));
        CHECK(untouched(&results[4], sizeof results[4]));
        CHECK(f.world.calls[3] > 0);
        /* The good rays get what one-ray calls give, every byte. */
        f.world.expect_primary = 0;
        CHECK_STATUS(hall_trace(f.tracer, f.scene, &rays[3], &one, NULL), HALL_STATUS_OK);
        CHECK(memcmp(&results[3], &one, sizeof one) == 0);
        CHECK_STATUS(hall_trace(f.tracer, f.scene, &rays[0], &one, NULL), HALL_STATUS_OK);
        CHECK(memcmp(&results[0], &one, sizeof one) == 0);
        f.world.expect_primary = -1;
        /* Without a hall_error. */
        CHECK_STATUS(hall_trace_batch(f.tracer, f.scene, rays, 4, results, NULL),
                     HALL_STATUS_RAYS_FAILED);
    }
    fixture_free(&f);

    /* Failures deeper in the tree: per-result ray kind and depth. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.desc.occlusion = NULL;
    f.world.ceiling = 1;
    aim(&f, 1, &WHERES[2], HIT_GN_ZERO, HIT_GOOD);             /* shadow, depth 0 */
    aim(&f, 2, &WHERES[3], HIT_MATERIAL_PAST_TABLE, HIT_GOOD); /* reflection, depth 1 */
    aim(&f, 3, &WHERES[4], HIT_DIFFUSE_NAN, HIT_GOOD);         /* shadow, depth 1 */
    aim(&f, 4, &WHERES[5], HIT_SN_NAN, HIT_GOOD);              /* transmission, depth 1 */
    f.desc.occlusion = NULL;
    f.world.ceiling = 1;
    if (fixture_build(&f)) {
        fresh_rays(rays, 6);
        fill(results, sizeof results);
        EXPECT_FULL(err, hall_trace_batch(f.tracer, f.scene, rays, 6, results, &err),
                    HALL_STATUS_RAYS_FAILED, HALL_DETAIL_GEOMETRIC_NORMAL, HALL_RAY_KIND_SHADOW,
                    0u, 1);
        CHECK(ok_result(&results[0]) && ok_result(&results[5]));
        CHECK(failed_result(&results[4], HALL_STATUS_INVALID_HIT, HALL_DETAIL_SHADING_NORMAL,
                            HALL_RAY_KIND_TRANSMISSION, 1));
        CHECK(untouched(&results[6], sizeof results[6]));
        CHECK(failed_result(&results[1], HALL_STATUS_INVALID_HIT, HALL_DETAIL_GEOMETRIC_NORMAL,
                            HALL_RAY_KIND_SHADOW, 0));
        CHECK(failed_result(&results[2], HALL_STATUS_INVALID_HIT, HALL_DETAIL_MATERIAL_ID,
                            HALL_RAY_KIND_REFLECTION, 1));
        CHECK(failed_result(&results[3], HALL_STATUS_INVALID_HIT, HALL_DETAIL_DIFFUSE_OVERRIDE,
                            HALL_RAY_KIND_SHADOW, 1));
        CHECK(f.world.targeted[1] > 0 && f.world.targeted[2] > 0 && f.world.targeted[3] > 0 &&
              f.world.targeted[4] > 0);
    }
    fixture_free(&f);

    /* A callback failure stops the batch: that ray and every later one get CALLBACK_FAILED,
     * and the later rays are not traced. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.world.modes[1] = HIT_FAIL;
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        fill(results, sizeof results);
        EXPECT_FULL(err, hall_trace_batch(f.tracer, f.scene, rays, 4, results, &err),
                    HALL_STATUS_RAYS_FAILED, 0u, HALL_RAY_KIND_PRIMARY, 0u, 1);
        CHECK(ok_result(&results[0]) && lit(results[0].color));
        CHECK(failed_result(&results[1], HALL_STATUS_CALLBACK_FAILED, 0, HALL_RAY_KIND_PRIMARY,
                            0));
        CHECK(failed_result(&results[2], HALL_STATUS_CALLBACK_FAILED, 0, ANY, ANY));
        CHECK(failed_result(&results[3], HALL_STATUS_CALLBACK_FAILED, 0, ANY, ANY));
        CHECK(f.world.calls[1] == 1 && f.world.calls[2] == 0 && f.world.calls[3] == 0);
    }
    fixture_free(&f);

    /* ... also from a shadow ray of the default walk. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    aim(&f, 2, &WHERES[2], HIT_FAIL, HIT_GOOD);
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        fill(results, sizeof results);
        EXPECT_FULL(err, hall_trace_batch(f.tracer, f.scene, rays, 4, results, &err),
                    HALL_STATUS_RAYS_FAILED, 0u, HALL_RAY_KIND_SHADOW, 0u, 2);
        CHECK(ok_result(&results[0]) && ok_result(&results[1]));
        CHECK(failed_result(&results[2], HALL_STATUS_CALLBACK_FAILED, 0, HALL_RAY_KIND_SHADOW,
                            0));
        CHECK(failed_result(&results[3], HALL_STATUS_CALLBACK_FAILED, 0, ANY, ANY));
        CHECK(f.world.calls[3] == 0);
    }
    fixture_free(&f);

    /* An unusable hit before the callback failure: err names the first failed ray. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.world.modes[1] = HIT_T_NAN;
    f.world.modes[2] = HIT_FAIL;
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        fill(results, sizeof results);
        EXPECT_FULL(err, hall_trace_batch(f.tracer, f.scene, rays, 4, results, &err),
                    HALL_STATUS_RAYS_FAILED, HALL_DETAIL_HIT_DISTANCE, HALL_RAY_KIND_PRIMARY, 0u,
                    1);
        CHECK(ok_result(&results[0]) && lit(results[0].color));
        CHECK(failed_result(&results[1], HALL_STATUS_INVALID_HIT, HALL_DETAIL_HIT_DISTANCE,
                            HALL_RAY_KIND_PRIMARY, 0));
        CHECK(failed_result(&results[2], HALL_STATUS_CALLBACK_FAILED, 0, HALL_RAY_KIND_PRIMARY,
                            0));
        CHECK(failed_result(&results[3], HALL_STATUS_CALLBACK_FAILED, 0, ANY, ANY));
        CHECK(f.world.calls[3] == 0);
    }
    fixture_free(&f);

    /* The invalid ray first. (The old INVALID_MATERIAL of a hit on an invalid material cannot
     * happen any more: hall_scene_new rejects the table. A material past the table instead.) */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.world.modes[2] = HIT_MATERIAL_PAST_TABLE;
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        rays[0].origin.y = INFINITY;
        fill(results, sizeof results);
        EXPECT_FULL(err, hall_trace_batch(f.tracer, f.scene, rays, 4, results, &err),
                    HALL_STATUS_RAYS_FAILED, HALL_DETAIL_RAY_ORIGIN, 0u, 0u, 0);
        CHECK(failed_result(&results[0], HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_RAY_ORIGIN, 0,
                            0));
        CHECK(ok_result(&results[1]) && lit(results[1].color));
        CHECK(failed_result(&results[2], HALL_STATUS_INVALID_HIT, HALL_DETAIL_MATERIAL_ID,
                            HALL_RAY_KIND_PRIMARY, 0));
        CHECK(ok_result(&results[3]) && lit(results[3].color));
    }
    fixture_free(&f);

    /* An occlusion failure stops it too. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.world.occlusion = OCC_FAIL;
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        fill(results, sizeof results);
        EXPECT_FULL(err, hall_trace_batch(f.tracer, f.scene, rays, 4, results, &err),
                    HALL_STATUS_RAYS_FAILED, 0u, HALL_RAY_KIND_SHADOW, 0u, 0);
        CHECK(failed_result(&results[0], HALL_STATUS_CALLBACK_FAILED, 0, HALL_RAY_KIND_SHADOW,
                            0));
        for (i = 1; i < 4; i++) {
            CHECK(failed_result(&results[i], HALL_STATUS_CALLBACK_FAILED, 0, ANY, ANY));
        }
        CHECK(f.world.calls[1] == 0);
    }
    fixture_free(&f);

    /* Every ray good, trees of every kind (mirrors, a ceiling, the default walk in odd
     * columns): OK, and ray->primary is the ray's index in every callback. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.world.ceiling = 1;
    for (i = 0; i < COLUMNS; i++) {
        f.world.floor[i] = (uint32_t)(i % MATERIALS);
    }
    if (fixture_build(&f)) {
        fresh_rays(rays, COLUMNS);
        f.world.bad_primary = 0;
        fill(results, sizeof results);
        EXPECT_OK(err, hall_trace_batch(f.tracer, f.scene, rays, COLUMNS, results, &err));
        for (i = 0; i < COLUMNS; i++) {
            CHECK(ok_result(&results[i]) && f.world.calls[i] > 0);
            CHECK(f.world.floor[i] != MAT_MIRROR || f.world.calls[i] > 1); /* reflected */
        }
        CHECK(f.world.bad_primary == 0 && f.world.occlusion_calls > 0);
    }
    f.desc.occlusion = NULL;
    if (fixture_build(&f)) {
        world_reset_counts(&f.world);
        EXPECT_OK(err, hall_trace_batch(f.tracer, f.scene, rays, COLUMNS, results, &err));
        CHECK(f.world.bad_primary == 0 && f.world.occlusion_calls == 0);
    }
    fixture_free(&f);

    /* A rejected call writes nothing. */
    fixture_init(&f);
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        EXPECT_UNTOUCHED(results, err, hall_trace_batch(NULL, f.scene, rays, 4, results, &err),
                         HALL_STATUS_NULL_ARGUMENT, 0u);
        EXPECT_UNTOUCHED(results, err, hall_trace_batch(f.tracer, NULL, rays, 4, results, &err),
                         HALL_STATUS_NULL_ARGUMENT, 0u);
        EXPECT_UNTOUCHED(results, err,
                         hall_trace_batch(f.tracer, f.scene, NULL, 4, results, &err),
                         HALL_STATUS_NULL_ARGUMENT, 0u);
        EXPECT(err, hall_trace_batch(f.tracer, f.scene, rays, 4, NULL, &err),
               HALL_STATUS_NULL_ARGUMENT, 0u);
        EXPECT_OK(err, hall_trace_batch(f.tracer, f.scene, NULL, 0, NULL, &err));
        EXPECT_UNTOUCHED(results, err,
                         hall_trace_batch(f.tracer, f.scene, rays, SIZE_MAX, results, &err),
                         HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_COUNT);
        /* A count whose rays fit in memory but whose results do not. */
        EXPECT_UNTOUCHED(results, err,
                         hall_trace_batch(f.tracer, f.scene, rays,
                                          PTRDIFF_MAX / sizeof(hall_trace_result) + 1, results,
                                          &err),
                         HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_COUNT);
#if SIZE_MAX > UINT32_MAX
        /* More than UINT32_MAX rays (rejected before any is read). */
        EXPECT_UNTOUCHED(results, err,
                         hall_trace_batch(f.tracer, f.scene, rays, (size_t)UINT32_MAX + 1,
                                          results, &err),
                         HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_COUNT);
#endif
        CHECK(f.world.calls[0] == 0);
    }
    fixture_free(&f);
}

static void color_batches(void) {
    fixture f;
    hall_ray rays[4];
    hall_trace_result results[4];
    hall_rgb colors[4];
    hall_status statuses[4];
    hall_error err;
    int i;

    /* As the batch: RAYS_FAILED, per-ray statuses, the first failed ray in err; the same
     * colors, bit for bit, as hall_trace_batch; black for the failed rays. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.world.modes[1] = HIT_T_NAN;
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        rays[2].direction = v3(0, 0, 0);
        CHECK_STATUS(hall_trace_batch(f.tracer, f.scene, rays, 4, results, NULL),
                     HALL_STATUS_RAYS_FAILED);
        fill(colors, sizeof colors);
        fill(statuses, sizeof statuses);
        EXPECT_FULL(err, hall_trace_colors(f.tracer, f.scene, rays, 4, colors, statuses, &err),
                    HALL_STATUS_RAYS_FAILED, HALL_DETAIL_HIT_DISTANCE, HALL_RAY_KIND_PRIMARY, 0u,
                    1);
        CHECK(statuses[0] == HALL_STATUS_OK && statuses[1] == HALL_STATUS_INVALID_HIT &&
              statuses[2] == HALL_STATUS_INVALID_ARGUMENT && statuses[3] == HALL_STATUS_OK);
        for (i = 0; i < 4; i++) {
            CHECK(same_rgb(colors[i], results[i].color));
        }
        CHECK(black(colors[1]) && black(colors[2]) && lit(colors[0]) && lit(colors[3]));
        /* statuses may be NULL. */
        fill(colors, sizeof colors);
        EXPECT_FULL(err, hall_trace_colors(f.tracer, f.scene, rays, 4, colors, NULL, &err),
                    HALL_STATUS_RAYS_FAILED, HALL_DETAIL_HIT_DISTANCE, HALL_RAY_KIND_PRIMARY, 0u,
                    1);
        for (i = 0; i < 4; i++) {
            CHECK(same_rgb(colors[i], results[i].color));
        }
        /* All good. */
        fresh_rays(rays, 4);
        f.world.modes[1] = HIT_GOOD;
        CHECK_STATUS(hall_trace_batch(f.tracer, f.scene, rays, 4, results, NULL), HALL_STATUS_OK);
        fill(statuses, sizeof statuses);
        EXPECT_OK(err, hall_trace_colors(f.tracer, f.scene, rays, 4, colors, statuses, &err));
        for (i = 0; i < 4; i++) {
            CHECK(statuses[i] == HALL_STATUS_OK && same_rgb(colors[i], results[i].color));
        }
        EXPECT_OK(err, hall_trace_colors(f.tracer, f.scene, NULL, 0, NULL, NULL, &err));
    }
    fixture_free(&f);

    /* Trees of every kind (matte, mirror, plastic, glass under a ceiling): the same colors, bit
     * for bit, as hall_trace_batch. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.world.ceiling = 1;
    for (i = 0; i < COLUMNS; i++) {
        f.world.floor[i] = (uint32_t)(i % MATERIALS);
    }
    if (fixture_build(&f)) {
        hall_ray many[COLUMNS];
        hall_trace_result full[COLUMNS];
        hall_rgb many_colors[COLUMNS];
        hall_status many_statuses[COLUMNS];
        fresh_rays(many, COLUMNS);
        many[5].direction = v3(0.01f, -0.2f, -1.0f); /* staying in its column */
        many[6].direction = v3(-0.01f, 0.4f, -2.0f);
        CHECK_STATUS(hall_trace_batch(f.tracer, f.scene, many, COLUMNS, full, NULL),
                     HALL_STATUS_OK);
        EXPECT_OK(err, hall_trace_colors(f.tracer, f.scene, many, COLUMNS, many_colors,
                                         many_statuses, &err));
        for (i = 0; i < COLUMNS; i++) {
            CHECK(many_statuses[i] == HALL_STATUS_OK && same_rgb(many_colors[i], full[i].color));
        }
    }
    fixture_free(&f);

    /* A callback failure stops it: the later rays untraced. */
    fixture_init(&f);
    f.world.expect_primary = -1;
    f.world.modes[1] = HIT_FAIL;
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
        fill(colors, sizeof colors);
        fill(statuses, sizeof statuses);
        EXPECT_FULL(err, hall_trace_colors(f.tracer, f.scene, rays, 4, colors, statuses, &err),
                    HALL_STATUS_RAYS_FAILED, 0u, HALL_RAY_KIND_PRIMARY, 0u, 1);
        CHECK(statuses[0] == HALL_STATUS_OK && lit(colors[0]));
        for (i = 1; i < 4; i++) {
            CHECK(statuses[i] == HALL_STATUS_CALLBACK_FAILED && black(colors[i]));
        }
        CHECK(f.world.calls[2] == 0 && f.world.calls[3] == 0);
    }
    fixture_free(&f);

    /* A rejected call writes neither colors nor statuses. */
    fixture_init(&f);
    if (fixture_build(&f)) {
        fresh_rays(rays, 4);
#define CHECK_COLORS_REJECTED(call, want, det)                                                 \
    do {                                                                                       \
        fill(colors, sizeof colors);                                                           \
        fill(statuses, sizeof statuses);                                                       \
        EXPECT(err, call, want, det);                                                          \
        CHECK(untouched(colors, sizeof colors) && untouched(statuses, sizeof statuses));       \
    } while (0)
        CHECK_COLORS_REJECTED(hall_trace_colors(NULL, f.scene, rays, 4, colors, statuses, &err),
                              HALL_STATUS_NULL_ARGUMENT, 0u);
        CHECK_COLORS_REJECTED(hall_trace_colors(f.tracer, NULL, rays, 4, colors, statuses, &err),
                              HALL_STATUS_NULL_ARGUMENT, 0u);
        CHECK_COLORS_REJECTED(hall_trace_colors(f.tracer, f.scene, NULL, 4, colors, statuses,
                                                &err),
                              HALL_STATUS_NULL_ARGUMENT, 0u);
        CHECK_COLORS_REJECTED(hall_trace_colors(f.tracer, f.scene, rays, 4, NULL, statuses, &err),
                              HALL_STATUS_NULL_ARGUMENT, 0u);
        CHECK_COLORS_REJECTED(hall_trace_colors(f.tracer, f.scene, rays, SIZE_MAX, colors,
                                                statuses, &err),
                              HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_COUNT);
        CHECK_COLORS_REJECTED(hall_trace_colors(f.tracer, f.scene, rays,
                                                PTRDIFF_MAX / sizeof(hall_ray) + 1, colors,
                                                statuses, &err),
                              HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_COUNT);
#if SIZE_MAX > UINT32_MAX
        CHECK_COLORS_REJECTED(hall_trace_colors(f.tracer, f.scene, rays, (size_t)UINT32_MAX + 1,
                                                colors, statuses, &err),
                              HALL_STATUS_INVALID_ARGUMENT, HALL_DETAIL_COUNT);
#endif
#undef CHECK_COLORS_REJECTED
        CHECK(f.world.calls[0] == 0);
    }
    fixture_free(&f);
}

/* max_depth past HALL_MAX_DEPTH_CAP is clamped: between two mirrors, with epsilon 0, the tree
 * stops at depth 32 (and the callbacks never see a deeper ray). */
static void depth_cap(void) {
    const uint32_t depths[] = {HALL_MAX_DEPTH_CAP, HALL_MAX_DEPTH_CAP + 1, 1000, UINT32_MAX};
    fixture f;
    hall_trace_result out;
    hall_error err;
    hall_ray ray = down(0);
    size_t i;
    for (i = 0; i < sizeof depths / sizeof depths[0]; i++) {
        fixture_init(&f);
        f.world.floor[0] = MAT_MIRROR;
        f.world.ceiling = 1;
        f.world.ceiling_material = MAT_MIRROR;
        f.settings.max_depth = depths[i];
        f.settings.epsilon = 0.0f;
        if (fixture_build(&f)) {
            fill(&out, sizeof out);
            EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &out, &err));
            CHECK(ok_result(&out) && out.counters.deepest == HALL_MAX_DEPTH_CAP);
            CHECK(out.counters.cut_by_depth > 0 && out.counters.reflection == HALL_MAX_DEPTH_CAP);
            CHECK(f.world.deepest == HALL_MAX_DEPTH_CAP);
        }
        fixture_free(&f);
    }
}

static void frees(void) {
    /* NULL is ignored. */
    hall_tracer_free(NULL);
    hall_scene_free(NULL);
    CHECK(hall_scene_bytes(NULL) == 0);
}

/* Over every callback call of the whole program. */
static void callback_contract(void) {
    CHECK(g_rays_checked > 1000);
    CHECK(g_bad_direction == 0); /* every direction a callback got was unit length */
    CHECK(g_bad_primary == 0);   /* ray->primary was the ray's index in the batch (0 alone) */
    CHECK(g_bad_origin == 0);    /* a finite origin */
    CHECK(g_bad_t_max == 0);     /* t_max > 0 */
    CHECK(g_bad_ray == 0);       /* kind, depth, transmittance and radiance in: consistent */
    CHECK(g_dirty_hit == 0);     /* the hit was zeroed before each intersect call */
    printf("  (%ld callback calls checked, \"extreme input\" aside: %ld non-unit directions, "
           "%ld wrong ray->primary, %ld non-finite origins, %ld t_max <= 0 or NaN, %ld other "
           "inconsistencies, %ld hits not zeroed)\n",
           g_rays_checked, g_bad_direction, g_bad_primary, g_bad_origin, g_bad_t_max, g_bad_ray,
           g_dirty_hit);
}

/* Dispersion: presets, the index, the scene's table and the settings' bands. */
static void dispersion(void) {
    hall_dispersion d, table[MATERIALS];
    hall_settings def = default_settings(), st;
    hall_tracer *t;
    hall_scene *s;
    hall_error err;
    hall_trace_result got, rgb_result;
    hall_ray ray = down(0);
    fixture f;
    float n;

    /* Presets and the index. */
    memset(&d, 0, sizeof d);
    CHECK(def.bands == 12);
    CHECK_STATUS(hall_dispersion_preset(HALL_GLASS_N_BK7, &d), HALL_STATUS_OK);
    CHECK(d.kind == HALL_DISPERSION_KIND_SELLMEIER);
    CHECK(d.convention == HALL_INDEX_CONVENTION_RELATIVE_TO_AIR);
    n = 0.0f;
    /* The index is absolute: the catalog's n_d in air (1.5168) times air's (HALL_IOR_AIR). */
    EXPECT_OK(err, hall_dispersion_index(&d, HALL_D_LINE_NM, &n, &err));
    CHECK(fabsf(n - 1.5168f * HALL_IOR_AIR) < 1e-5f);
    /* The same coefficients read as absolute give the catalog's number. */
    d.convention = HALL_INDEX_CONVENTION_ABSOLUTE;
    EXPECT_OK(err, hall_dispersion_index(&d, HALL_D_LINE_NM, &n, &err));
    CHECK(fabsf(n - 1.5168f) < 1e-5f);
    d.convention = 2;
    EXPECT_UNTOUCHED_FIELD(n, err, hall_dispersion_index(&d, 500.0f, &n, &err),
                           HALL_STATUS_INVALID_MATERIAL, HALL_DETAIL_MATERIAL_VALUE,
                           HALL_FIELD_DISPERSION_CONVENTION);
    CHECK_STATUS(hall_dispersion_preset(HALL_GLASS_DIAMOND, &d), HALL_STATUS_OK);
    EXPECT_OK(err, hall_dispersion_index(&d, HALL_D_LINE_NM, &n, &err));
    CHECK(fabsf(n - HALL_IOR_DIAMOND) < 1e-5f);
    EXPECT_UNTOUCHED(n, err, hall_dispersion_index(&d, 300.0f, &n, &err),
                     HALL_STATUS_INVALID_ARGUMENT, 0u);
    EXPECT_UNTOUCHED(n, err, hall_dispersion_index(&d, NAN, &n, &err),
                     HALL_STATUS_INVALID_ARGUMENT, 0u);
    EXPECT(err, hall_dispersion_index(&d, 500.0f, NULL, &err), HALL_STATUS_NULL_ARGUMENT, 0u);
    EXPECT(err, hall_dispersion_index(NULL, 500.0f, &n, &err), HALL_STATUS_NULL_ARGUMENT, 0u);
    CHECK_STATUS(hall_dispersion_preset(0, &d), HALL_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(hall_dispersion_preset(6, &d), HALL_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(hall_dispersion_preset(HALL_GLASS_WATER, NULL), HALL_STATUS_NULL_ARGUMENT);
    memset(&d, 0, sizeof d); /* NONE has no index of its own */
    EXPECT_UNTOUCHED(n, err, hall_dispersion_index(&d, 500.0f, &n, &err),
                     HALL_STATUS_INVALID_ARGUMENT, 0u);
    d.convention = HALL_INDEX_CONVENTION_RELATIVE_TO_AIR; /* nor a convention */
    EXPECT_UNTOUCHED_FIELD(n, err, hall_dispersion_index(&d, 500.0f, &n, &err),
                           HALL_STATUS_INVALID_MATERIAL, HALL_DETAIL_MATERIAL_VALUE,
                           HALL_FIELD_DISPERSION_CONVENTION);
    /* Unusable models: a pole at 500 nm, an unknown kind, an unused coefficient set. */
    memset(&d, 0, sizeof d);
    d.kind = HALL_DISPERSION_KIND_SELLMEIER;
    d.coefficients[0] = 1.0f;
    d.coefficients[4] = 0.25f;
    EXPECT_UNTOUCHED(n, err, hall_dispersion_index(&d, 500.0f, &n, &err),
                     HALL_STATUS_INVALID_MATERIAL, HALL_DETAIL_MATERIAL_DISPERSION);
    d.kind = 3;
    EXPECT_UNTOUCHED_FIELD(n, err, hall_dispersion_index(&d, 500.0f, &n, &err),
                           HALL_STATUS_INVALID_MATERIAL, HALL_DETAIL_MATERIAL_VALUE,
                           HALL_FIELD_DISPERSION_KIND);
    memset(&d, 0, sizeof d);
    d.kind = HALL_DISPERSION_KIND_CAUCHY;
    d.coefficients[0] = 1.5f;
    d.coefficients[3] = 1.0f;
    EXPECT_UNTOUCHED_FIELD(n, err, hall_dispersion_index(&d, 500.0f, &n, &err),
                           HALL_STATUS_INVALID_MATERIAL, HALL_DETAIL_MATERIAL_VALUE,
                           HALL_FIELD_DISPERSION_COEFFICIENTS);

    /* Bands: above 64 is refused; 0 and 64 are not. */
    st = def;
    st.bands = HALL_MAX_BANDS + 1;
    EXPECT_UNTOUCHED(t, err, hall_tracer_new(&st, &t, &err), HALL_STATUS_INVALID_ARGUMENT,
                     HALL_DETAIL_BANDS);
    st.bands = HALL_MAX_BANDS;
    t = NULL;
    EXPECT_OK(err, hall_tracer_new(&st, &t, &err));
    hall_tracer_free(t);

    /* A glass floor: RGB without a dispersions table, split into bands with one. */
    fixture_init(&f);
    f.world.floor[0] = MAT_GLASS;
    if (fixture_build(&f)) {
        fill(&rgb_result, sizeof rgb_result);
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &rgb_result, &err));
        CHECK(ok_result(&rgb_result) && rgb_result.counters.splits == 0);
        CHECK(rgb_result.counters.transmission > 0);
    }
    memset(table, 0, sizeof table);
    CHECK_STATUS(hall_dispersion_preset(HALL_GLASS_N_BK7, &table[MAT_GLASS]), HALL_STATUS_OK);
    f.desc.dispersions = table;
    if (fixture_build(&f)) {
        fill(&got, sizeof got);
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &got, &err));
        CHECK(ok_result(&got) && got.counters.splits == 1);
        CHECK(got.counters.transmission > rgb_result.counters.transmission);
    }
    /* With bands 0 the dispersions are there but unused: the RGB result, byte for byte. */
    f.settings = def;
    f.settings.bands = 0;
    if (fixture_build(&f)) {
        fill(&got, sizeof got);
        EXPECT_OK(err, hall_trace(f.tracer, f.scene, &ray, &got, &err));
        CHECK(memcmp(&got, &rgb_result, sizeof got) == 0);
    }
    /* A bad entry names its material. */
    table[MAT_MIRROR].kind = 7;
    EXPECT_FIELD_AT(err, hall_scene_new(&f.desc, &s, &err), HALL_STATUS_INVALID_MATERIAL,
                    HALL_DETAIL_MATERIAL_VALUE, HALL_FIELD_DISPERSION_KIND, (uint32_t)MAT_MIRROR);
    table[MAT_MIRROR].kind = HALL_DISPERSION_KIND_CAUCHY;
    table[MAT_MIRROR].coefficients[0] = NAN;
    EXPECT_AT(err, hall_scene_new(&f.desc, &s, &err), HALL_STATUS_INVALID_MATERIAL,
              HALL_DETAIL_MATERIAL_DISPERSION, (uint32_t)MAT_MIRROR);
    table[MAT_MIRROR] = table[MAT_MATTE];

    /* hall_settings_init writes this header's struct and refuses any other size. */
    fill(&st, sizeof st);
    CHECK_STATUS(hall_settings_init(&st, sizeof st - 2), HALL_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(hall_settings_init(&st, 52), HALL_STATUS_INVALID_ARGUMENT);
    CHECK(untouched(&st, sizeof st));
    CHECK_STATUS(hall_settings_init(NULL, sizeof st), HALL_STATUS_NULL_ARGUMENT);
    CHECK_STATUS(hall_settings_init(&st, sizeof st), HALL_STATUS_OK);
    CHECK(memcmp(&st, &def, sizeof st) == 0);
    fixture_free(&f);
}

static void run(const char *name, void (*group)(void)) {
    int p = passed, f = failed;
    group();
    printf("%-40s %5d passed, %d failed\n", name, passed - p, failed - f);
}

int main(void) {
    printf("bad_input: hall %s, C ABI %u (header %d)\n", hall_version(),
           (unsigned)hall_abi_version(), HALL_ABI_VERSION);
    run("statuses and versions", statuses_and_versions);
    run("details", details);
    run("vector and Fresnel helpers", helpers);
    run("materials (validate, scene table)", materials);
    run("lights (validate, scene, shade)", lights);
    run("local shading, shadow filter", shading);
    run("tracers (settings)", tracers);
    run("scenes (descriptions)", scenes);
    run("trace arguments", trace_arguments);
    run("hit problems (primary, shadow, deeper)", hit_problems);
    run("check order", check_order);
    run("accepted hits", accepted_hits);
    run("interval end", interval_end);
    run("extreme input", extreme_input);
    run("occlusion answers", occlusion_answers);
    run("background answers", background_answers);
    run("batches", batches);
    run("color batches", color_batches);
    run("depth cap", depth_cap);
    run("frees", frees);
    run("callback contract", callback_contract);
    run("dispersion", dispersion);
    printf("bad_input: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
