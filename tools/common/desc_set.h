/* rbftools: the set of items a render description gives (rbft_desc.set).
 *
 * Items are numbered (RBFT_SET_SOURCE ... RBFT_SET_COUNT - 1, scene_file.h);
 * the set holds one bit per item in as many 64-bit words as the items need,
 * so adding an item is adding a name before RBFT_SET_COUNT. The set is a
 * struct: a mask test written as `set & item` does not compile, every test
 * goes through these helpers. */
#ifndef RBFT_DESC_SET_H
#define RBFT_DESC_SET_H

#include <stdint.h>

#define RBFT_SET_WORDS 2 /* 128 items */
#define RBFT_SET_END (-1) /* ends an item list */

typedef struct rbft_set {
    uint64_t w[RBFT_SET_WORDS];
} rbft_set;

static inline int rbft_set_valid_item(int item)
{
    return item >= 0 && item < 64 * RBFT_SET_WORDS;
}

/* 1 if item is in s. */
static inline int rbft_set_has(rbft_set s, int item)
{
    return rbft_set_valid_item(item) && (s.w[item / 64] >> (item % 64) & 1u);
}

static inline void rbft_set_add(rbft_set *s, int item)
{
    if (rbft_set_valid_item(item))
        s->w[item / 64] |= (uint64_t)1 << (item % 64);
}

static inline void rbft_set_remove(rbft_set *s, int item)
{
    if (rbft_set_valid_item(item))
        s->w[item / 64] &= ~((uint64_t)1 << (item % 64));
}

/* The items of a list ending in RBFT_SET_END. */
static inline rbft_set rbft_set_of_list(const int *items)
{
    rbft_set s = {{0}};
    for (; *items != RBFT_SET_END; ++items)
        rbft_set_add(&s, *items);
    return s;
}
/* RBFT_SET_OF(RBFT_SET_DT, RBFT_SET_SIGMA): the set of those items. */
#define RBFT_SET_OF(...) rbft_set_of_list((const int[]){__VA_ARGS__, RBFT_SET_END})

static inline rbft_set rbft_set_none(void)
{
    rbft_set s = {{0}};
    return s;
}

static inline rbft_set rbft_set_union(rbft_set a, rbft_set b)
{
    for (int k = 0; k < RBFT_SET_WORDS; ++k)
        a.w[k] |= b.w[k];
    return a;
}

static inline rbft_set rbft_set_intersect(rbft_set a, rbft_set b)
{
    for (int k = 0; k < RBFT_SET_WORDS; ++k)
        a.w[k] &= b.w[k];
    return a;
}

/* a without the items of b. */
static inline rbft_set rbft_set_minus(rbft_set a, rbft_set b)
{
    for (int k = 0; k < RBFT_SET_WORDS; ++k)
        a.w[k] &= ~b.w[k];
    return a;
}

static inline int rbft_set_empty(rbft_set s)
{
    for (int k = 0; k < RBFT_SET_WORDS; ++k)
        if (s.w[k])
            return 0;
    return 1;
}

/* 1 if some item of items is in s. */
static inline int rbft_set_any(rbft_set s, rbft_set items)
{
    return !rbft_set_empty(rbft_set_intersect(s, items));
}

static inline int rbft_set_equal(rbft_set a, rbft_set b)
{
    for (int k = 0; k < RBFT_SET_WORDS; ++k)
        if (a.w[k] != b.w[k])
            return 0;
    return 1;
}

#endif
