/* rbfbench's texts: --help (its render parameters' lines from the library's
 * table), and the text table: the header (machine, scene, BVH, camera, render
 * parameters, plan, protocol), then the backends' table with the per-frame
 * counts and the error check, or the sweep's table; the grid baseline. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>

#include "param_options.h"
#include "particle_file.h"
#include "rbfbench.h"

void print_usage(FILE *f)
{
    fprintf(f,
        "usage: rbfbench [options]\n"
        "Times one scene through every supported SIMD backend (alternating them\n"
        "frame by frame in one process) and reports ms/frame, speed-ups, samples/s,\n"
        "evaluations/s, efficiency against the bare kernel rate, BVH build time,\n"
        "memory, and error against the double-precision reference.\n"
        "\n"
        "Scene (default: --scene clustered --n 200000 --seed 1):\n"
        "  --preset NAME       peer | clustered1m (docs/rbfbench.md); options override it\n"
        "  --scene-file F.json render description (docs/tools.md): its scene, camera,\n"
        "                      transfer functions and render parameters over the\n"
        "                      preset; options override it (docs/rbfbench.md)\n"
        "  --scene NAME        uniform | clustered | nanosphere\n"
        "  --n N               number of particles (suffix k or M allowed: 1M)\n"
        "  --seed S            generator seed\n"
        "  --file PATH         particle file instead of a built-in scene (any format:\n"
        "                      raw .rbfp, XYZ, PDB, LAMMPS, HDF5, .npy)\n"
        "  --subset N          keep N particles of the scene or file, a random subset\n"
        "                      seeded by --seed and nested across N (k/M suffixes); the\n"
        "                      camera, transfer function and dt stay the full set's\n"
        "%s"
        "  --bvh-quality Q     low | medium | high      --leaf-size N (1..32)\n"
        "\n"
        "Rendering (defaults: the scene's preset dt, sigma 2, kappa 1, alpha-ext 0.99):\n"
        "  --width W --height H   image size (default 1024 x 1024)\n"
        "  --threads N         worker threads, rendering and BVH build (default 0 = one per core)\n"
        "  --exp MODE          accurate | fast\n"
        "  --kernel K          gaussian | smooth (docs/accuracy.md)\n"
        "  --adaptive-steps F  steps grow with footprint and falling transmittance, up to\n"
        "                      F dt (3, 9, 27, ...; docs/accuracy.md); 0: fixed dt\n"
        "  --amplitude-tolerance E  supports end where a particle's term falls below E\n"
        "                      times the transfer function's range (docs/accuracy.md)\n"
        "  --target-error E    let the library choose sigma, dt, alpha-ext and exp for\n"
        "                      this max abs error; the error check then measures it\n"
        "                      against dt/8, sigma 6 (unless --converged is given)\n"
        "  --colormap LIST     one colour map per field, comma-separated (the last\n"
        "                      repeats): %s,\n"
        "                      or PATH.json[:MAP] (ParaView), over the preset's range\n"
        "\n"
        "Measurement:\n"
        "  --backends LIST     comma list of scalar,sse,avx2,avx512 or 'all'\n"
        "                      (default all the CPU supports; sweeps: the widest)\n"
        "  --frames N          timed frames per variant after one warm-up (default 7, >= 1)\n"
        "  --kernel-seconds S  length of each bare-kernel measurement (default 0.3)\n"
        "  --error-size W[xH]  resolution of the error check (default 128, same camera\n"
        "                      and aspect)      --no-error   skip the error check\n"
        "  --variants          time every kernel variant (lighting, attribute, exp,\n"
        "                      radius kind, fields) on the scene, widest backend\n"
        "                      (or each of --backends); wall and CPU ms per frame\n"
        "  --variant-cases LIST  only these variants (implies --variants): lean,\n"
        "                      lighting, attribute, lighting+attribute, exp-fast,\n"
        "                      other-radius, other-radius+lighting, two-fields, all\n"
        "  --sweep WHAT        dt | sigma | alpha-ext | exp | buffer-len | leaf-size |\n"
        "                      kernel | adaptive-steps | amplitude-tolerance: ms/frame\n"
        "                      and error for each value\n"
        "  --values LIST       sweep values (comma list; dt: world units)\n"
        "                      (--sweep kernel: gaussian,smooth; adaptive-steps: 1,3,9,27)\n"
        "  --converged DT[,SIGMA]  'conv' errors against a reference at this dt, no\n"
        "                      early termination, and each variant's own sigma and\n"
        "                      kernel, or the truncated Gaussian at SIGMA\n"
        "  --baseline grid     also time the structured-grid baseline (resampled,\n"
        "                      trilinear ray casting) at each --grid-spacing H[,H...]\n"
        "\n"
        "Output:\n"
        "  --json PATH|-  --csv PATH|-   machine-readable results (- = stdout; the\n"
        "                      text table then goes to stderr)\n"
        "  --progress | --no-progress    progress line on stderr (default: if a tty)\n"
        "  --quiet             no text table (with --json/--csv)\n"
        "  --drop-staged       commit with rbf_scene_set_keep_staged(scene, 0): the\n"
        "                      staged copies are freed after commit (staged_bytes 0)\n"
        "  --build-only        no rendering: commit the scene --frames times at each BVH\n"
        "                      quality (low, medium, high alternating; or --bvh-quality)\n"
        "                      and print build/commit wall ms, process CPU ms, particles/s\n"
        "  -h, --help          this text\n"
        "\n"
        "Exit status: 0 ok, 1 library or I/O error, 2 bad options.\n",
        rbft_read_options_help(), rbft_tfn_ramp_names());
    fprintf(f, "\nRender parameters (the library's table: its ranges, and the library's defaults\n"
               "where the lines above name none of this program's or the scene's preset):\n");
    rbft_param_options_help(f, takes_param_option);
}

static void fmt_num(char *buf, size_t cap, const char *fmt, double x)
{
    if (isnan(x))
        snprintf(buf, cap, "-");
    else if (isinf(x))
        snprintf(buf, cap, "inf");
    else
        snprintf(buf, cap, fmt, x);
}

static void print_header(FILE *f, const run_info *ri)
{
    const options *o = ri->o;
    const bench_scene *s = ri->s;
    const rbf_render_params *p = &s->params;
    const rbf_camera *c = &s->camera;
    fprintf(f, "rbfbench  %s\n", ri->command);
    fprintf(f, "cpu       %s, %d logical CPUs, %d threads ran; load average %.2f at start, "
               "%.2f at end\n",
            ri->cpu, ri->cpus, ri->threads, ri->load_start, ri->load_end);
    if (o->preset != PRESET_NONE)
        fprintf(f, "preset    %s\n", o->preset == PRESET_PEER ? "peer" : "clustered1m");
    fprintf(f, "scene     %s, N = %zu, seed %llu, %u field(s), %s radius (mean %.6g, max %.6g)\n",
            s->name, ri->info.num_particles, (unsigned long long)s->seed, ri->info.num_fields,
            ri->info.per_particle_radius ? "per-particle" : "one", s->mean_radius,
            ri->info.max_radius);
    if (s->full_n)
        fprintf(f, "subset    %zu of the %zu particles (--subset, seed %llu); camera, transfer "
                   "function, dt and mean radius are the full set's\n",
                ri->info.num_particles, s->full_n, (unsigned long long)s->seed);
    fprintf(f, "bvh       %.1f ms build, %zu nodes, %zu leaves, depth %zu, leaf <= %d; "
               "scene+BVH %.1f MB = %.1f B/particle (+ %.1f MB of the setters' copies)\n",
            ri->info.build_ms, ri->info.bvh_nodes, ri->info.bvh_leaves, ri->info.bvh_depth,
            s->leaf_size, ri->info.bytes / 1048576.0,
            (double)ri->info.bytes / (double)ri->info.num_particles,
            ri->info.staged_bytes / 1048576.0);
    fprintf(f, "camera    %s eye (%g, %g, %g) look-at (%g, %g, %g) up (%g, %g, %g) fovy %g\n",
            c->projection == RBF_PERSPECTIVE ? "perspective" : "orthographic", c->eye[0],
            c->eye[1], c->eye[2], c->look_at[0], c->look_at[1], c->look_at[2], c->up[0], c->up[1],
            c->up[2], c->projection == RBF_PERSPECTIVE ? c->fovy_degrees : c->height);
    fprintf(f, "render    %dx%d, dt %.6g (%s), sigma %g, kappa %g, alpha-ext %g, buffer-len %d, "
               "tile %d, exp %s, kernel %s, no lighting\n",
            p->width, p->height, p->dt, s->dt_note, p->sigma, p->kappa, p->alpha_ext,
            p->buffer_len, p->tile_size, exp_name(p->exp_mode), rbf_kernel_name(p->kernel));
    fprintf(f, "tfn       %s\n", s->tf_note);
    if (s->target_error > 0.0)
        fprintf(f, "target    max abs error %g: chose sigma %g, dt %g, alpha-ext %g, exp %s; "
                   "predicted %.3g (truncation %.2g + step %.2g + termination %.2g; %d pilot "
                   "renders at %dx%d; first dt from the smallest radius on screen, %.3g)\n",
                s->target_error, s->plan.sigma, s->plan.dt, s->plan.alpha_ext,
                exp_name(s->plan.exp_mode), s->plan.predicted, s->plan.truncation, s->plan.step,
                s->plan.termination, s->plan.pilot_renders, s->plan.pilot_width,
                s->plan.pilot_height, s->plan.min_radius);
    if (s->target_error > 0.0)
        fprintf(f, "planning  %.1f ms wall, %.1f ms CPU, once (the frames below render the "
                   "chosen settings; rbf_render with target_error plans at every call); "
                   "process CPU %.3f of one frame's at those settings (%.1f ms)\n",
                s->plan_ms, s->plan_cpu_ms, s->plan_cpu_ms / s->plan_frame_cpu_ms,
                s->plan_frame_cpu_ms);
    fprintf(f, "timing    %d timed frames per variant after 1 warm-up, variants alternated "
               "round-robin; kernel rate: median of %d x %.2g s\n",
            o->frames, KERNEL_REPS, o->kernel_seconds);
    if (ri->skipped && *ri->skipped)
        fprintf(f, "skipped   %s (not supported by this CPU/OS)\n", ri->skipped);
}

/* One row per backend, the counts per frame and the SIMD mask efficiency. */
static void print_backends(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const bench_scene *s = ri->s;
    char a[32], b[32];
    int i;
    fprintf(f, "%-7s %5s %6s %10s %10s %9s %7s %11s %10s %10s %6s %8s %7s %6s\n", "backend",
            "lanes", "packet", "median ms", "min ms", "x scalar", "x sse", "Msamples/s",
            "Gevals/s", "kernel G/s", "eff", "BVH ms", "MB", "B/part");
    for (i = 0; i < nv; ++i) {
        char shape[16];
        snprintf(shape, sizeof shape, "%dx%d", v[i].pw, v[i].ph);
        fmt_num(a, sizeof a, "%.2f", ratio_to(v, nv, i, RBF_ISA_SCALAR));
        fmt_num(b, sizeof b, "%.2f", ratio_to(v, nv, i, RBF_ISA_SSE));
        fprintf(f, "%-7s %5d %6s %10.1f %10.1f %9s %7s %11.1f %10.4g %10.4g %5.1f%% %8.1f "
                   "%7.1f %6.1f\n",
                rbf_isa_name(v[i].params.isa), v[i].lanes, shape, v[i].median, v[i].min, a, b,
                samples_per_s(&v[i]) * 1e-6, evals_per_s(&v[i]) * 1e-9,
                v[i].kernel_rate * 1e-9, 100.0 * evals_per_s(&v[i]) / v[i].kernel_rate,
                v[i].build_ms, v[i].bytes / 1048576.0,
                (double)v[i].bytes / (double)ri->info.num_particles);
    }
    if (s->target_error > 0.0) /* what a frame that plans costs more */
        fprintf(f, "\nplanning / median frame (%s): %.3f wall\n",
                rbf_isa_name(v[nv - 1].params.isa), s->plan_ms / v[nv - 1].median);
    if (s->target_error > 0.0 && v[nv - 1].stats.kernel_slots > 0) /* by counting, not timing */
        fprintf(f, "planning work / frame's (%s): %.3f of the kernel slots (%llu), %.3f of the "
                   "evaluations (%llu), %.3f of the samples\n",
                rbf_isa_name(v[nv - 1].params.isa),
                (double)s->plan.pilot_kernel_slots / (double)v[nv - 1].stats.kernel_slots,
                (unsigned long long)s->plan.pilot_kernel_slots,
                (double)s->plan.pilot_evaluations / (double)v[nv - 1].stats.evaluations,
                (unsigned long long)s->plan.pilot_evaluations,
                (double)s->plan.pilot_samples / (double)v[nv - 1].stats.samples);
    fprintf(f, "\nper frame: %llu samples, %llu evaluations (%.2f per sample), %llu "
               "particles added, %llu nodes visited, %llu passes (%s)\n",
            (unsigned long long)v[nv - 1].stats.samples,
            (unsigned long long)v[nv - 1].stats.evaluations,
            (double)v[nv - 1].stats.evaluations / (double)v[nv - 1].stats.samples,
            (unsigned long long)v[nv - 1].stats.particles_visited,
            (unsigned long long)v[nv - 1].stats.nodes_visited,
            (unsigned long long)v[nv - 1].stats.passes, rbf_isa_name(v[nv - 1].params.isa));
    for (i = 0; i + 1 < nv; ++i)
        if (v[i].stats.evaluations != v[nv - 1].stats.evaluations ||
            v[i].stats.samples != v[nv - 1].stats.samples)
            fprintf(f, "           %s: %llu samples, %llu evaluations\n",
                    rbf_isa_name(v[i].params.isa), (unsigned long long)v[i].stats.samples,
                    (unsigned long long)v[i].stats.evaluations);
    fprintf(f, "SIMD mask efficiency (evaluations / lane-sample slots the kernel computed):");
    for (i = 0; i < nv; ++i)
        fprintf(f, " %s %.3f", rbf_isa_name(v[i].params.isa),
                v[i].stats.kernel_slots
                    ? (double)v[i].stats.evaluations / (double)v[i].stats.kernel_slots
                    : 0.0);
    fprintf(f, "\n  best the packet shape allows (evaluations / (reached rows x lanes)):");
    for (i = 0; i < nv; ++i)
        fprintf(f, " %s %.3f", rbf_isa_name(v[i].params.isa), mask_bound(&v[i]));
    fprintf(f, "\n");
}

