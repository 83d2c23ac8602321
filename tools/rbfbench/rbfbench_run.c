/* rbfbench's run: the timing loop (one warm-up frame per variant, then
 * --frames rounds, round-robin), the bare kernel rates, the errors against the
 * double-precision reference, the grid baseline, the sweeps' values, and the
 * figures derived from a timed variant that every output reports. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbfbench.h"

const char *exp_name(rbf_exp_mode m) { return rbf_exp_mode_name(m); }

int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_of(const double *v, int n)
{
    double *t = malloc((size_t)n * sizeof *t), m;
    int i;
    if (!t)
        return v[0];
    for (i = 0; i < n; ++i)
        t[i] = v[i];
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    m = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    free(t);
    return m;
}

static metrics compare(const rbf_framebuffer *a, const rbf_framebuffer *b)
{
    metrics m;
    int w, h;
    size_t i, n;
    const float *pa = rbf_framebuffer_pixels(a), *pb = rbf_framebuffer_pixels(b);
    double se = 0.0, mx = 0.0;
    rbf_framebuffer_size(a, &w, &h);
    n = (size_t)w * (size_t)h * 4u;
    for (i = 0; i < n; ++i) {
        const double d = fabs((double)pa[i] - (double)pb[i]);
        se += d * d;
        if (d > mx || d != d)
            mx = d;
    }
    m.valid = 1;
    m.rmse = sqrt(se / (double)n);
    m.max_abs = mx;
    /* peak 1: premultiplied RGBA of an emission-absorption image lies in [0, 1] */
    m.psnr = m.rmse > 0.0 ? -20.0 * log10(m.rmse) : INFINITY;
    return m;
}

/* Warm-up, then `frames` rounds over all variants. fb is width x height.
 * The warm-up frame counts the work (params.count_work: evaluations, slots,
 * particles; the counts of a frame do not depend on timing); the timed
 * frames do not, since counting costs 5-10% of a frame. */
int time_variants(variant *v, int nv, int frames, const bench_scene *s, rbf_framebuffer *fb)
{
    int f, i;
    for (i = 0; i < nv; ++i) {
        double t0;
        rbf_render_params counted = v[i].params;
        counted.count_work = 1;
        progress("warm-up %d/%d: %s", i + 1, nv, rbf_isa_name(v[i].params.isa));
        t0 = now_ms();
        if (rbf_render(v[i].scene, &s->camera, s->views, s->num_tfns, &counted, fb,
                       &v[i].stats) != RBF_OK)
            return lib_error("rbf_render");
        v[i].warmup_ms = now_ms() - t0;
    }
    for (f = 0; f < frames; ++f)
        for (i = 0; i < nv; ++i) {
            double t0;
            rbf_render_stats timed;
            rbf_render_params plain = v[i].params;
            plain.count_work = 0;
            progress("frame %d/%d: variant %d/%d (%s)", f + 1, frames, i + 1, nv,
                     rbf_isa_name(v[i].params.isa));
            t0 = now_ms();
            if (rbf_render(v[i].scene, &s->camera, s->views, s->num_tfns, &plain, fb,
                           &timed) != RBF_OK)
                return lib_error("rbf_render");
            v[i].ms[f] = now_ms() - t0;
        }
    for (i = 0; i < nv; ++i) {
        int k;
        v[i].median = median_of(v[i].ms, frames);
        v[i].min = v[i].ms[0];
        for (k = 1; k < frames; ++k)
            if (v[i].ms[k] < v[i].min)
                v[i].min = v[i].ms[k];
    }
    return 0;
}

/* Bare kernel rate per (backend, exp mode) used by the variants, measured
 * KERNEL_REPS times round-robin; the median is kept. */
