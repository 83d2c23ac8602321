/* The name tables of the public enums (lib/params/enum_names.c). */
#ifndef RBF_ENUM_NAMES_H
#define RBF_ENUM_NAMES_H

#include <stddef.h>
#include <stdio.h>

#include "rbfvol.h"

typedef enum rbf_enum_kind {
    RBF_ENUM_ISA,
    RBF_ENUM_EXP_MODE,
    RBF_ENUM_KERNEL,
    RBF_ENUM_BVH_QUALITY,
    RBF_ENUM_PROJECTION,
    RBF_ENUM_KIND_COUNT
} rbf_enum_kind;

typedef struct rbf_enum_names {
    const char *what;         /* "backend": for messages */
    const char *const *names; /* indexed by the enum's value */
    int count;
} rbf_enum_names;

const rbf_enum_names *rbf_enum_names_of(rbf_enum_kind kind);
const char *rbf_enum_name(rbf_enum_kind kind, int value);   /* "unknown" outside the enum */
void rbf_enum_list(rbf_enum_kind kind, char *buf, size_t size); /* "a, b or c" */
rbf_status rbf_enum_from_name(rbf_enum_kind kind, const char *name, int *out);

#endif