/* The error check of the backends against the reference. */
static void print_errors(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const options *o = ri->o;
    const bench_scene *s = ri->s;
    char a[32];
    int i;
    fprintf(f, "\nerror vs rbf_render_reference (double, direct method) at %dx%d, same "
               "camera and parameters; premultiplied RGBA (reference: %.1f s):\n",
            o->err_w, o->err_h, ri->ref_ms * 1e-3);
    fprintf(f, "%-7s %12s %12s %9s", "backend", "RMSE", "max abs", "PSNR dB");
    if (o->set_conv)
        fprintf(f, " %12s %12s   (conv: dt %g, sigma %g, %s, alpha-ext 1)",
                "RMSE conv", "maxabs conv", ri->conv.dt, ri->conv.sigma,
                rbf_kernel_name(ri->conv.kernel));
    fprintf(f, "\n");
    for (i = 0; i < nv; ++i) {
        fmt_num(a, sizeof a, "%.2f", v[i].err_same.psnr);
        fprintf(f, "%-7s %12.3e %12.3e %9s", rbf_isa_name(v[i].params.isa),
                v[i].err_same.rmse, v[i].err_same.max_abs, a);
        if (o->set_conv)
            fprintf(f, " %12.3e %12.3e", v[i].err_conv.rmse, v[i].err_conv.max_abs);
        fprintf(f, "\n");
    }
    for (i = 0; i < nv && s->target_error > 0.0; ++i)
        fprintf(f, "target    %s: measured max abs %.3g vs target %g (predicted %.3g): %s\n",
                rbf_isa_name(v[i].params.isa), v[i].err_conv.max_abs, s->target_error,
                s->plan.predicted, v[i].err_conv.max_abs <= s->target_error ? "met" : "NOT met");
}