int measure_kernel_rates(variant *v, int nv, double seconds)
{
    double rates[RBF_ISA_COUNT][EXP_MODES][KERNEL_REPS];
    int need[RBF_ISA_COUNT][EXP_MODES], threads[RBF_ISA_COUNT][EXP_MODES];
    int r, a, e, i;
    memset(need, 0, sizeof need);
    for (i = 0; i < nv; ++i) {
        need[v[i].stats.isa][v[i].params.exp_mode] = 1;
        threads[v[i].stats.isa][v[i].params.exp_mode] = v[i].stats.threads;
    }
    for (r = 0; r < KERNEL_REPS; ++r)
        for (a = 0; a < RBF_ISA_COUNT; ++a)
            for (e = 0; e < EXP_MODES; ++e) {
                if (!need[a][e])
                    continue;
                progress("kernel rate %d/%d: %s, %s exp", r + 1, KERNEL_REPS,
                         rbf_isa_name((rbf_isa)a), exp_name((rbf_exp_mode)e));
                if (rbf_measure_kernel_rate((rbf_isa)a, (rbf_exp_mode)e, threads[a][e], seconds,
                                            &rates[a][e][r]) != RBF_OK)
                    return lib_error("rbf_measure_kernel_rate");
            }
    for (i = 0; i < nv; ++i)
        v[i].kernel_rate = median_of(rates[v[i].stats.isa][v[i].params.exp_mode], KERNEL_REPS);
    return 0;
}

static int get_reference(ref_cache *c, const bench_scene *s, const rbf_scene *scene,
                         const rbf_render_params *p, int w, int h, ref_entry **out)
{
    int i;
    rbf_render_params rp = *p;
    ref_entry *r;
    double t0;
    for (i = 0; i < c->count; ++i) {
        r = &c->e[i];
        if (r->dt == p->dt && r->sigma == p->sigma && r->kappa == p->kappa &&
            r->alpha_ext == p->alpha_ext && r->kernel == p->kernel &&
            r->adaptive_steps == p->adaptive_steps &&
            r->amplitude_tolerance == p->amplitude_tolerance) {
            *out = r;
            return 0;
        }
    }
    if (c->count == (int)(sizeof c->e / sizeof *c->e))
        return EXIT_LIB;
    r = &c->e[c->count];
    memset(r, 0, sizeof *r);
    r->dt = p->dt, r->sigma = p->sigma, r->kappa = p->kappa, r->alpha_ext = p->alpha_ext;
    r->kernel = p->kernel;
    r->adaptive_steps = p->adaptive_steps;
    r->amplitude_tolerance = p->amplitude_tolerance;
    rp.width = w, rp.height = h;
    if (rbf_framebuffer_create(w, h, &r->fb) != RBF_OK)
        return lib_error("rbf_framebuffer_create");
    progress("reference %dx%d (dt %g, sigma %g, alpha-ext %g, %s kernel) ...", w, h, p->dt,
             p->sigma, p->alpha_ext, rbf_kernel_name(p->kernel));
    t0 = now_ms();
    if (rbf_render_reference(scene, &s->camera, s->views, s->num_tfns, &rp, r->fb) != RBF_OK) {
        rbf_framebuffer_release(r->fb);
        return lib_error("rbf_render_reference");
    }
    r->ms = now_ms() - t0;
    c->total_ms += r->ms;
    ++c->count;
    *out = r;
    return 0;
}

void free_references(ref_cache *c)
{
    int i;
    for (i = 0; i < c->count; ++i)
        rbf_framebuffer_release(c->e[i].fb);
    c->count = 0;
}

/* The setting of the swept parameter that the converged reference uses:
 * finer dt, wider support, no early termination. */
