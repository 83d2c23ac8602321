/* The lists of one pass: candidates (leaf particles that passed the group's
 * cylinder), survivors (candidates that passed one packet's cylinder, with
 * their rows) and the (row, survivor) jobs, laid out in scratch memory; and
 * the group state that holds them. */
#ifndef RBF_KERNEL_LISTS_TPL_H
#define RBF_KERNEL_LISTS_TPL_H

/* The particles that passed one packet's filter in this pass, in traversal
 * order, waiting for the kernel (structure of arrays, RBF_SURVIVORS_MAX + L
 * entries each: a compressed vector store may write L past the end). The
 * kernel then runs one flat loop over (row, survivor) jobs, so a particle's
 * row count is never a branch of its own: a packet adds ~400 particles of
 * 1-8 rows per pass, and a loop per particle mispredicted at each one's end. */
typedef struct RBF_FN(survivors) {
    float *x, *y, *z, *w;     /* position, kappa * value */
    float *a, *r2;            /* -log2(e) / 2r^2 and the support (per-particle radii only) */
    float *first, *last;      /* window rows the support may reach */
    float *gw, *wa;           /* lit, per-particle radii: w / r^2; attribute: w a */
    float *cand;              /* candidate number (exact: < 2^24) */
    uint32_t *field;          /* multi-field scenes only */
    uint32_t *touched;        /* lane-samples the particle reached */
    int *job_row, *job_of;    /* RBF_JOBS_MAX + RBF_JOB_CHUNK entries each */
    int n;
} RBF_FN(survivors);

/* The leaf particles that passed the group's cylinder (all its packets), in
 * traversal order: each packet filters these instead of the leaves. */
typedef struct RBF_FN(candidates) {
    float *x, *y, *z, *w, *r;           /* r: per-particle radii only */
    float *s2;                /* amplitude-aware truncation: the support factors s_i^2 */
    float *wa;                /* attribute: w a */
    uint32_t *field, *index;  /* multi-field or traced runs only */
    uint32_t *reached;        /* some packet's sample got the particle */
    int n;
} RBF_FN(candidates);

/* Lays out the survivor, job and candidate lists in scratch memory from `at`
 * (rbf_kernel_scratch_floats counts them), once per tile: the candidates'
 * `reached` flags start at 0 and every processing leaves them so. */
static void RBF_FN(lists_init)(RBF_FN(survivors) *sv, RBF_FN(candidates) *cd, float *at)
{
    const size_t n = RBF_SURVIVORS_MAX + 64, nj = RBF_JOBS_MAX + RBF_JOB_CHUNK + 64;
    const size_t nc = RBF_CANDIDATES_MAX + 64;
    float **fl[11] = {&sv->x,  &sv->y,     &sv->z,    &sv->w,    &sv->a,  &sv->r2,
                      &sv->first, &sv->last, &sv->cand, &sv->gw, &sv->wa};
    for (int i = 0; i < 11; ++i, at += n)
        *fl[i] = at;
    uint32_t **u[2] = {&sv->field, &sv->touched};
    for (int i = 0; i < 2; ++i, at += n)
        *u[i] = (uint32_t *)(void *)at;
    sv->job_row = (int *)(void *)at;
    sv->job_of = (int *)(void *)(at + nj);
    at += 2 * nj;
    sv->n = 0;
    float **fc[7] = {&cd->x, &cd->y, &cd->z, &cd->w, &cd->r, &cd->wa, &cd->s2};
    for (int i = 0; i < 7; ++i, at += nc)
        *fc[i] = at;
    uint32_t **uc[3] = {&cd->field, &cd->index, &cd->reached};
    for (int i = 0; i < 3; ++i, at += nc)
        *uc[i] = (uint32_t *)(void *)at;
    memset(cd->reached, 0, RBF_CANDIDATES_MAX * sizeof *cd->reached);
    cd->n = 0;
}

/* Floats of scratch the group's windows take before the lists. */
static inline size_t RBF_FN(windows_floats)(const rbf_frame *f)
{
    return RBF_GROUP * (size_t)f->K * L * ((size_t)f->num_fields * (size_t)f->channels + 3);
}

/* A group of RBF_GROUP packets (2 x 2) that traverse the BVH and filter the
 * leaves together: a particle's support is some 15 pixels wide, so one 4x4
 * packet's traversal and leaf filter found nearly the same particles as its
 * neighbours'. Each packet then filters only the group's candidates. */
typedef struct RBF_FN(group) {
    RBF_FN(packet) pk[RBF_GROUP];
    RBF_FN(window) win[RBF_GROUP];
    vmask in_pass[RBF_GROUP];
    int any[RBF_GROUP];   /* the packet has lanes in this pass */
    rbf_cylinder cyl;     /* bounds every packet's active lanes */
    RBF_FN(survivors) sv;
    RBF_FN(candidates) cd;
} RBF_FN(group);

#endif