/* The sweep's header lines and one row per value and backend. */
static void print_sweep(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const options *o = ri->o;
    char a[32], b[32], c[32], d[32], e[32], g[32];
    int i;
    const int conv = has_conv(o);
    fprintf(f, "sweep     %s over %d values", sweep_names[o->sweep], o->num_values);
    if (o->sweep == SWEEP_LEAF_SIZE)
        fprintf(f, " (one BVH per value, built up front)");
    fprintf(f, "\n");
    if (!o->no_error) {
        fprintf(f, "error     at %dx%d vs rbf_render_reference", o->err_w, o->err_h);
        if (o->set_conv && o->conv_sigma > 0.0)
            fprintf(f, " converged at dt = %g, sigma = %g, gaussian, alpha-ext 1 ('conv') "
                       "and at the same parameters ('same')",
                    ri->conv.dt, ri->conv.sigma);
        else if (o->set_conv)
            fprintf(f, " converged at dt = %g, alpha-ext 1, each variant's sigma and kernel "
                       "('conv') and at the same parameters ('same')", ri->conv.dt);
        else if (conv)
            fprintf(f, " converged at %s = %g ('conv', the answer the knob trades "
                       "against) and at the same parameters ('same', float/kernel error)",
                    sweep_names[o->sweep],
                    o->sweep == SWEEP_DT    ? ri->conv.dt
                    : o->sweep == SWEEP_SIGMA ? ri->conv.sigma
                    : o->sweep == SWEEP_ADAPTIVE_STEPS ? ri->conv.adaptive_steps
                    : o->sweep == SWEEP_AMPLITUDE_TOLERANCE ? ri->conv.amplitude_tolerance
                                              : ri->conv.alpha_ext);
        fprintf(f, "; %d reference(s), %.1f s\n", ri->ref_count, ri->ref_ms * 1e-3);
    }
    fprintf(f, "\n%-10s %-7s %10s %10s %8s %11s %10s %6s", sweep_names[o->sweep], "backend",
            "median ms", "min ms", "x first", "Msamples/s", "Gevals/s", "eff");
    if (o->sweep == SWEEP_LEAF_SIZE)
        fprintf(f, " %8s %7s", "BVH ms", "MB");
    if (!o->no_error) {
        fprintf(f, " %12s %12s %9s", conv ? "RMSE conv" : "RMSE", conv ? "maxabs conv" : "max abs",
                conv ? "PSNR conv" : "PSNR dB");
        if (conv)
            fprintf(f, " %12s", "RMSE same");
    }
    fprintf(f, "\n");
    for (i = 0; i < nv; ++i) {
        int k;
        double first = NAN;
        for (k = 0; k < nv; ++k)
            if (v[k].params.isa == v[i].params.isa) {
                first = v[k].median / v[i].median;
                break;
            }
        fmt_num(a, sizeof a, "%.2f", first);
        fprintf(f, "%-10s %-7s %10.1f %10.1f %8s %11.1f %10.4g %5.1f%%",
                value_label(o, v[i].value, g, sizeof g), rbf_isa_name(v[i].params.isa),
                v[i].median, v[i].min, a, samples_per_s(&v[i]) * 1e-6,
                evals_per_s(&v[i]) * 1e-9, 100.0 * evals_per_s(&v[i]) / v[i].kernel_rate);
        if (o->sweep == SWEEP_LEAF_SIZE)
            fprintf(f, " %8.1f %7.1f", v[i].build_ms, v[i].bytes / 1048576.0);
        if (!o->no_error) {
            fmt_num(b, sizeof b, "%.2f", v[i].err_conv.psnr);
            fmt_num(c, sizeof c, "%.3e", v[i].err_conv.rmse);
            fmt_num(d, sizeof d, "%.3e", v[i].err_conv.max_abs);
            fprintf(f, " %12s %12s %9s", c, d, b);
            if (conv) {
                fmt_num(e, sizeof e, "%.3e", v[i].err_same.rmse);
                fprintf(f, " %12s", e);
            }
        }
        fprintf(f, "\n");
    }
}