rbf_render_params converged_params(const options *o, const rbf_render_params *p)
{
    rbf_render_params c = *p;
    int i;
    c.adaptive_steps = 0.0f; /* converged: every sample of the fixed grid */
    c.amplitude_tolerance = 0.0f; /* and every particle's whole support */
    if (o->set_conv) {
        /* DT alone: the variant's own sigma and kernel at a finer step */
        c.dt = (float)o->conv_dt;
        if (o->conv_sigma > 0.0) {
            c.sigma = (float)o->conv_sigma;
            c.kernel = RBF_KERNEL_GAUSSIAN;
        }
        c.alpha_ext = 1.0f;
    } else if (o->sweep == SWEEP_DT) {
        float lo = p->dt;
        for (i = 0; i < o->num_values; ++i)
            if ((float)o->values[i] < lo)
                lo = (float)o->values[i];
        c.dt = 0.5f * lo;
    } else if (o->sweep == SWEEP_SIGMA) {
        float hi = 4.0f;
        for (i = 0; i < o->num_values; ++i)
            if ((float)o->values[i] > hi)
                hi = (float)o->values[i];
        c.sigma = hi + 1.0f;
    } else if (o->sweep == SWEEP_ALPHA_EXT) {
        c.alpha_ext = 1.0f;
    }
    return c;
}

/* Is there a converged reference ('conv' errors) besides the same-parameter one? */
int has_conv(const options *o)
{
    return o->set_conv || o->sweep == SWEEP_DT || o->sweep == SWEEP_SIGMA ||
           o->sweep == SWEEP_ALPHA_EXT || o->sweep == SWEEP_ADAPTIVE_STEPS ||
           o->sweep == SWEEP_AMPLITUDE_TOLERANCE;
}

int measure_errors(variant *v, int nv, const options *o, const bench_scene *s,
                   ref_cache *refs, rbf_render_params *conv_out)
{
    rbf_framebuffer *fb = NULL;
    rbf_render_params conv;
    ref_entry *rc = NULL, *rs = NULL;
    int i, rv;
    if (rbf_framebuffer_create(o->err_w, o->err_h, &fb) != RBF_OK)
        return lib_error("rbf_framebuffer_create");
    conv = converged_params(o, &v[0].params);
    *conv_out = conv;
    for (i = 0; i < nv; ++i) {
        conv = converged_params(o, &v[i].params);
        if (has_conv(o) &&
            (rv = get_reference(refs, s, v[i].scene, &conv, o->err_w, o->err_h, &rc)) != 0) {
            rbf_framebuffer_release(fb);
            return rv;
        }
        rbf_render_params p = v[i].params;
        p.width = o->err_w;
        p.height = o->err_h;
        if ((rv = get_reference(refs, s, v[i].scene, &v[i].params, o->err_w, o->err_h, &rs)) !=
            0) {
            rbf_framebuffer_release(fb);
            return rv;
        }
        progress("error check %d/%d: %s", i + 1, nv, rbf_isa_name(p.isa));
        if (rbf_render(v[i].scene, &s->camera, s->views, s->num_tfns, &p, fb, NULL) != RBF_OK) {
            rbf_framebuffer_release(fb);
            return lib_error("rbf_render (error check)");
        }
        v[i].err_same = compare(fb, rs->fb);
        v[i].err_conv = rc ? compare(fb, rc->fb) : v[i].err_same;
    }
    rbf_framebuffer_release(fb);
    return 0;
}

/* One grid spacing of --baseline grid: resampled once, then timed like a
 * variant (warm-up, then --frames frames; after the RBF variants, not
 * interleaved with them), and its error measured against the same references. */
