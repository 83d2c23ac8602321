/* Every public enum's names in one place: rbf_*_name and rbf_*_from_name for the
 * backend, exp mode, kernel shape, BVH quality and camera projection, and the same
 * tables for the parameter table (lib/params/params.c), so a front end never spells them. */
#include <string.h>

#include "params/enum_names.h"
#include "runtime/error.h"

static const char *const isa_names[] = {"auto", "scalar", "sse", "avx2", "avx512"};
static const char *const exp_mode_names[] = {"accurate", "fast"};
static const char *const kernel_names[] = {"gaussian", "smooth"};
static const char *const bvh_quality_names[] = {"low", "medium", "high"};
static const char *const projection_names[] = {"perspective", "orthographic"};

#define TABLE(what, names) {what, names, (int)(sizeof names / sizeof names[0])}
static const rbf_enum_names tables[RBF_ENUM_KIND_COUNT] = {
    TABLE("backend", isa_names),           TABLE("exp mode", exp_mode_names),
    TABLE("kernel", kernel_names),         TABLE("BVH quality", bvh_quality_names),
    TABLE("projection", projection_names),
};
#undef TABLE

const rbf_enum_names *rbf_enum_names_of(rbf_enum_kind kind) { return &tables[kind]; }

const char *rbf_enum_name(rbf_enum_kind kind, int value)
{
    const rbf_enum_names *t = &tables[kind];
    return value >= 0 && value < t->count ? t->names[value] : "unknown";
}

/* "a, b or c" into buf. */
void rbf_enum_list(rbf_enum_kind kind, char *buf, size_t size)
{
    const rbf_enum_names *t = &tables[kind];
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < t->count && used < size; ++i) {
        const char *sep = i == 0 ? "" : i == t->count - 1 ? " or " : ", ";
        int n = snprintf(buf + used, size - used, "%s%s", sep, t->names[i]);
        if (n < 0)
            break;
        used += (size_t)n;
    }
}

rbf_status rbf_enum_from_name(rbf_enum_kind kind, const char *name, int *out)
{
    if (!name || !out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", name ? "out" : "name");
    const rbf_enum_names *t = &tables[kind];
    for (int i = 0; i < t->count; ++i)
        if (strcmp(name, t->names[i]) == 0) {
            *out = i;
            return RBF_OK;
        }
    char list[128];
    rbf_enum_list(kind, list, sizeof list);
    return rbf_fail(RBF_ERR_BAD_PARAMETER, "unknown %s \"%s\": expected %s", t->what, name, list);
}

#define NAME_FUNCTIONS(type, prefix, kind)                              \
    const char *prefix##_name(type value) { return rbf_enum_name(kind, (int)value); } \
    rbf_status prefix##_from_name(const char *name, type *out)          \
    {                                                                   \
        int v = 0;                                                      \
        rbf_status st = rbf_enum_from_name(kind, name, &v);             \
        if (st == RBF_OK)                                               \
            *out = (type)v;                                             \
        return st;                                                      \
    }
NAME_FUNCTIONS(rbf_isa, rbf_isa, RBF_ENUM_ISA)
NAME_FUNCTIONS(rbf_exp_mode, rbf_exp_mode, RBF_ENUM_EXP_MODE)
NAME_FUNCTIONS(rbf_kernel, rbf_kernel, RBF_ENUM_KERNEL)
NAME_FUNCTIONS(rbf_bvh_quality, rbf_bvh_quality, RBF_ENUM_BVH_QUALITY)
NAME_FUNCTIONS(rbf_projection, rbf_projection, RBF_ENUM_PROJECTION)
#undef NAME_FUNCTIONS