/* --baseline grid: one row per spacing. */
static void print_grid(FILE *f, const run_info *ri)
{
    const options *o = ri->o;
    char a[32], b[32], c[32];
    int i;
    fprintf(f, "\ngrid baseline (resampled onto a regular grid, trilinear ray casting, same "
               "dt, camera, transfer function; timed after the RBF variants)\n");
    fprintf(f, "%10s %16s %9s %12s %10s %10s %12s %12s", "spacing", "nodes", "grid MB",
            "resample ms", "median ms", "min ms", "RMSE", "max abs");
    if (has_conv(o))
        fprintf(f, " %12s", "RMSE conv");
    fprintf(f, "\n");
    for (i = 0; i < ri->num_grid; ++i) {
        const grid_result *r = &ri->grid[i];
        char dims[48];
        snprintf(dims, sizeof dims, "%dx%dx%d", r->info.dims[0], r->info.dims[1],
                 r->info.dims[2]);
        fmt_num(a, sizeof a, "%.3e", r->err_same.valid ? r->err_same.rmse : NAN);
        fmt_num(b, sizeof b, "%.3e", r->err_same.valid ? r->err_same.max_abs : NAN);
        fprintf(f, "%10.4g %16s %9.1f %12.1f %10.1f %10.1f %12s %12s", r->spacing, dims,
                r->info.bytes / 1048576.0, r->info.resample_ms, r->median, r->min, a, b);
        if (has_conv(o)) {
            fmt_num(c, sizeof c, "%.3e", r->err_conv.valid ? r->err_conv.rmse : NAN);
            fprintf(f, " %12s", c);
        }
        fprintf(f, "\n");
    }
}

void print_table(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const options *o = ri->o;
    print_header(f, ri);
    fprintf(f, "\n");
    if (o->sweep == SWEEP_NONE) {
        print_backends(f, ri, v, nv);
        if (!o->no_error)
            print_errors(f, ri, v, nv);
    } else {
        print_sweep(f, ri, v, nv);
    }
    if (ri->num_grid)
        print_grid(f, ri);
    fprintf(f, "\npeak RSS %.1f MB\n", ri->rss_kb / 1024.0);
}