int run_grid_baseline(const options *o, const bench_scene *s, const rbf_scene *scene,
                      ref_cache *refs, const rbf_render_params *conv, grid_result *out)
{
    rbf_framebuffer *fb = NULL, *efb = NULL;
    double *ms = malloc((size_t)o->frames * sizeof *ms);
    int i, f, rv = 0;
    if (!ms)
        return EXIT_LIB;
    if (rbf_framebuffer_create(s->params.width, s->params.height, &fb) != RBF_OK ||
        rbf_framebuffer_create(o->err_w, o->err_h, &efb) != RBF_OK) {
        rv = lib_error("rbf_framebuffer_create");
        goto done;
    }
    for (i = 0; i < o->num_spacings && rv == 0; ++i) {
        grid_result *r = &out[i];
        rbf_grid *g = NULL;
        rbf_render_stats st;
        rbf_render_params p = s->params, ep;
        memset(r, 0, sizeof *r);
        r->spacing = o->spacings[i];
        progress("grid baseline %d/%d: resampling at spacing %g", i + 1, o->num_spacings,
                 r->spacing);
        if (rbf_grid_create(scene, r->spacing, &p, &g) != RBF_OK ||
            rbf_grid_get_info(g, &r->info) != RBF_OK) {
            rv = lib_error("rbf_grid_create");
            break;
        }
        for (f = -1; f < o->frames && rv == 0; ++f) {
            progress("grid baseline %d/%d: frame %d/%d", i + 1, o->num_spacings, f + 1, o->frames);
            if (rbf_render_grid(g, &s->camera, s->views, s->num_tfns, &p, fb, &st) != RBF_OK)
                rv = lib_error("rbf_render_grid");
            else if (f >= 0)
                ms[f] = st.ms;
        }
        if (rv == 0) {
            r->median = median_of(ms, o->frames);
            r->min = ms[0];
            for (f = 1; f < o->frames; ++f)
                r->min = ms[f] < r->min ? ms[f] : r->min;
            r->samples = st.samples;
        }
        if (rv == 0 && !o->no_error) {
            ref_entry *rs = NULL, *rc = NULL;
            ep = p;
            ep.width = o->err_w, ep.height = o->err_h;
            if ((rv = get_reference(refs, s, scene, &p, o->err_w, o->err_h, &rs)) == 0 &&
                has_conv(o))
                rv = get_reference(refs, s, scene, conv, o->err_w, o->err_h, &rc);
            if (rv == 0 && rbf_render_grid(g, &s->camera, s->views, s->num_tfns, &ep, efb, NULL) !=
                               RBF_OK)
                rv = lib_error("rbf_render_grid (error check)");
            if (rv == 0) {
                r->err_same = compare(efb, rs->fb);
                r->err_conv = rc ? compare(efb, rc->fb) : r->err_same;
            }
        }
        rbf_grid_release(g);
    }
done:
    rbf_framebuffer_release(fb);
    rbf_framebuffer_release(efb);
    free(ms);
    return rv;
}

/* ---------------------------------------------------------------- sweeps */
/* 1 if the library accepts the mode: a kernel-rate run of a few microseconds. */
static int exp_supported(rbf_exp_mode m)
{
    double rate;
    return rbf_measure_kernel_rate(RBF_ISA_SCALAR, m, 1, 1e-6, &rate) == RBF_OK;
}

void default_values(options *o, const rbf_render_params *p)
{
    static const double dt_mul[] = {0.25, 0.5, 1.0, 2.0};
    static const double sigma[] = {1.5, 2.0, 2.5, 3.0, 4.0};
    static const double alpha[] = {0.9, 0.95, 0.99, 0.999, 1.0};
    static const double buf[] = {8, 16, 32, 64, 128, 256};
    static const double leaf[] = {2, 4, 8, 16, 32};
    const double *src = NULL;
    int n = 0, i;
    if (o->num_values)
        return;
    switch (o->sweep) {
    case SWEEP_DT:
        for (i = 0; i < 4; ++i)
            o->values[i] = dt_mul[i] * p->dt;
        o->num_values = 4;
        return;
    case SWEEP_SIGMA: src = sigma, n = 5; break;
    case SWEEP_ALPHA_EXT: src = alpha, n = 5; break;
    case SWEEP_EXP:
        for (i = 0; i < EXP_MODES; ++i)
            if (exp_supported((rbf_exp_mode)i))
                o->values[o->num_values++] = i;
        return;
    case SWEEP_BUFFER_LEN: src = buf, n = 6; break;
    case SWEEP_LEAF_SIZE: src = leaf, n = 5; break;
    case SWEEP_ADAPTIVE_STEPS:
        for (i = 0; i < 4; ++i)
            o->values[i] = pow(3.0, i);
        o->num_values = 4;
        return;
    case SWEEP_AMPLITUDE_TOLERANCE:
        for (i = 0; i < 4; ++i)
            o->values[i] = i == 0 ? 0.0 : pow(10.0, -5 + i); /* 0, 1e-4, 1e-3, 1e-2 */
        o->num_values = 4;
        return;
    case SWEEP_KERNEL:
        o->values[0] = RBF_KERNEL_GAUSSIAN;
        o->values[1] = RBF_KERNEL_SMOOTH;
        o->num_values = 2;
        return;
    default: return;
    }
    for (i = 0; i < n; ++i)
        o->values[i] = src[i];
    o->num_values = n;
}

int check_values(const options *o)
{
    int i;
    for (i = 0; i < o->num_values; ++i) {
        const double x = o->values[i];
        int ok = 1;
        switch (o->sweep) {
        case SWEEP_DT:
        case SWEEP_SIGMA: ok = x > 0.0; break;
        case SWEEP_ALPHA_EXT: ok = x > 0.0 && x <= 1.0; break;
        case SWEEP_BUFFER_LEN: ok = x >= 1 && x <= 4096 && x == floor(x); break;
        case SWEEP_LEAF_SIZE: ok = x >= 1 && x <= 32 && x == floor(x); break;
        case SWEEP_ADAPTIVE_STEPS: ok = x == 0.0 || (x >= 1.0 && x <= 1e4); break;
        case SWEEP_AMPLITUDE_TOLERANCE: ok = x >= 0.0 && x < 1.0; break;
        default: break;
        }
        if (!ok)
            return i;
    }
    return -1;
}

void apply_value(sweep_id sw, double x, rbf_render_params *p)
{
    switch (sw) {
    case SWEEP_DT: p->dt = (float)x; break;
    case SWEEP_SIGMA: p->sigma = (float)x; break;
    case SWEEP_ALPHA_EXT: p->alpha_ext = (float)x; break;
    case SWEEP_EXP: p->exp_mode = (rbf_exp_mode)(int)x; break;
    case SWEEP_BUFFER_LEN: p->buffer_len = (int)x; break;
    case SWEEP_KERNEL: p->kernel = (rbf_kernel)(int)x; break;
    case SWEEP_ADAPTIVE_STEPS: p->adaptive_steps = (float)x; break;
    case SWEEP_AMPLITUDE_TOLERANCE: p->amplitude_tolerance = (float)x; break;
    default: break;
    }
}

/* ---------------------------------------------------------------- derived figures */
double ratio_to(const variant *v, int nv, int i, rbf_isa base)
{
    int k;
    for (k = 0; k < nv; ++k)
        if (v[k].params.isa == base && v[k].value == v[i].value)
            return v[k].median / v[i].median;
    return NAN;
}

double evals_per_s(const variant *v)
{
    return (double)v->stats.evaluations / (v->median * 1e-3);
}

/* The best SIMD mask efficiency the backend's packet shape allows: a kernel
 * that computed only the rows some lane needs. The efficiency figure cannot
 * exceed it while the kernel runs no faster than the bare kernel rate. */
double mask_bound(const variant *v)
{
    int lanes, w, h;
    rbf_isa_packet_shape(v->params.isa, &lanes, &w, &h);
    return v->stats.kernel_rows_reached
               ? (double)v->stats.evaluations / ((double)v->stats.kernel_rows_reached * lanes)
               : NAN;
}

double samples_per_s(const variant *v)
{
    return (double)v->stats.samples / (v->median * 1e-3);
}

const char *value_label(const options *o, double value, char *buf, size_t cap)
{
    if (o->sweep == SWEEP_EXP)
        snprintf(buf, cap, "%s", exp_name((rbf_exp_mode)(int)value));
    else if (o->sweep == SWEEP_KERNEL)
        snprintf(buf, cap, "%s", rbf_kernel_name((rbf_kernel)(int)value));
    else if (o->sweep == SWEEP_BUFFER_LEN || o->sweep == SWEEP_LEAF_SIZE)
        snprintf(buf, cap, "%d", (int)value);
    else
        snprintf(buf, cap, "%.6g", value);
    return buf;
}
